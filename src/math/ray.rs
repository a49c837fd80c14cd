//! A ray `P(t) = origin + t * dir`. The direction is not normalised: under an
//! affine transform `t` then means the same point in world and object space.

use glam::DVec3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: DVec3,
    pub dir: DVec3,
}

impl Ray {
    pub fn new(origin: DVec3, dir: DVec3) -> Self {
        Self { origin, dir }
    }

    /// Whether the ray is a ray: finite origin and a finite, non-zero
    /// direction. Shape code whose searches assume finite arithmetic (and
    /// need not end on NaN) answers any other with a miss.
    #[inline]
    pub fn is_defined(&self) -> bool {
        self.origin.is_finite() && self.dir.is_finite() && self.dir != DVec3::ZERO
    }

    #[inline]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + t * self.dir
    }

    /// The same ray with origin and direction rounded to f32, the form both
    /// backends receive (Embree's rays are f32).
    pub fn rounded_to_f32(&self) -> Self {
        Self {
            origin: crate::math::float::round_to_f32(self.origin),
            dir: crate::math::float::round_to_f32(self.dir),
        }
    }
}
