//! Interval arithmetic with outward rounding, the inclusion functions the
//! root isolation relies on.
//!
//! Soundness: for every operator, the interval result contains every value
//! the f64 point operator can produce for arguments in the input intervals
//! (tested by proptest in `tests/implicit.rs`). Basic operations are correctly
//! rounded in IEEE 754, so widening each end by one ulp suffices (the code
//! widens by `|x| 2^-52` plus the least subnormal, at least an ulp and
//! branch-free); libm's transcendental functions are not correctly rounded
//! (glibc: < 1-2 ulp), so they are widened by [`LIBM_ULPS`] times that.
//! Sine and cosine have their own enclosure, in `trig.rs`.
//!
//! Domains: an interval is the set of *defined* values. `sqrt([-1, 4])` is
//! `[0, 2]`, `ln([-1, 0])` is `[-inf, -inf]` clipped to nothing, an argument
//! entirely outside the domain gives [`Interval::EMPTY`] (the point function
//! is NaN there). Division by an interval containing 0 gives the whole line
//! (the defined values form two rays; their hull is all of R).

/// Ulps by which libm results are widened (glibc documents at most 1-2 ulp
/// for exp, ln, sin, cos, tan, atan2, cbrt, pow on x86-64).
pub const LIBM_ULPS: u32 = 3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

/// The least subnormal: the ulp of 0 and of every subnormal.
const TINY: f64 = f64::from_bits(1);

/// At or below the float under `x`: `x` minus at least one ulp (`|x| 2^-52`
/// is at least an ulp of a normal `x`, [`TINY`] one of 0 and the
/// subnormals), rounded to nearest, which keeps a value at or below a float
/// at or below it. Three flops and no branch (`next_down` tests for NaN,
/// infinities and zero first); NaN for `x = +inf`, which `out` turns into
/// `-inf`.
#[inline]
pub(super) fn down(x: f64) -> f64 {
    x - (x.abs() * f64::EPSILON + TINY)
}
/// At or above the float over `x` (see [`down`]); NaN for `x = -inf`.
#[inline]
pub(super) fn up(x: f64) -> f64 {
    x + (x.abs() * f64::EPSILON + TINY)
}
/// At least `n` ulps below `x`.
#[inline]
fn down_n(x: f64, n: u32) -> f64 {
    x - n as f64 * (x.abs() * f64::EPSILON + TINY)
}
/// At least `n` ulps above `x`.
#[inline]
fn up_n(x: f64, n: u32) -> f64 {
    x + n as f64 * (x.abs() * f64::EPSILON + TINY)
}

/// `min` and `max` as one instruction each: when an argument is NaN they
/// may return it, and `out` makes a NaN end infinite.
#[inline]
pub(super) fn min2(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}
#[inline]
pub(super) fn max2(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// Product with `0 * inf = 0` (the limit that bounds a finite product).
#[inline]
fn mul0(a: f64, b: f64) -> f64 {
    let p = a * b;
    if p.is_nan() {
        0.0
    } else {
        p
    }
}

impl Interval {
    pub const EMPTY: Interval = Interval {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    #[inline]
    pub fn new(lo: f64, hi: f64) -> Self {
        Self { lo, hi }
    }

    #[inline]
    pub fn point(x: f64) -> Self {
        if x.is_nan() {
            Self::EMPTY
        } else {
            Self { lo: x, hi: x }
        }
    }

    /// Rounded outward by at least one ulp; NaN ends (inf - inf) become
    /// infinite.
    #[inline]
    fn out(lo: f64, hi: f64) -> Self {
        Self::nan_to_inf(down(lo), up(hi))
    }

    /// For libm results.
    #[inline]
    pub(super) fn out_libm(lo: f64, hi: f64) -> Self {
        Self::nan_to_inf(down_n(lo, LIBM_ULPS), up_n(hi, LIBM_ULPS))
    }

    #[inline]
    fn nan_to_inf(lo: f64, hi: f64) -> Self {
        Self {
            lo: if lo.is_nan() { f64::NEG_INFINITY } else { lo },
            hi: if hi.is_nan() { f64::INFINITY } else { hi },
        }
    }

    #[inline]
    pub fn is_empty(&self) -> bool {
        !(self.lo <= self.hi)
    }

    #[inline]
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    #[inline]
    pub fn contains_zero(&self) -> bool {
        self.lo <= 0.0 && 0.0 <= self.hi
    }

    #[inline]
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    #[inline]
    pub fn mid(&self) -> f64 {
        0.5 * self.lo + 0.5 * self.hi
    }

    /// Largest magnitude.
    #[inline]
    pub fn mag(&self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    #[inline]
    pub fn hull(self, o: Self) -> Self {
        if self.is_empty() {
            return o;
        }
        if o.is_empty() {
            return self;
        }
        Self::new(self.lo.min(o.lo), self.hi.max(o.hi))
    }

    #[inline]
    pub fn add(self, o: Self) -> Self {
        if self.is_empty() || o.is_empty() {
            return Self::EMPTY;
        }
        Self::out(self.lo + o.lo, self.hi + o.hi)
    }

    #[inline]
    pub fn sub(self, o: Self) -> Self {
        if self.is_empty() || o.is_empty() {
            return Self::EMPTY;
        }
        Self::out(self.lo - o.hi, self.hi - o.lo)
    }

    #[inline]
    pub fn neg(self) -> Self {
        Self::new(-self.hi, -self.lo)
    }

    #[inline]
    pub fn mul(self, o: Self) -> Self {
        if self.is_empty() || o.is_empty() {
            return Self::EMPTY;
        }
        let (a, b, c, d) = (
            mul0(self.lo, o.lo),
            mul0(self.lo, o.hi),
            mul0(self.hi, o.lo),
            mul0(self.hi, o.hi),
        );
        Self::out(min2(min2(a, b), min2(c, d)), max2(max2(a, b), max2(c, d)))
    }

    /// `self * c` for a constant: two products instead of four.
    #[inline]
    pub fn mul_c(self, c: f64) -> Self {
        if self.is_empty() {
            return Self::EMPTY;
        }
        if c > 0.0 {
            Self::out(self.lo * c, self.hi * c)
        } else if c < 0.0 {
            Self::out(self.hi * c, self.lo * c)
        } else {
            // 0 * inf is the limit 0 of the finite products, as in `mul`.
            self.mul(Self::point(c))
        }
    }

    /// `self + c` for a constant.
    #[inline]
    pub fn add_c(self, c: f64) -> Self {
        if self.is_empty() {
            return Self::EMPTY;
        }
        Self::out(self.lo + c, self.hi + c)
    }

    /// `1 / x`; the whole line if `x` contains 0 inside, a ray if 0 is an end.
    #[inline]
    pub fn recip(self) -> Self {
        if self.is_empty() {
            return Self::EMPTY;
        }
        if self.lo > 0.0 || self.hi < 0.0 {
            Self::out(1.0 / self.hi, 1.0 / self.lo)
        } else if self.lo == 0.0 && self.hi > 0.0 {
            Self::new(down(1.0 / self.hi), f64::INFINITY)
        } else if self.hi == 0.0 && self.lo < 0.0 {
            Self::new(f64::NEG_INFINITY, up(1.0 / self.lo))
        } else {
            Self::ENTIRE
        }
    }

    #[inline]
    pub fn div(self, o: Self) -> Self {
        if self.is_empty() || o.is_empty() {
            return Self::EMPTY;
        }
        if o.lo > 0.0 || o.hi < 0.0 {
            // Direct quotients are tighter than `self * (1/o)`.
            let (a, b, c, d) = (
                self.lo / o.lo,
                self.lo / o.hi,
                self.hi / o.lo,
                self.hi / o.hi,
            );
            let fix = |v: f64| if v.is_nan() { 0.0 } else { v };
            let (a, b, c, d) = (fix(a), fix(b), fix(c), fix(d));
            return Self::out(a.min(b).min(c.min(d)), a.max(b).max(c.max(d)));
        }
        self.mul(o.recip())
    }

    #[inline]
    pub fn sqr(self) -> Self {
        if self.is_empty() {
            return Self::EMPTY;
        }
        let (a, b) = (self.lo * self.lo, self.hi * self.hi);
        if self.contains_zero() {
            Self::new(0.0, up(a.max(b)))
        } else {
            Self::new(down(a.min(b)).max(0.0), up(a.max(b)))
        }
    }

    #[inline]
    pub fn abs(self) -> Self {
        if self.is_empty() {
            return Self::EMPTY;
        }
        if self.lo >= 0.0 {
            self
        } else if self.hi <= 0.0 {
            self.neg()
        } else {
            Self::new(0.0, self.mag())
        }
    }

    /// The non-negative part (the domain of sqrt and of real powers).
    #[inline]
    fn nonneg(self) -> Self {
        if self.is_empty() || self.hi < 0.0 {
            Self::EMPTY
        } else {
            Self::new(self.lo.max(0.0), self.hi)
        }
    }

    #[inline]
    pub fn sqrt(self) -> Self {
        let x = self.nonneg();
        if x.is_empty() {
            return x;
        }
        Self::new(down(x.lo.sqrt()).max(0.0), up(x.hi.sqrt()))
    }

    #[inline]
    pub fn cbrt(self) -> Self {
        if self.is_empty() {
            return self;
        }
        Self::out_libm(self.lo.cbrt(), self.hi.cbrt())
    }

    #[inline]
    pub fn exp(self) -> Self {
        if self.is_empty() {
            return self;
        }
        let r = Self::out_libm(self.lo.exp(), self.hi.exp());
        Self::new(r.lo.max(0.0), r.hi)
    }

    #[inline]
    pub fn ln(self) -> Self {
        let x = self.nonneg();
        if x.is_empty() || x.hi == 0.0 {
            // ln(0) = -inf is a value, not a NaN, but no finite root lies there.
            return if x.is_empty() {
                x
            } else {
                Self::new(f64::NEG_INFINITY, f64::NEG_INFINITY)
            };
        }
        Self::out_libm(x.lo.ln(), x.hi.ln())
    }

    /// `x^p` for a constant `p`. Integer `p` is defined for negative `x`
    /// (even: symmetric, odd: monotone); other `p` only for `x >= 0`.
    pub fn powf(self, p: f64) -> Self {
        if self.is_empty() {
            return self;
        }
        if p == 0.0 {
            return Self::point(1.0);
        }
        if p.fract() == 0.0 && p.abs() <= 1e15 {
            let even = (p / 2.0).fract() == 0.0;
            if p < 0.0 {
                return self.powf(-p).recip();
            }
            if even {
                let m = self.abs();
                return Self::out_libm(m.lo.powf(p), m.hi.powf(p)).nonneg();
            }
            return Self::out_libm(self.lo.powf(p), self.hi.powf(p));
        }
        let x = self.nonneg();
        if x.is_empty() {
            return x;
        }
        let (a, b) = (x.lo.powf(p), x.hi.powf(p));
        let r = if p > 0.0 {
            Self::out_libm(a, b)
        } else {
            Self::out_libm(b, a)
        };
        r.nonneg()
    }

    /// `x^y` for intervals: `exp(y ln x)` on `x >= 0` (0^y for y > 0 is 0).
    pub fn pow(self, y: Self) -> Self {
        if y.is_empty() || self.is_empty() {
            return Self::EMPTY;
        }
        if y.lo == y.hi {
            return self.powf(y.lo);
        }
        let x = self.nonneg();
        if x.is_empty() {
            return x;
        }
        let mut r = y.mul(x.ln()).exp();
        if x.lo == 0.0 {
            r = r.hull(Self::point(0.0));
        }
        r
    }

    /// [`Interval::sin_cos`] (`trig.rs`) computes both; a lone `sin` or
    /// `cos` costs the same.
    #[inline]
    pub fn sin(self) -> Self {
        self.sin_cos().0
    }

    #[inline]
    pub fn cos(self) -> Self {
        self.sin_cos().1
    }

    pub fn tan(self) -> Self {
        if self.is_empty() {
            return self;
        }
        let pi = std::f64::consts::PI;
        if !(self.width() < pi) || !self.lo.is_finite() || !self.hi.is_finite() {
            return Self::ENTIRE;
        }
        // Poles at pi/2 + k pi.
        let slack = 4.0 * f64::EPSILON * self.mag().max(1.0);
        let k0 = ((self.lo - slack) / pi - 0.5).ceil();
        let k1 = ((self.hi + slack) / pi - 0.5).floor();
        if k0 <= k1 {
            return Self::ENTIRE;
        }
        Self::out_libm(self.lo.tan(), self.hi.tan())
    }

    /// atan2(y, x) over the box: the corners bound the angle unless the box
    /// meets the origin or the branch cut (x < 0, y = 0).
    pub fn atan2(y: Self, x: Self) -> Self {
        if y.is_empty() || x.is_empty() {
            return Self::EMPTY;
        }
        let pi = std::f64::consts::PI;
        let full = Self::new(-up(pi), up(pi));
        if x.lo <= 0.0 && y.contains_zero() {
            return full;
        }
        let c = [
            y.lo.atan2(x.lo),
            y.lo.atan2(x.hi),
            y.hi.atan2(x.lo),
            y.hi.atan2(x.hi),
        ];
        let lo = c.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self::out_libm(lo, hi)
    }

    #[inline]
    pub fn min(self, o: Self) -> Self {
        if self.is_empty() || o.is_empty() {
            return Self::EMPTY;
        }
        Self::new(self.lo.min(o.lo), self.hi.min(o.hi))
    }

    #[inline]
    pub fn max(self, o: Self) -> Self {
        if self.is_empty() || o.is_empty() {
            return Self::EMPTY;
        }
        Self::new(self.lo.max(o.lo), self.hi.max(o.hi))
    }

    #[inline]
    pub fn floor(self) -> Self {
        if self.is_empty() {
            return self;
        }
        Self::new(self.lo.floor(), self.hi.floor())
    }

    #[inline]
    pub fn sign(self) -> Self {
        if self.is_empty() {
            return self;
        }
        let s = |v: f64| {
            if v > 0.0 {
                1.0
            } else if v < 0.0 {
                -1.0
            } else {
                0.0
            }
        };
        Self::new(s(self.lo), s(self.hi))
    }
}
