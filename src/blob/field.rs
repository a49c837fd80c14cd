//! One blob component (skeleton, kernel, weight) and the values the solver
//! needs from it along a ray: the point value with its derivative in `t`
//! and its gradient ([`PointVal`]), and enclosures of the value and of the
//! derivative over a ray segment ([`RangeVal`]).
//!
//! Enclosures over `t in [m - h, m + h]` (all from analytic constants, no
//! sampling): the distance range is `d(m) ± lip |dir| h`, hence a range of
//! `q`, hence kernel bounds `max|F'|`, `max|F''|` on it; with
//! `|q'| <= 2 d_max lip |dir| / R²` and `|q''| <= 2 lip² |dir|² / R²`,
//! `|g'| <= L1 = |a| max|F'| |q'|` and
//! `|g''| <= L2 = |a| (max|F''| |q'|² + max|F'| |q''|)`. The value lies in
//! `g(m) ± L1 h` and in `a [F_min, F_max]`; the derivative in `g'(m) ± L2 h`
//! and in `±L1`. These are the local Lipschitz bounds of segment tracing
//! (Galin et al. 2020), per component and per segment.

use crate::blob::kernel::Kernel;
use crate::blob::skeleton::Skeleton;
use crate::math::DVec3;

/// A closed interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iv {
    pub lo: f64,
    pub hi: f64,
}

impl Iv {
    pub const ZERO: Iv = Iv { lo: 0.0, hi: 0.0 };

    pub fn new(lo: f64, hi: f64) -> Self {
        Iv { lo, hi }
    }

    pub fn around(m: f64, r: f64) -> Self {
        Iv {
            lo: m - r,
            hi: m + r,
        }
    }

    /// The overlap (never empty: a valid enclosure intersected with
    /// another valid one; rounding could make them miss by ulps, then the
    /// hull of the two nearest ends is kept).
    pub fn meet(self, o: Iv) -> Iv {
        let (lo, hi) = (self.lo.max(o.lo), self.hi.min(o.hi));
        if lo <= hi {
            Iv { lo, hi }
        } else {
            Iv { lo: hi, hi: lo }
        }
    }

    pub fn hull(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    pub fn plus(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo + o.lo,
            hi: self.hi + o.hi,
        }
    }

    pub fn scale(self, w: f64) -> Iv {
        if w >= 0.0 {
            Iv {
                lo: self.lo * w,
                hi: self.hi * w,
            }
        } else {
            Iv {
                lo: self.hi * w,
                hi: self.lo * w,
            }
        }
    }

    pub fn contains_zero(&self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }
}

/// A field value at a point: value, derivative along the ray, gradient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointVal {
    pub v: f64,
    pub dv: f64,
    pub grad: DVec3,
    /// Sum of the magnitudes of the contributions (for error bounds).
    pub mag: f64,
}

/// Enclosures of the value and its derivative along the ray over a segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeVal {
    pub v: Iv,
    pub d: Iv,
}

/// What the blend operators need from a value type.
pub trait FieldVal: Copy {
    fn zero() -> Self;
    fn scaled(self, w: f64) -> Self;
    fn add(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
    fn min(self, o: Self) -> Self;
    /// `c - self` (the complement used by blend difference).
    fn reflect(self, c: f64) -> Self;
}

impl FieldVal for PointVal {
    fn zero() -> Self {
        PointVal {
            v: 0.0,
            dv: 0.0,
            grad: DVec3::ZERO,
            mag: 0.0,
        }
    }
    fn scaled(self, w: f64) -> Self {
        PointVal {
            v: self.v * w,
            dv: self.dv * w,
            grad: self.grad * w,
            mag: self.mag * w.abs(),
        }
    }
    fn add(self, o: Self) -> Self {
        PointVal {
            v: self.v + o.v,
            dv: self.dv + o.dv,
            grad: self.grad + o.grad,
            mag: self.mag + o.mag,
        }
    }
    fn max(self, o: Self) -> Self {
        if o.v > self.v {
            o
        } else {
            self
        }
    }
    fn min(self, o: Self) -> Self {
        if o.v < self.v {
            o
        } else {
            self
        }
    }
    fn reflect(self, c: f64) -> Self {
        PointVal {
            v: c - self.v,
            dv: -self.dv,
            grad: -self.grad,
            mag: self.mag + c.abs(),
        }
    }
}

impl FieldVal for RangeVal {
    fn zero() -> Self {
        RangeVal {
            v: Iv::ZERO,
            d: Iv::ZERO,
        }
    }
    fn scaled(self, w: f64) -> Self {
        RangeVal {
            v: self.v.scale(w),
            d: self.d.scale(w),
        }
    }
    fn add(self, o: Self) -> Self {
        RangeVal {
            v: self.v.plus(o.v),
            d: self.d.plus(o.d),
        }
    }
    /// Where one operand dominates on the whole segment the result is that
    /// operand; otherwise the derivative enclosure is the hull (the max of
    /// functions whose derivatives share a sign is monotone the same way).
    fn max(self, o: Self) -> Self {
        if self.v.lo >= o.v.hi {
            self
        } else if o.v.lo >= self.v.hi {
            o
        } else {
            RangeVal {
                v: Iv::new(self.v.lo.max(o.v.lo), self.v.hi.max(o.v.hi)),
                d: self.d.hull(o.d),
            }
        }
    }
    fn min(self, o: Self) -> Self {
        if self.v.hi <= o.v.lo {
            self
        } else if o.v.hi <= self.v.lo {
            o
        } else {
            RangeVal {
                v: Iv::new(self.v.lo.min(o.v.lo), self.v.hi.min(o.v.hi)),
                d: self.d.hull(o.d),
            }
        }
    }
    fn reflect(self, c: f64) -> Self {
        RangeVal {
            v: Iv::new(c - self.v.hi, c - self.v.lo),
            d: Iv::new(-self.d.hi, -self.d.lo),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub skeleton: Skeleton,
    pub kernel: Kernel,
    /// `a_i`, times the weights of the enclosing sum nodes when the tree is
    /// all sums (then the field is one flat sum).
    pub weight: f64,
    /// Tree node this component is an operand of, and its position there.
    pub parent: u32,
    pub position: u32,
    pub(crate) inv_r2: f64,
    pub(crate) lip: f64,
}

impl Component {
    pub fn new(skeleton: Skeleton, kernel: Kernel, weight: f64) -> Self {
        let r = kernel.radius();
        let lip = skeleton.lip();
        Component {
            skeleton,
            kernel,
            weight,
            parent: 0,
            position: 0,
            inv_r2: 1.0 / (r * r),
            lip,
        }
    }

    #[inline]
    pub fn radius(&self) -> f64 {
        self.kernel.radius()
    }

    /// Value, derivative along `dir`, gradient at `x`.
    #[inline]
    pub fn point(&self, x: DVec3, dir: DVec3) -> PointVal {
        let (d2, g2) = self.skeleton.dist2(x);
        let q = d2 * self.inv_r2;
        if q >= 1.0 {
            return PointVal::zero();
        }
        let (f, fp) = self.kernel.eval(q);
        let grad = (self.weight * fp * self.inv_r2) * g2;
        PointVal {
            v: self.weight * f,
            dv: grad.dot(dir),
            grad,
            mag: (self.weight * f).abs(),
        }
    }

    /// Enclosures over `t in [m - h, m + h]`, with `xm` the point at `m`
    /// and `dir_len = |dir|`.
    #[inline]
    pub fn range(&self, xm: DVec3, dir: DVec3, dir_len: f64, h: f64) -> RangeVal {
        let (d2, g2) = self.skeleton.dist2(xm);
        let dm = d2.sqrt();
        let reach = self.lip * dir_len * h;
        let (d_lo, d_hi) = ((dm - reach).max(0.0), dm + reach);
        let (q0, q1) = (d_lo * d_lo * self.inv_r2, d_hi * d_hi * self.inv_r2);
        if q0 >= 1.0 {
            return RangeVal::zero();
        }
        let kb = self.kernel.bounds(q0, q1);
        let a = self.weight;
        let qp = 2.0 * d_hi * self.lip * dir_len * self.inv_r2;
        let qpp = 2.0 * self.lip * self.lip * dir_len * dir_len * self.inv_r2;
        let l1 = a.abs() * kb.d1 * qp;
        let l2 = a.abs() * (kb.d2 * qp * qp + kb.d1 * qpp);
        let q = d2 * self.inv_r2;
        let (f, fp) = self.kernel.eval(q);
        let gm = a * f;
        let dgm = a * fp * self.inv_r2 * g2.dot(dir);
        let direct = Iv::new(kb.f_min, kb.f_max).scale(a);
        RangeVal {
            v: Iv::around(gm, l1 * h).meet(direct),
            d: Iv::around(dgm, l2 * h).meet(Iv::around(0.0, l1)),
        }
    }
}
