//! An axis-aligned box (the `box` primitive), solid. Slab intersection: each
//! entry/exit t is one subtraction and one multiplication, so its relative
//! error is at most gamma(2); the far t is not widened here because the hit
//! point is reprojected onto its face.

use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::{Crossing, NotSolid, Shape, SurfaceHit};

#[derive(Clone, Debug, PartialEq)]
pub struct Cuboid {
    pub min: DVec3,
    pub max: DVec3,
}

/// Where a line meets a slab pair: (t, axis, side: -1 at `min`, +1 at `max`).
type SlabHit = (f64, usize, f64);

impl Cuboid {
    /// `min < max` on every axis (the scene loader checks it).
    pub fn new(min: DVec3, max: DVec3) -> Self {
        Self { min, max }
    }

    /// Entry and exit (t, axis, side) along the whole line, if it meets the box.
    fn slabs(&self, ray: &Ray) -> Option<(SlabHit, SlabHit)> {
        let (mut near, mut far): (SlabHit, SlabHit) =
            ((f64::NEG_INFINITY, 0, 0.0), (f64::INFINITY, 0, 0.0));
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
                near = (t0, axis, s0);
            }
            if t1 < far.0 {
                far = (t1, axis, s1);
            }
        }
        (near.0 <= far.0 && near.0.is_finite() && far.0.is_finite()).then_some((near, far))
    }

    fn hit(&self, ray: &Ray, (t, axis, side): SlabHit) -> SurfaceHit {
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
        let (near, far) = self.slabs(ray)?;
        [near, far]
            .into_iter()
            .find(|&(t, _, _)| t >= t_min && t <= t_max)
            .map(|e| self.hit(ray, e))
    }

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        if let Some((near, far)) = self.slabs(ray) {
            for (e, entering) in [(near, true), (far, false)] {
                if e.0 >= t_min && e.0 <= t_max {
                    out.push(Crossing {
                        hit: self.hit(ray, e),
                        entering,
                    });
                }
            }
        }
        Ok(())
    }

    fn contains(&self, p: DVec3) -> Option<bool> {
        Some(p.cmpge(self.min).all() && p.cmple(self.max).all())
    }
}
