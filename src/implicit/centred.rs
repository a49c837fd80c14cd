//! One tape pass for a ray segment `[a, b]` and a point `m` of it: the
//! enclosures of `g` and `g'` over the segment (`Dual<Interval, 1>`) and the
//! f64 values `g(m)`, `g'(m)` (`Dual<f64, 1>`), bit for bit what a point
//! evaluation at `m` gives.
//!
//! The root isolation splits a segment it cannot decide at its midpoint and
//! needs `g` there; computed in the same pass, the point's sine and cosine
//! are the ones the interval enclosure is built around ([`Interval::
//! sin_cos_around`] takes any point of the interval as its centre, and the
//! point value of every slot lies in the slot's interval), so a
//! trigonometric op costs one libm call for both, and the point value costs
//! a few flops per op instead of a pass of its own.

use super::dual::{Dual, Jumps, Num};
use super::interval::Interval;

/// A slot of the centred pass: the point part and the segment part.
#[derive(Clone, Copy, Debug)]
pub struct Centred {
    pub mid: Dual<f64, 1>,
    pub seg: Dual<Interval, 1>,
}

/// Applies a [`Num`] method to both parts.
macro_rules! both {
    ($name:ident) => {
        #[inline]
        fn $name(self) -> Self {
            Self {
                mid: self.mid.$name(),
                seg: self.seg.$name(),
            }
        }
    };
    ($name:ident, other) => {
        #[inline]
        fn $name(self, o: Self) -> Self {
            Self {
                mid: self.mid.$name(o.mid),
                seg: self.seg.$name(o.seg),
            }
        }
    };
    ($name:ident, $arg:ty) => {
        #[inline]
        fn $name(self, c: $arg) -> Self {
            Self {
                mid: self.mid.$name(c),
                seg: self.seg.$name(c),
            }
        }
    };
}

impl Num for Centred {
    #[inline]
    fn konst(c: f64) -> Self {
        Self {
            mid: Dual::konst(c),
            seg: Dual::konst(c),
        }
    }
    both!(add, other);
    both!(sub, other);
    both!(mul, other);
    both!(div, other);
    both!(mul_c, f64);
    both!(add_c, f64);
    both!(neg);
    both!(sqr);
    both!(abs);
    both!(sqrt);
    both!(cbrt);
    both!(exp);
    both!(ln);
    both!(powf, f64);
    both!(pow, other);
    both!(tan);
    both!(atan2, other);
    both!(min, other);
    both!(max, other);
    both!(floor);
    both!(sign);
    both!(unit);
    both!(mask);
    both!(hull, other);
    both!(abs_deriv);
    #[inline]
    fn sin(self) -> Self {
        self.sin_cos().0
    }
    #[inline]
    fn cos(self) -> Self {
        self.sin_cos().1
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let m = self.mid.v;
        let (sm, cm) = m.sin_cos();
        let (si, ci) = self.seg.v.sin_cos_around(m, sm, cm);
        let (mid_s, mid_c) = self.mid.sin_cos_from(sm, cm);
        let (seg_s, seg_c) = self.seg.sin_cos_from(si, ci);
        (
            Self {
                mid: mid_s,
                seg: seg_s,
            },
            Self {
                mid: mid_c,
                seg: seg_c,
            },
        )
    }
    #[inline]
    fn jump_deriv(self, jumps: Jumps) -> Self {
        Self {
            mid: self.mid.jump_deriv(jumps),
            seg: self.seg.jump_deriv(jumps),
        }
    }
    #[inline]
    fn noise(x: Self, y: Self, z: Self, n: &crate::implicit::noise::Noise) -> Self {
        Self {
            mid: Num::noise(x.mid, y.mid, z.mid, n),
            seg: Num::noise(x.seg, y.seg, z.seg, n),
        }
    }
    /// Only the element types of a dual are asked which side a `min` takes;
    /// the segment part decides here.
    #[inline]
    fn min_side(self, o: Self) -> i8 {
        self.seg.min_side(o.seg)
    }
}
