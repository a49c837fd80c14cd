//! Axis-aligned boxes and the conservative ray-slab test.

use glam::DVec3;

use crate::math::float::{gamma, next_down_f32, next_up_f32};
use crate::math::{Ray, Transform};

/// Relative padding of every box handed to a BVH builder: the f32 slab tests
/// of Embree and obvhs must never cull a hit that the f64 code finds on the
/// box surface.
pub const BOX_PAD: f64 = 1.0 / (1u64 << 20) as f64;

/// Largest coordinate magnitude of a box handed to a BVH builder. The
/// builders weigh splits by f32 surface areas times primitive counts: a
/// 1e30 box (a `plane { size 1e30 }`) squares to infinity, the costs turn
/// to NaN and obvhs indexes out of bounds. At 1e12 a half area (3e24)
/// times 2^31 primitives stays below `f32::MAX`. A box reaching past it is
/// cut there, so both backends trace space within 1e12 of the origin: a
/// ray from inside reaches every surface nearer than the cut.
pub const MAX_BVH_COORD: f64 = 1e12;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: DVec3,
    pub max: DVec3,
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    pub fn new(a: DVec3, b: DVec3) -> Self {
        Self {
            min: a.min(b),
            max: a.max(b),
        }
    }

    pub fn from_points(points: impl IntoIterator<Item = DVec3>) -> Self {
        points.into_iter().fold(Self::EMPTY, |b, p| b.with_point(p))
    }

    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }

    pub fn is_finite(&self) -> bool {
        self.min.is_finite() && self.max.is_finite()
    }

    pub fn with_point(self, p: DVec3) -> Self {
        Self {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    pub fn union(self, o: Aabb) -> Self {
        Self {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    pub fn intersection(self, o: Aabb) -> Self {
        Self {
            min: self.min.max(o.min),
            max: self.max.min(o.max),
        }
    }

    pub fn center(&self) -> DVec3 {
        0.5 * (self.min + self.max)
    }

    pub fn diagonal(&self) -> DVec3 {
        self.max - self.min
    }

    pub fn contains(&self, p: DVec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// Grows the box by a relative and an absolute margin on every side.
    pub fn padded(&self, relative: f64, absolute: f64) -> Self {
        let scale = self.min.abs().max(self.max.abs()).max_element();
        let pad = DVec3::splat(scale * relative + absolute);
        Self {
            min: self.min - pad,
            max: self.max + pad,
        }
    }

    /// The eight corners.
    pub fn corners(&self) -> [DVec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            DVec3::new(a.x, a.y, a.z),
            DVec3::new(b.x, a.y, a.z),
            DVec3::new(a.x, b.y, a.z),
            DVec3::new(b.x, b.y, a.z),
            DVec3::new(a.x, a.y, b.z),
            DVec3::new(b.x, a.y, b.z),
            DVec3::new(a.x, b.y, b.z),
            DVec3::new(b.x, b.y, b.z),
        ]
    }

    /// Box of the transformed box (of its transformed corners).
    pub fn transformed(&self, xf: &Transform) -> Self {
        self.transformed_by(&xf.m)
    }

    /// The box of this one's corners under the affine map `m`.
    pub fn transformed_by(&self, m: &glam::DAffine3) -> Self {
        if self.is_empty() {
            return *self;
        }
        Self::from_points(self.corners().into_iter().map(|p| m.transform_point3(p)))
    }

    /// The box of this one's image under `m` from its centre and half
    /// extent (Arvo): the centre mapped by `m`, the half extent by `|M|`.
    /// Exact arithmetic gives [`Aabb::transformed_by`]'s box; in f64 the
    /// two differ by a few ulps of rounding, as each differs from the exact
    /// box, which is why boxes given to a BVH are padded ([`BOX_PAD`]).
    /// A quarter of the work of mapping eight corners; an infinite box
    /// (whose centre is undefined) takes the corners.
    #[inline]
    pub fn transformed_by_extent(&self, m: &glam::DAffine3) -> Self {
        if self.is_empty() || !self.is_finite() {
            return self.transformed_by(m);
        }
        let centre = m.transform_point3(0.5 * (self.min + self.max));
        let half = 0.5 * (self.max - self.min);
        let m3 = &m.matrix3;
        let reach = m3.x_axis.abs() * half.x + m3.y_axis.abs() * half.y + m3.z_axis.abs() * half.z;
        Self {
            min: centre - reach,
            max: centre + reach,
        }
    }

    /// f32 box that contains this one (rounded outward).
    pub fn to_f32_outward(&self) -> ([f32; 3], [f32; 3]) {
        (
            [
                next_down_f32(self.min.x),
                next_down_f32(self.min.y),
                next_down_f32(self.min.z),
            ],
            [
                next_up_f32(self.max.x),
                next_up_f32(self.max.y),
                next_up_f32(self.max.z),
            ],
        )
    }

    /// The f32 box a BVH builder (Embree's or obvhs's) receives: clamped to
    /// [`MAX_BVH_COORD`], padded by [`BOX_PAD`], then rounded outward.
    pub fn to_bvh_f32(&self) -> ([f32; 3], [f32; 3]) {
        let (lo, hi) = (DVec3::splat(-MAX_BVH_COORD), DVec3::splat(MAX_BVH_COORD));
        let clamped = Self {
            min: self.min.clamp(lo, hi),
            max: self.max.clamp(lo, hi),
        };
        clamped.padded(BOX_PAD, 0.0).to_f32_outward()
    }

    /// Parametric range `[t_enter, t_exit]` of the ray inside the box, clipped
    /// to `[t0, t1]`. The far end is widened by a relative `2 gamma(3)` so a
    /// hit on the box surface is never lost to rounding (pbrt-v4
    /// `Bounds3::IntersectP`); a negative end (CSG asks for the whole line)
    /// is widened away from the box too, or an exit just behind the origin
    /// would fall outside its own box's range.
    #[inline]
    pub fn ray_range(&self, ray: &Ray, t0: f64, t1: f64) -> Option<(f64, f64)> {
        self.ray_range_inv(ray, DVec3::ONE / ray.dir, t0, t1)
    }

    /// [`Aabb::ray_range`] with the reciprocal direction `1 / ray.dir`
    /// given, for a ray tested against many boxes (the same bits: the
    /// division is the same one, done once).
    #[inline]
    pub fn ray_range_inv(&self, ray: &Ray, inv_dir: DVec3, t0: f64, t1: f64) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (t0, t1);
        for axis in 0..3 {
            let inv = inv_dir[axis];
            let mut tn = (self.min[axis] - ray.origin[axis]) * inv;
            let mut tf = (self.max[axis] - ray.origin[axis]) * inv;
            if tn > tf {
                std::mem::swap(&mut tn, &mut tf);
            }
            // Positive: as pbrt-v4. Negative: the same margin, outward.
            tf *= if tf < 0.0 {
                1.0 - 2.0 * gamma(3)
            } else {
                1.0 + 2.0 * gamma(3)
            };
            if tn < 0.0 {
                tn *= 1.0 + 2.0 * gamma(3);
            }
            // NaN (0 * inf when the origin lies on a slab of a parallel ray) must
            // not shrink the range: compare so that NaN keeps the old bound.
            if tn > lo {
                lo = tn;
            }
            if tf < hi {
                hi = tf;
            }
            if lo > hi {
                return None;
            }
        }
        Some((lo, hi))
    }
}
