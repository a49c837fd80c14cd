//! A square piece of plane: center, unit normal and half-size. Infinite planes
//! cannot live in a BVH, so the extent is explicit (default set by the scene).

use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::{Shape, SurfaceHit};

#[derive(Clone, Debug, PartialEq)]
pub struct Plane {
    pub point: DVec3,
    pub normal: DVec3,
    pub half_size: f64,
    u: DVec3,
    v: DVec3,
}

impl Plane {
    /// `normal` must be non-zero (the scene loader checks it).
    pub fn new(point: DVec3, normal: DVec3, half_size: f64) -> Self {
        let normal = normal.normalize();
        let (u, v) = normal.any_orthonormal_pair();
        Self {
            point,
            normal,
            half_size,
            u,
            v,
        }
    }
}

impl Shape for Plane {
    fn kind(&self) -> &'static str {
        "plane"
    }

    fn bounds(&self) -> Aabb {
        let e = self.half_size * (self.u.abs() + self.v.abs());
        Aabb::new(self.point - e, self.point + e)
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let denom = self.normal.dot(ray.dir);
        if denom == 0.0 || !denom.is_finite() {
            return None;
        }
        let t = self.normal.dot(self.point - ray.origin) / denom;
        if !(t >= t_min && t <= t_max) {
            return None;
        }
        let local = ray.at(t) - self.point;
        let (s, r) = (local.dot(self.u), local.dot(self.v));
        if s.abs() > self.half_size || r.abs() > self.half_size {
            return None;
        }
        let p = ray.at(t);
        Some(SurfaceHit {
            t,
            normal: self.normal,
            shading_normal: self.normal,
            // Error of the dot products and the division, times the size of
            // the values involved.
            error: gamma(8) * (p.abs().max_element() + self.point.abs().max_element()),
            part: 0,
        })
    }

    /// The square's own axes, `[0, 1]²` across its edge.
    fn uv(&self, p: DVec3) -> Option<[f64; 2]> {
        let d = p - self.point;
        let s = 0.5 / self.half_size;
        Some([0.5 + d.dot(self.u) * s, 0.5 + d.dot(self.v) * s])
    }
}
