//! Error-free transformations, double-double numbers and compensated Horner.
//!
//! The solvers converge to wherever the *computed* value of `p` changes sign.
//! With plain Horner that point can be `cond(p, x) * u` away from the true
//! root, so the last digits of a root come from one Newton step whose residual
//! is evaluated with the compensated Horner scheme of Graillat, Langlois and
//! Louvet (2005): it is as accurate as Horner run in twice the working
//! precision and returns a running error bound at no extra cost.
//!
//! [`DoubleDouble`] (about 106 bits) is used where exactness matters more than
//! speed: building coefficients from roots, Taylor shifts in
//! [`Poly::compose_affine`](super::Poly::compose_affine) and the reference
//! roots of the test suites.

use super::dispatch::cpu_dispatch;
use super::polynomial::Poly;
use crate::math::float::{gamma, UNIT_ROUNDOFF};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// `a + b = s + e` exactly (Knuth's TwoSum, no branch on magnitudes).
#[inline(always)]
pub fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

/// `a + b = s + e` exactly, valid when `|a| >= |b|` (or `a == 0`).
#[inline(always)]
fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// `a * b = p + e` exactly; the fused multiply-add yields the rounding error
/// of the product in one instruction (no Dekker splitting).
#[inline(always)]
pub fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// Compensated Horner evaluation of `coeffs` (constant term first) at `x`.
///
/// Returns `(value, bound)` with `|value - p(x)| <= bound` (barring
/// underflow). The bound is `u|value| + gamma(2n+1) * e(|x|)` where `e` is the
/// Horner sum of the magnitudes of the captured rounding errors — the
/// classic a-priori bound is evaluated "running" so it is tight.
pub fn horner_compensated(coeffs: &[f64], x: f64) -> (f64, f64) {
    if coeffs.is_empty() {
        return (0.0, 0.0);
    }
    let (v, _, bound) = horner_compensated_with_derivative(coeffs, x);
    (v, bound)
}

cpu_dispatch! {
    /// Compensated value of `coeffs` at `x` together with a plain Horner
    /// derivative (computed from the running high part in the same pass) and
    /// the value's error bound (as in [`horner_compensated`]): what a Newton
    /// step needs, in one loop.
    ///
    /// `two_prod` needs a fused multiply-add. The default x86-64 target lacks
    /// the `fma` feature, so `f64::mul_add` would be a library call per
    /// coefficient; when the CPU has FMA (checked once, cached by std) the same
    /// code runs compiled with the feature enabled, where it is one instruction.
    pub fn horner_compensated_with_derivative(coeffs: &[f64], x: f64) -> (f64, f64, f64) = compensated_dispatched["fma"];
}

/// [`compensated_body`] in the shape [`cpu_dispatch!`] expects.
#[inline(always)]
fn compensated_dispatched<const FMA: bool>(coeffs: &[f64], x: f64) -> (f64, f64, f64) {
    compensated_body(coeffs, x)
}

/// [`horner_compensated_with_derivative`] for callers already compiled
/// with (or knowingly without) the `fma` feature: inlined, no dispatch.
#[inline(always)]
pub(crate) fn compensated_body(coeffs: &[f64], x: f64) -> (f64, f64, f64) {
    let n = coeffs.len();
    let ax = x.abs();
    let mut s = coeffs[n - 1];
    let mut c = 0.0f64;
    let mut d = 0.0f64;
    let mut e = 0.0f64;
    for &a in coeffs[..n - 1].iter().rev() {
        d = d * x + s;
        let (p, pi) = two_prod(s, x);
        let (sn, sigma) = two_sum(p, a);
        s = sn;
        c = c * x + (pi + sigma);
        e = e * ax + (pi.abs() + sigma.abs());
    }
    let value = s + c;
    (value, d, UNIT_ROUNDOFF * value.abs() + gamma(2 * n + 1) * e)
}

cpu_dispatch! {
    /// Polishes a root estimate of the polynomial with coefficients `c`
    /// (constant term first) by Newton steps whose residual is
    /// computed by compensated Horner. Usually one step suffices: once a step is
    /// below `1e-11 |x|`, quadratic convergence puts the next one under an ulp,
    /// so the loop ends without evaluating again. A poor estimate (e.g. a small
    /// root from a closed form dominated by a huge one) gets up to six steps.
    ///
    /// Steps must shrink (by half at least), stay below `|x|/4` and — when
    /// larger than `1e-8 |x|`, i.e. when the estimate was poor — lower the
    /// residual; otherwise the estimate is not in Newton's basin (typically a
    /// double root or the vertex of a near-tangent conjugate pair, where `p'`
    /// vanishes and Newton wanders) and the last accepted point is kept.
    pub fn polish_root_coeffs(c: &[f64], x: f64) -> f64 = polish_dispatched["fma"];
}

/// [`polish_root_coeffs`] of `p`'s coefficients.
#[inline]
pub fn polish_root(p: &Poly, x: f64) -> f64 {
    polish_root_coeffs(p.coeffs(), x)
}

/// [`polish_root_inline`] in the shape [`cpu_dispatch!`] expects.
#[inline(always)]
fn polish_dispatched<const FMA: bool>(c: &[f64], x: f64) -> f64 {
    polish_root_inline(c, x)
}

/// [`polish_root`] for callers already compiled with (or knowingly
/// without) the `fma` feature: the compensated evaluations are inlined
/// into the caller, no per-evaluation feature dispatch.
#[inline(always)]
pub(crate) fn polish_root_inline(c: &[f64], x: f64) -> f64 {
    let (f, d, _) = compensated_body(c, x);
    polish_from(c, x, f, d)
}

/// The loop of [`polish_root_inline`], entered with the compensated value
/// `f` and derivative `d` at `x` already computed.
#[inline(always)]
fn polish_from(c: &[f64], x: f64, f: f64, d: f64) -> f64 {
    let (mut x, mut f, mut d) = (x, f, d);
    let mut prev = f64::INFINITY;
    // The residual test below evaluates at the next point anyway; its
    // value and derivative are kept for the next step (same bits as
    // evaluating again, one compensated evaluation fewer per such step).
    let mut at_next: Option<(f64, f64)> = None;
    for i in 0..6 {
        if i > 0 {
            (f, d) = match at_next.take() {
                Some(fd) => fd,
                None => {
                    let (v, dv, _) = compensated_body(c, x);
                    (v, dv)
                }
            };
        }
        if f == 0.0 {
            break;
        }
        let step = f / d;
        let size = step.abs();
        if !step.is_finite() || size > 0.25 * x.abs() + f64::MIN_POSITIVE || size > 0.5 * prev {
            break;
        }
        let xn = x - step;
        if size > 1e-8 * x.abs() {
            let (fv, dv, _) = compensated_body(c, xn);
            if fv.abs() >= f.abs() {
                break;
            }
            at_next = Some((fv, dv));
        }
        x = xn;
        prev = size;
        if size <= 1e-11 * x.abs() {
            break;
        }
    }
    x
}

/// [`polish_root_inline`] for up to four roots of one polynomial at once
/// (`xs[..n]`, in place). The first compensated Newton step is evaluated
/// for all four lanes in one unrolled pass (unused lanes at 0: harmless),
/// which is the whole polish for almost every root from a backward-stable
/// closed form; a lane that needs more steps (a poor estimate, a cluster)
/// continues in the scalar loop. Same bits as polishing one root at a
/// time, and fewer instructions than a loop of `n` single polishes, whose
/// evaluations the compiler cannot interleave.
#[inline(always)]
pub(crate) fn polish_roots_inline(c: &[f64], xs: &mut [f64; 4], n: usize) {
    // A per-lane copy, not `copy_from_slice`, which with a runtime `n` was
    // a `memcpy` call.
    let mut x = [0.0; 4];
    for l in 0..4 {
        if l < n {
            x[l] = xs[l];
        }
    }
    let mut f = [0.0; 4];
    let mut d = [0.0; 4];
    for l in 0..4 {
        (f[l], d[l], _) = compensated_body(c, x[l]);
    }
    for l in 0..n {
        xs[l] = polish_from(c, x[l], f[l], d[l]);
    }
}

/// An unevaluated sum `hi + lo` with `|lo| <= ulp(hi)/2`: about 106 bits.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DoubleDouble {
    pub hi: f64,
    pub lo: f64,
}

impl DoubleDouble {
    pub const ZERO: DoubleDouble = DoubleDouble { hi: 0.0, lo: 0.0 };
    pub const ONE: DoubleDouble = DoubleDouble { hi: 1.0, lo: 0.0 };

    pub const fn new(x: f64) -> Self {
        DoubleDouble { hi: x, lo: 0.0 }
    }

    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub fn abs(self) -> Self {
        if self.hi < 0.0 || (self.hi == 0.0 && self.lo < 0.0) {
            -self
        } else {
            self
        }
    }

    /// `self * b` for a plain `b`: the double-double product without the
    /// `hi * b.lo` term (zero), as the Taylor shifts by an f64 need it.
    #[inline]
    pub fn mul_f64(self, b: f64) -> Self {
        let (p, e) = two_prod(self.hi, b);
        let (hi, lo) = fast_two_sum(p, e + self.lo * b);
        DoubleDouble { hi, lo }
    }

    pub fn is_sign_negative(self) -> bool {
        self.hi < 0.0 || (self.hi == 0.0 && self.lo < 0.0)
    }

    /// Horner evaluation of double-double coefficients (constant first).
    pub fn horner(coeffs: &[DoubleDouble], x: DoubleDouble) -> DoubleDouble {
        coeffs
            .iter()
            .rev()
            .fold(DoubleDouble::ZERO, |acc, &a| acc * x + a)
    }
}

impl From<f64> for DoubleDouble {
    fn from(x: f64) -> Self {
        DoubleDouble::new(x)
    }
}

impl Add for DoubleDouble {
    type Output = Self;
    #[inline]
    fn add(self, b: Self) -> Self {
        // Accurate (IEEE-style) double-double addition: both error terms kept.
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = fast_two_sum(s, e + t);
        let (hi, lo) = fast_two_sum(s, e + f);
        DoubleDouble { hi, lo }
    }
}

impl Neg for DoubleDouble {
    type Output = Self;
    fn neg(self) -> Self {
        DoubleDouble {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for DoubleDouble {
    type Output = Self;
    fn sub(self, b: Self) -> Self {
        self + (-b)
    }
}

impl Mul for DoubleDouble {
    type Output = Self;
    #[inline]
    fn mul(self, b: Self) -> Self {
        let (p, e) = two_prod(self.hi, b.hi);
        let e = e + (self.hi * b.lo + self.lo * b.hi);
        let (hi, lo) = fast_two_sum(p, e);
        DoubleDouble { hi, lo }
    }
}

impl Div for DoubleDouble {
    type Output = Self;
    fn div(self, b: Self) -> Self {
        // Two correction steps of long division give a full double-double.
        let q1 = self.hi / b.hi;
        let r = self - b * DoubleDouble::new(q1);
        let q2 = r.hi / b.hi;
        let r = r - b * DoubleDouble::new(q2);
        let q3 = r.hi / b.hi;
        let (hi, lo) = fast_two_sum(q1, q2);
        DoubleDouble { hi, lo } + DoubleDouble::new(q3)
    }
}

/// Multiplies the double-double polynomial `c[0..=deg]` by `(x - r)` in place.
pub(crate) fn dd_mul_linear(c: &mut [DoubleDouble], deg: usize, r: DoubleDouble) {
    c[deg + 1] = c[deg];
    for i in (1..=deg).rev() {
        c[i] = c[i - 1] - r * c[i];
    }
    c[0] = -(r * c[0]);
}

/// Multiplies by the real quadratic `x^2 - 2 re x + (re^2 + im^2)` whose
/// roots are `re ± i im`, in place.
pub(crate) fn dd_mul_conjugate_pair(c: &mut [DoubleDouble], deg: usize, re: f64, im: f64) {
    let re = DoubleDouble::new(re);
    let im = DoubleDouble::new(im);
    let b = -(re + re);
    let q = re * re + im * im;
    c[deg + 2] = DoubleDouble::ZERO;
    c[deg + 1] = DoubleDouble::ZERO;
    for i in (0..=deg + 2).rev() {
        let mut v = if i >= 2 { c[i - 2] } else { DoubleDouble::ZERO };
        if (1..=deg + 1).contains(&i) {
            v = v + b * c[i - 1];
        }
        if i <= deg {
            v = v + q * c[i];
        }
        c[i] = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_prod_is_exact() {
        let a = 1.0 + f64::EPSILON;
        let (p, e) = two_prod(a, a);
        assert_eq!(p, 1.0 + 2.0 * f64::EPSILON);
        assert_eq!(e, f64::EPSILON * f64::EPSILON);
    }

    #[test]
    fn compensated_horner_beats_plain_near_a_triple_root() {
        // (x - 1)^3 expanded: plain Horner returns noise of size ~1e-16 near
        // x = 1, the compensated one the true 1e-15 * ... cube.
        let c = [-1.0, 3.0, -3.0, 1.0];
        let x = 1.0 + 1e-5;
        let d = x - 1.0; // exact (Sterbenz)
        let exact = d * d * d;
        let (v, bound) = horner_compensated(&c, x);
        assert!((v - exact).abs() <= bound + 4e-31, "{v} {bound}");
        assert!((v - exact).abs() / exact < 1e-6);
    }

    #[test]
    fn dd_division_roundtrip() {
        let a = DoubleDouble::new(1.0);
        let b = DoubleDouble::new(3.0);
        let q = a / b;
        let back = q * b - a;
        assert!(back.to_f64().abs() < 1e-31);
    }
}
