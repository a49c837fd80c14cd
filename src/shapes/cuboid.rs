//! An axis-aligned box (the `box` primitive), solid. Slab intersection: each
//! entry/exit t is one subtraction and one multiplication, so its relative
//! error is at most gamma(2); the far t is not widened here because the hit
//! point is reprojected onto its face.

use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::convex::Chord;
use crate::shapes::{Crossing, NotSolid, Shape, SurfaceHit};

#[derive(Clone, Debug, PartialEq)]
pub struct Cuboid {
    pub min: DVec3,
    pub max: DVec3,
}

/// The face of a slab hit: (axis, side: -1 at `min`, +1 at `max`).
type Face = (usize, f64);

impl Cuboid {
    /// `min < max` on every axis (the scene loader checks it).
    pub fn new(min: DVec3, max: DVec3) -> Self {
        Self { min, max }
    }

    /// Entry and exit along the whole line, if it meets the box.
    fn slabs(&self, ray: &Ray) -> Option<Chord<Face>> {
        let (mut near, mut far) = ((f64::NEG_INFINITY, (0, 0.0)), (f64::INFINITY, (0, 0.0)));
        for axis in 0..3 {
            let d = ray.dir[axis];
            let o = ray.origin[axis];
            if d == 0.0 {
                if o < self.min[axis] || o > self.max[axis] {
                    return None;
                }
                continue;
            }
            let inv = 1.0 / d;
            let (mut t0, mut t1) = ((self.min[axis] - o) * inv, (self.max[axis] - o) * inv);
            let (mut s0, mut s1) = (-1.0, 1.0);
            if t0 > t1 {
                std::mem::swap(&mut t0, &mut t1);
                std::mem::swap(&mut s0, &mut s1);
            }
            if t0 > near.0 {
                near = (t0, (axis, s0));
            }
            if t1 < far.0 {
                far = (t1, (axis, s1));
            }
        }
        (near.0 <= far.0 && near.0.is_finite() && far.0.is_finite()).then_some(Chord { near, far })
    }

    fn hit(&self, ray: &Ray, (t, (axis, side)): (f64, Face)) -> SurfaceHit {
        let mut p = ray.at(t);
        // Reproject onto the face and clamp into the box: the point then lies
        // inside the bounds exactly.
        p[axis] = if side < 0.0 {
            self.min[axis]
        } else {
            self.max[axis]
        };
        let p = p.clamp(self.min, self.max);
        let mut n = DVec3::ZERO;
        n[axis] = side;
        SurfaceHit::new(t, n, gamma(3) * p.abs().max_element())
    }
}

impl Shape for Cuboid {
    fn kind(&self) -> &'static str {
        "box"
    }

    fn bounds(&self) -> Aabb {
        Aabb::new(self.min, self.max)
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let end = self.slabs(ray)?.first_in(t_min, t_max)?;
        Some(self.hit(ray, end))
    }

    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.slabs(ray).is_some_and(|c| c.meets(t_min, t_max))
    }

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        if let Some(c) = self.slabs(ray) {
            c.crossings(t_min, t_max, |e| self.hit(ray, e), out);
        }
        Ok(())
    }

    fn contains(&self, p: DVec3) -> Option<bool> {
        Some(p.cmpge(self.min).all() && p.cmple(self.max).all())
    }
}
