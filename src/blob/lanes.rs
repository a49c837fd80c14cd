//! Two `f64` lanes: an SSE2 register on x86_64 (part of the base
//! instruction set, so always there), a pair elsewhere. The component
//! BVH tests both children of a node in them.

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

#[derive(Clone, Copy)]
pub struct F2(
    #[cfg(target_arch = "x86_64")] __m128d,
    #[cfg(not(target_arch = "x86_64"))] [f64; 2],
);

// SAFETY (every `unsafe` block below): SSE2 is part of x86_64, and the
// loads and stores are unaligned ones of two `f64`.
#[cfg(target_arch = "x86_64")]
impl F2 {
    #[inline(always)]
    pub fn new(v: [f64; 2]) -> F2 {
        F2(unsafe { _mm_loadu_pd(v.as_ptr()) })
    }

    #[inline(always)]
    pub fn splat(v: f64) -> F2 {
        F2(unsafe { _mm_set1_pd(v) })
    }

    /// `(self - b) * c` per lane.
    #[inline(always)]
    pub fn sub_mul(self, b: F2, c: F2) -> F2 {
        F2(unsafe { _mm_mul_pd(_mm_sub_pd(self.0, b.0), c.0) })
    }

    /// The smaller of each lane; `b`'s where a lane is NaN.
    #[inline(always)]
    pub fn min(self, b: F2) -> F2 {
        F2(unsafe { _mm_min_pd(self.0, b.0) })
    }

    /// The larger of each lane; `b`'s where a lane is NaN.
    #[inline(always)]
    pub fn max(self, b: F2) -> F2 {
        F2(unsafe { _mm_max_pd(self.0, b.0) })
    }

    /// Per lane, `lo - w |lo| <= hi + w |hi|`.
    #[inline(always)]
    pub fn widened_le(lo: F2, hi: F2, w: f64) -> [bool; 2] {
        let m = unsafe {
            let abs = _mm_castsi128_pd(_mm_set1_epi64x(i64::MAX));
            let w = _mm_set1_pd(w);
            let lo = _mm_sub_pd(lo.0, _mm_mul_pd(w, _mm_and_pd(lo.0, abs)));
            let hi = _mm_add_pd(hi.0, _mm_mul_pd(w, _mm_and_pd(hi.0, abs)));
            _mm_movemask_pd(_mm_cmple_pd(lo, hi))
        };
        [m & 1 != 0, m & 2 != 0]
    }
}

#[cfg(not(target_arch = "x86_64"))]
impl F2 {
    #[inline(always)]
    pub fn new(v: [f64; 2]) -> F2 {
        F2(v)
    }

    #[inline(always)]
    pub fn splat(v: f64) -> F2 {
        F2([v; 2])
    }

    #[inline(always)]
    pub fn sub_mul(self, b: F2, c: F2) -> F2 {
        F2([0, 1].map(|k| (self.0[k] - b.0[k]) * c.0[k]))
    }

    #[inline(always)]
    pub fn min(self, b: F2) -> F2 {
        F2([0, 1].map(|k| {
            if self.0[k] < b.0[k] {
                self.0[k]
            } else {
                b.0[k]
            }
        }))
    }

    #[inline(always)]
    pub fn max(self, b: F2) -> F2 {
        F2([0, 1].map(|k| {
            if self.0[k] > b.0[k] {
                self.0[k]
            } else {
                b.0[k]
            }
        }))
    }

    #[inline(always)]
    pub fn widened_le(lo: F2, hi: F2, w: f64) -> [bool; 2] {
        [0, 1].map(|k| lo.0[k] - w * lo.0[k].abs() <= hi.0[k] + w * hi.0[k].abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_compute_per_lane() {
        let (a, b) = (F2::new([1.0, -2.0]), F2::new([3.0, -5.0]));
        let d = a.sub_mul(b, F2::splat(2.0));
        assert_eq!(F2::widened_le(d, F2::new([-4.0, 6.0]), 0.0), [true, true]);
        assert_eq!(
            F2::widened_le(a.min(b), F2::new([0.9, -5.0]), 0.0),
            [false, true]
        );
        assert_eq!(
            F2::widened_le(F2::new([3.0, -2.0]), a.max(b), 0.0),
            [true, true]
        );
        assert_eq!(
            F2::widened_le(F2::new([1.0, 1.0]), F2::new([0.9, 0.99]), 0.01),
            [false, true]
        );
    }
}
