//! The number types the tape is evaluated over: `f64` (points), [`Interval`]
//! (inclusion), and forward-mode duals over either — [`Dual`]`<f64, 3>` gives
//! the gradient (normals), `Dual<f64, 1>` the derivative along a ray
//! (Newton), `Dual<Interval, 1>` an enclosure of that derivative over a ray
//! segment (monotonicity, Lipschitz bounds), `Dual<Interval, 3>` an enclosure
//! of the gradient over a box.
//!
//! Non-smooth operators use generalised (Clarke) derivatives: `abs` at 0 is
//! `[-1, 1]`, `min`/`max` where the arguments overlap take the hull of both
//! derivatives. Jumps (`floor` at an integer, `sign` at 0) make the derivative
//! enclosure the whole line, so a segment containing a jump is never called
//! monotone.

use super::interval::Interval;
use super::noise::Noise;

/// The operations the tape needs from a number type.
pub trait Num: Copy + std::fmt::Debug {
    fn konst(c: f64) -> Self;
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn div(self, o: Self) -> Self;
    /// `self * c` for a constant `c`.
    #[inline]
    fn mul_c(self, c: f64) -> Self {
        self.mul(Self::konst(c))
    }
    /// `self + c` for a constant `c`.
    #[inline]
    fn add_c(self, c: f64) -> Self {
        self.add(Self::konst(c))
    }
    fn neg(self) -> Self;
    fn sqr(self) -> Self;
    fn abs(self) -> Self;
    fn sqrt(self) -> Self;
    fn cbrt(self) -> Self;
    fn exp(self) -> Self;
    fn ln(self) -> Self;
    fn powf(self, p: f64) -> Self;
    fn pow(self, y: Self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    /// `(sin, cos)`, computed together where that is cheaper.
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    fn tan(self) -> Self;
    fn atan2(self, x: Self) -> Self;
    fn min(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
    fn floor(self) -> Self;
    fn sign(self) -> Self;
    /// `|u| / u` (NaN at 0).
    fn unit(self) -> Self;
    /// 1 where `u > 0`, NaN elsewhere.
    fn mask(self) -> Self;
    /// Derivative factor of `abs` at `self`.
    fn abs_deriv(self) -> Self;
    /// Derivative of `floor`/`sign`: 0, or the whole line at a jump.
    fn jump_deriv(self, jumps: Jumps) -> Self;
    /// Which argument `min(self, o)` takes: -1 self, 1 o, 0 either.
    fn min_side(self, o: Self) -> i8;
    fn hull(self, o: Self) -> Self;
    /// Gradient noise at `(x, y, z)` ([`super::noise`]).
    fn noise(x: Self, y: Self, z: Self, n: &Noise) -> Self;
}

/// What a dual's noise needs of its element type: the value and an
/// enclosure of the gradient (at a point for `f64`, over the box for
/// [`Interval`], from the noise's slope bound).
pub trait NoiseGradient: Num {
    fn noise_gradient(x: Self, y: Self, z: Self, n: &Noise) -> (Self, [Self; 3]);
}

impl NoiseGradient for f64 {
    #[inline]
    fn noise_gradient(x: f64, y: f64, z: f64, n: &Noise) -> (f64, [f64; 3]) {
        n.eval([x, y, z])
    }
}

impl NoiseGradient for Interval {
    #[inline]
    fn noise_gradient(x: Self, y: Self, z: Self, n: &Noise) -> (Self, [Self; 3]) {
        (n.interval(x, y, z), n.gradient_interval(x, y, z))
    }
}

#[derive(Clone, Copy, Debug)]
pub enum Jumps {
    Integers,
    Zero,
}

/// The point sign: 0 at 0 (not `f64::signum`, which gives 1 for +0).
#[inline]
pub fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else if v == 0.0 {
        0.0
    } else {
        f64::NAN
    }
}

impl Num for f64 {
    #[inline]
    fn konst(c: f64) -> Self {
        c
    }
    #[inline]
    fn add(self, o: Self) -> Self {
        self + o
    }
    #[inline]
    fn sub(self, o: Self) -> Self {
        self - o
    }
    #[inline]
    fn mul(self, o: Self) -> Self {
        self * o
    }
    #[inline]
    fn div(self, o: Self) -> Self {
        self / o
    }
    #[inline]
    fn neg(self) -> Self {
        -self
    }
    #[inline]
    fn sqr(self) -> Self {
        self * self
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn cbrt(self) -> Self {
        f64::cbrt(self)
    }
    #[inline]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline]
    fn ln(self) -> Self {
        f64::ln(self)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        f64::powf(self, p)
    }
    #[inline]
    fn pow(self, y: Self) -> Self {
        f64::powf(self, y)
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        f64::tan(self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    #[inline]
    fn min(self, o: Self) -> Self {
        // NaN propagates (f64::min would drop it and hide an undefined value).
        if self.is_nan() || o.is_nan() {
            f64::NAN
        } else {
            f64::min(self, o)
        }
    }
    #[inline]
    fn max(self, o: Self) -> Self {
        if self.is_nan() || o.is_nan() {
            f64::NAN
        } else {
            f64::max(self, o)
        }
    }
    #[inline]
    fn floor(self) -> Self {
        f64::floor(self)
    }
    #[inline]
    fn sign(self) -> Self {
        sign(self)
    }
    #[inline]
    fn unit(self) -> Self {
        self.abs() / self
    }
    #[inline]
    fn mask(self) -> Self {
        if self > 0.0 {
            1.0
        } else {
            f64::NAN
        }
    }
    #[inline]
    fn abs_deriv(self) -> Self {
        sign(self)
    }
    #[inline]
    fn jump_deriv(self, _: Jumps) -> Self {
        0.0
    }
    #[inline]
    fn min_side(self, o: Self) -> i8 {
        if self <= o {
            -1
        } else {
            1
        }
    }
    #[inline]
    fn hull(self, _: Self) -> Self {
        self
    }
    #[inline]
    fn noise(x: Self, y: Self, z: Self, n: &Noise) -> Self {
        n.eval([x, y, z]).0
    }
}

impl Num for Interval {
    #[inline]
    fn konst(c: f64) -> Self {
        Interval::point(c)
    }
    #[inline]
    fn add(self, o: Self) -> Self {
        Interval::add(self, o)
    }
    #[inline]
    fn sub(self, o: Self) -> Self {
        Interval::sub(self, o)
    }
    #[inline]
    fn mul(self, o: Self) -> Self {
        Interval::mul(self, o)
    }
    #[inline]
    fn div(self, o: Self) -> Self {
        Interval::div(self, o)
    }
    #[inline]
    fn mul_c(self, c: f64) -> Self {
        Interval::mul_c(self, c)
    }
    #[inline]
    fn add_c(self, c: f64) -> Self {
        Interval::add_c(self, c)
    }
    #[inline]
    fn neg(self) -> Self {
        Interval::neg(self)
    }
    #[inline]
    fn sqr(self) -> Self {
        Interval::sqr(self)
    }
    #[inline]
    fn abs(self) -> Self {
        Interval::abs(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        Interval::sqrt(self)
    }
    #[inline]
    fn cbrt(self) -> Self {
        Interval::cbrt(self)
    }
    #[inline]
    fn exp(self) -> Self {
        Interval::exp(self)
    }
    #[inline]
    fn ln(self) -> Self {
        Interval::ln(self)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        Interval::powf(self, p)
    }
    #[inline]
    fn pow(self, y: Self) -> Self {
        Interval::pow(self, y)
    }
    #[inline]
    fn sin(self) -> Self {
        Interval::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        Interval::cos(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        Interval::sin_cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        Interval::tan(self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        Interval::atan2(self, x)
    }
    #[inline]
    fn min(self, o: Self) -> Self {
        Interval::min(self, o)
    }
    #[inline]
    fn max(self, o: Self) -> Self {
        Interval::max(self, o)
    }
    #[inline]
    fn floor(self) -> Self {
        Interval::floor(self)
    }
    #[inline]
    fn sign(self) -> Self {
        Interval::sign(self)
    }
    #[inline]
    fn unit(self) -> Self {
        if self.is_empty() || (self.lo == 0.0 && self.hi == 0.0) {
            Interval::EMPTY
        } else if self.lo >= 0.0 {
            Interval::point(1.0)
        } else if self.hi <= 0.0 {
            Interval::point(-1.0)
        } else {
            Interval::new(-1.0, 1.0)
        }
    }
    #[inline]
    fn mask(self) -> Self {
        // The defined values only: 1 wherever u > 0 is possible.
        if self.is_empty() || self.hi <= 0.0 {
            Interval::EMPTY
        } else {
            Interval::point(1.0)
        }
    }
    #[inline]
    fn abs_deriv(self) -> Self {
        if self.is_empty() {
            self
        } else if self.lo > 0.0 {
            Interval::point(1.0)
        } else if self.hi < 0.0 {
            Interval::point(-1.0)
        } else {
            Interval::new(-1.0, 1.0)
        }
    }
    #[inline]
    fn jump_deriv(self, jumps: Jumps) -> Self {
        if self.is_empty() {
            return self;
        }
        let jump = match jumps {
            Jumps::Integers => self.lo.floor() != self.hi.floor() || self.lo.fract() == 0.0,
            Jumps::Zero => self.contains_zero(),
        };
        if jump {
            Interval::ENTIRE
        } else {
            Interval::point(0.0)
        }
    }
    #[inline]
    fn min_side(self, o: Self) -> i8 {
        if self.hi < o.lo {
            -1
        } else if o.hi < self.lo {
            1
        } else {
            0
        }
    }
    #[inline]
    fn hull(self, o: Self) -> Self {
        Interval::hull(self, o)
    }
    #[inline]
    fn noise(x: Self, y: Self, z: Self, n: &Noise) -> Self {
        n.interval(x, y, z)
    }
}

/// `[f(0), .., f(N - 1)]`. `std::array::from_fn` leaves a closure call per
/// element in the interval evaluation (about a tenth of its instructions).
#[inline(always)]
fn each<T: Num, const N: usize>(f: impl Fn(usize) -> T) -> [T; N] {
    let mut d = [T::konst(0.0); N];
    for (i, di) in d.iter_mut().enumerate() {
        *di = f(i);
    }
    d
}

/// Forward-mode dual number: a value and its partial derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Dual<T, const N: usize> {
    pub v: T,
    pub d: [T; N],
}

impl<T: Num, const N: usize> Dual<T, N> {
    #[inline]
    pub fn var(v: T, d: [T; N]) -> Self {
        Self { v, d }
    }
    /// `(sin, cos)` of `self` given the sine `s` and cosine `c` of its value.
    #[inline]
    pub fn sin_cos_from(self, s: T, c: T) -> (Self, Self) {
        (Self::chain(s, &self.d, c), Self::chain(c, &self.d, s.neg()))
    }
    #[inline]
    fn chain(v: T, d: &[T; N], k: T) -> Self {
        Self {
            v,
            d: each(|i| d[i].mul(k)),
        }
    }
}

impl<T: NoiseGradient, const N: usize> Num for Dual<T, N> {
    #[inline]
    fn konst(c: f64) -> Self {
        Self {
            v: T::konst(c),
            d: [T::konst(0.0); N],
        }
    }
    #[inline]
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v.add(o.v),
            d: each(|i| self.d[i].add(o.d[i])),
        }
    }
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self {
            v: self.v.sub(o.v),
            d: each(|i| self.d[i].sub(o.d[i])),
        }
    }
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self {
            v: self.v.mul(o.v),
            d: each(|i| self.d[i].mul(o.v).add(self.v.mul(o.d[i]))),
        }
    }
    #[inline]
    fn div(self, o: Self) -> Self {
        let q = self.v.div(o.v);
        Self {
            v: q,
            d: each(|i| self.d[i].sub(q.mul(o.d[i])).div(o.v)),
        }
    }
    #[inline]
    fn mul_c(self, c: f64) -> Self {
        Self {
            v: self.v.mul_c(c),
            d: each(|i| self.d[i].mul_c(c)),
        }
    }
    #[inline]
    fn add_c(self, c: f64) -> Self {
        Self {
            v: self.v.add_c(c),
            d: self.d,
        }
    }
    #[inline]
    fn neg(self) -> Self {
        Self {
            v: self.v.neg(),
            d: each(|i| self.d[i].neg()),
        }
    }
    #[inline]
    fn sqr(self) -> Self {
        Self::chain(self.v.sqr(), &self.d, self.v.mul(T::konst(2.0)))
    }
    #[inline]
    fn abs(self) -> Self {
        Self::chain(self.v.abs(), &self.d, self.v.abs_deriv())
    }
    #[inline]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        Self::chain(s, &self.d, T::konst(0.5).div(s))
    }
    #[inline]
    fn cbrt(self) -> Self {
        let c = self.v.cbrt();
        Self::chain(c, &self.d, T::konst(1.0 / 3.0).div(c.sqr()))
    }
    #[inline]
    fn exp(self) -> Self {
        let e = self.v.exp();
        Self::chain(e, &self.d, e)
    }
    #[inline]
    fn ln(self) -> Self {
        Self::chain(self.v.ln(), &self.d, T::konst(1.0).div(self.v))
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        let k = if p == 0.0 {
            T::konst(0.0)
        } else if p == 1.0 {
            T::konst(1.0)
        } else {
            T::konst(p).mul(self.v.powf(p - 1.0))
        };
        Self::chain(self.v.powf(p), &self.d, k)
    }
    #[inline]
    fn pow(self, y: Self) -> Self {
        // d(x^y) = x^y (y' ln x + y x'/x)
        let r = self.v.pow(y.v);
        let l = self.v.ln();
        let yx = y.v.div(self.v);
        Self {
            v: r,
            d: each(|i| r.mul(y.d[i].mul(l).add(yx.mul(self.d[i])))),
        }
    }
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
        let (s, c) = self.v.sin_cos();
        self.sin_cos_from(s, c)
    }
    #[inline]
    fn tan(self) -> Self {
        let t = self.v.tan();
        Self::chain(t, &self.d, T::konst(1.0).add(t.sqr()))
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy - y dx) / (x² + y²)
        let r2 = x.v.sqr().add(self.v.sqr());
        Self {
            v: self.v.atan2(x.v),
            d: each(|i| x.v.mul(self.d[i]).sub(self.v.mul(x.d[i])).div(r2)),
        }
    }
    #[inline]
    fn min(self, o: Self) -> Self {
        let v = self.v.min(o.v);
        match self.v.min_side(o.v) {
            -1 => Self { v, d: self.d },
            1 => Self { v, d: o.d },
            _ => Self {
                v,
                d: each(|i| self.d[i].hull(o.d[i])),
            },
        }
    }
    #[inline]
    fn max(self, o: Self) -> Self {
        let v = self.v.max(o.v);
        match self.v.min_side(o.v) {
            -1 => Self { v, d: o.d },
            1 => Self { v, d: self.d },
            _ => Self {
                v,
                d: each(|i| self.d[i].hull(o.d[i])),
            },
        }
    }
    #[inline]
    fn floor(self) -> Self {
        Self::chain(self.v.floor(), &self.d, self.v.jump_deriv(Jumps::Integers))
    }
    #[inline]
    fn sign(self) -> Self {
        Self::chain(self.v.sign(), &self.d, self.v.jump_deriv(Jumps::Zero))
    }
    #[inline]
    fn unit(self) -> Self {
        Self::chain(self.v.unit(), &self.d, self.v.jump_deriv(Jumps::Zero))
    }
    #[inline]
    fn mask(self) -> Self {
        // Constant where defined; a segment reaching the edge of the domain
        // is not called monotone.
        Self::chain(self.v.mask(), &self.d, self.v.jump_deriv(Jumps::Zero))
    }
    #[inline]
    fn abs_deriv(self) -> Self {
        Self::konst(0.0)
    }
    #[inline]
    fn jump_deriv(self, _: Jumps) -> Self {
        Self::konst(0.0)
    }
    #[inline]
    fn min_side(self, o: Self) -> i8 {
        self.v.min_side(o.v)
    }
    #[inline]
    fn hull(self, o: Self) -> Self {
        Self {
            v: self.v.hull(o.v),
            d: each(|i| self.d[i].hull(o.d[i])),
        }
    }
    #[inline]
    fn noise(x: Self, y: Self, z: Self, n: &Noise) -> Self {
        // The chain rule: d noise = Σ_k ∂noise/∂p_k dp_k.
        let (v, g) = T::noise_gradient(x.v, y.v, z.v, n);
        Self {
            v,
            d: each(|i| g[0].mul(x.d[i]).add(g[1].mul(y.d[i])).add(g[2].mul(z.d[i]))),
        }
    }
}
