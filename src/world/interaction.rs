//! The hit a renderer receives: a world-space surface interaction (pbrt-v4's
//! `SurfaceInteraction`), and where secondary rays leave it from.
//!
//! Secondary rays leave from the hit point pushed off the surface by the hit's
//! own error bound (plus the f32 rounding every ray origin undergoes), then
//! rounded away from the surface (pbrt-v4 `OffsetRayOrigin`), so they neither
//! re-hit their own surface nor start behind it.

use crate::math::float::{next_down_f32, next_up_f32};
use crate::math::{DVec3, Ray, Transform};
use crate::world::Hit;

/// A hit in world space, prepared for shading.
#[derive(Clone, Copy, Debug)]
pub struct Interaction {
    pub p: DVec3,
    /// Unit geometric normal facing the incoming ray.
    pub n: DVec3,
    /// Unit shading normal on the same side.
    pub ns: DVec3,
    /// Bound on the absolute error of `p` (per component).
    pub error: f64,
    /// Whether the ray arrived on the side the shape's normal points to:
    /// from outside, for a solid (whose normals point outward, CSG results
    /// and closed meshes wound counter-clockwise included).
    pub front: bool,
}

impl Interaction {
    /// The world-space interaction of `hit`, found for the world ray `ray`
    /// in the object space of an instance placed by `xf`.
    pub fn new(xf: &Transform, ray: &Ray, hit: &Hit) -> Self {
        let s = hit.surface.to_outer_space(xf, ray);
        let mut n = s.normal.normalize_or_zero();
        let mut ns = s.shading_normal.normalize_or_zero();
        let front = n.dot(ray.dir) <= 0.0;
        if !front {
            n = -n;
        }
        if ns.dot(n) < 0.0 {
            ns = -ns;
        }
        Self {
            p: ray.at(s.t),
            n,
            ns,
            error: s.error,
            front,
        }
    }

    /// Origin for a ray leaving toward the side of `dir`.
    pub fn spawn_origin(&self, dir: DVec3) -> DVec3 {
        let n = if self.n.dot(dir) < 0.0 {
            -self.n
        } else {
            self.n
        };
        // Error of p, plus half an f32 ulp of each coordinate (the rounding
        // the origin is about to undergo), along the normal.
        let ulp = self.p.abs().max_element() * f32::EPSILON as f64;
        let d = (self.error + ulp) * 3f64.sqrt();
        let o = self.p + d * n;
        let away = |v: f64, ni: f64| -> f64 {
            if ni > 0.0 {
                next_up_f32(v) as f64
            } else if ni < 0.0 {
                next_down_f32(v) as f64
            } else {
                v as f32 as f64
            }
        };
        DVec3::new(away(o.x, n.x), away(o.y, n.y), away(o.z, n.z))
    }

    /// A ray leaving the surface along `dir`, rounded to f32 as both
    /// backends receive it.
    pub fn spawn_ray(&self, dir: DVec3) -> Ray {
        Ray::new(self.spawn_origin(dir), dir).rounded_to_f32()
    }
}
