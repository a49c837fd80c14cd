//! The terms `c_i x^i` of a polynomial where `|x|^n` leaves the f64 range.
//!
//! On an interval like `[-1e81, 1e81]` a sextic's `x^6` overflows: plain
//! Horner gives `inf` for the value *and* for its error bound, and a test
//! "value within bound" then holds everywhere (both ends became roots), while
//! the trimming test `|c_n| x^n <= u Σ|c_i| x^i` compares `inf` with `inf`
//! and drops a leading term that matters. Writing `x = 2^k s` with `s` in
//! `[1, 2)` and `p(x) = 2^K Σ d_i s^i`, `d_i = c_i 2^(k i - K)`, with `K`
//! the largest exponent of the terms, keeps every quantity in range: the
//! scalings by powers of two are exact, and the `d_i` that underflow are
//! below `2^-1074` against a largest term of order 1, which the bounds
//! below account for. These are the cold paths of the callers: only input
//! whose plain evaluation overflows or underflows takes them.

use super::polynomial::MAX_DEGREE;
use crate::math::float::gamma;

/// `p(x) = 2^exponent * Σ d_i s^i` (see the module docs).
pub(crate) struct WideTerms {
    d: [f64; MAX_DEGREE + 1],
    n: usize,
    s: f64,
}

/// Absolute error a term may take from underflowing when scaled (half the
/// smallest subnormal, rounded up).
const UNDERFLOW: f64 = f64::MIN_POSITIVE * f64::EPSILON;

impl WideTerms {
    /// The scaled terms of `c` (constant term first, finite) at finite `x`.
    pub fn new(c: &[f64], x: f64) -> Self {
        let n = c.len() - 1;
        // x = 2^k s exactly, s in [1, 2) (signed); 0 and subnormals too.
        let (k, s) = split_exponent(x);
        let mut top = i64::MIN;
        for (i, &v) in c.iter().enumerate() {
            if v != 0.0 {
                top = top.max(split_exponent(v).0 + k * i as i64);
            }
        }
        let mut d = [0.0; MAX_DEGREE + 1];
        if top != i64::MIN {
            for (i, (o, &v)) in d.iter_mut().zip(c).enumerate() {
                *o = times_pow2(v, k * i as i64 - top);
            }
        }
        WideTerms { d, n, s }
    }

    /// The `d_i`: at `x = 2^k` (`s = 1`), the coefficients of
    /// `p(2^k y) / 2^K`.
    pub fn coefficients(&self) -> &[f64] {
        &self.d[..=self.n]
    }

    /// `|d_i| s^i`: the magnitudes of the terms over the common `2^K`.
    pub fn magnitudes(&self) -> [f64; MAX_DEGREE + 1] {
        let mut t = [0.0; MAX_DEGREE + 1];
        let mut pw = 1.0;
        for (t, d) in t.iter_mut().zip(&self.d[..=self.n]) {
            *t = d.abs() * pw;
            pw *= self.s.abs();
        }
        t
    }

    /// `(Σ d_i s^i, bound)` by Horner: the value over `2^K` with the
    /// a-priori bound of its rounding and of the underflowed terms.
    pub fn eval_with_bound(&self) -> (f64, f64) {
        let (s, n) = (self.s, self.n);
        let mut v = self.d[n];
        let mut m = v.abs();
        for &a in self.d[..n].iter().rev() {
            v = v * s + a;
            m = m * s.abs() + a.abs();
        }
        // |s| < 2: each underflowed d_i contributes at most UNDERFLOW 2^i.
        let underflow = UNDERFLOW * 2f64.powi(n as i32 + 1);
        (v, gamma(2 * n.max(1)) * m + underflow)
    }

    /// The relative condition number of a root at this point,
    /// `Σ|c_i||x|^i / |x p'(x)|` with `x p'(x) = Σ i c_i x^i`: over the
    /// common `2^K` both sums stay in range.
    pub fn root_condition(&self) -> f64 {
        let t = self.magnitudes();
        let mut slope = 0.0;
        let mut pw = 1.0;
        for (i, d) in self.d[..=self.n].iter().enumerate() {
            slope += i as f64 * d * pw;
            pw *= self.s;
        }
        t.iter().sum::<f64>() / slope.abs()
    }

    /// `Σ |d_i| s^i`, the scale of the bounds over `2^K`.
    pub fn magnitude_sum(&self) -> f64 {
        self.magnitudes().iter().sum()
    }
}

/// `(k, s)` with `x = 2^k s` exactly and `|s|` in `[1, 2)`; `(0, 0)` for 0.
fn split_exponent(x: f64) -> (i64, f64) {
    if x == 0.0 {
        return (0, 0.0);
    }
    // Subnormals are brought into the normal range first (exact).
    let (x, bias) = if x.abs() < f64::MIN_POSITIVE {
        (x * 2f64.powi(64), -64)
    } else {
        (x, 0)
    };
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let s = f64::from_bits((bits & !(0x7ffu64 << 52)) | (1023u64 << 52));
    (e + bias, s)
}

/// `v 2^e`, by steps that stay in range; flushes to zero (signed) once `v
/// 2^e` is far below the subnormals. `e <= 0` in use, any `e` allowed.
fn times_pow2(mut v: f64, mut e: i64) -> f64 {
    let step = 2f64.powi(-1000);
    while e < -1000 && v != 0.0 {
        v *= step;
        e += 1000;
    }
    while e > 1000 {
        v *= 2f64.powi(1000);
        e -= 1000;
    }
    v * 2f64.powi(e as i32)
}

/// The exponent `k` of a power of two `2^k >= x_max` by which the variable
/// of a degree-`n` polynomial with coefficients of magnitude at most 2 (a
/// normalised one) must be divided for its terms to stay far from
/// overflow on `|x| <= x_max`; `None` where they do already.
#[inline(always)]
pub(crate) fn variable_scale_exponent(n: usize, x_max: f64) -> Option<i32> {
    // |c_i| x^i <= 2 x_max^n; beyond 1e280 a few further operations (the
    // magnitude sums of the bounds, derivatives) may overflow.
    if x_max <= WIDE_X_MAX[n.min(MAX_DEGREE)] {
        return None;
    }
    Some(split_exponent(x_max).0 as i32 + 1)
}

/// `WIDE_X_MAX[n]`, about `1e280^(1/n)`: the largest `x_max` at
/// which a normalised degree-`n` polynomial needs no variable scaling.
const WIDE_X_MAX: [f64; MAX_DEGREE + 1] = [
    f64::INFINITY,
    1.0e280,
    1.0e140,
    2.2e93,
    1.0e70,
    1.0e56,
    4.6e46,
    1.0e40,
    1.0e35,
    1.3e31,
    1.0e28,
    2.8e25,
    2.2e23,
    3.5e21,
    1.0e20,
    4.6e18,
    3.2e17,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaled_value_of_an_overflowing_sextic() {
        // x^5 + 1e-80 x^6 at 1e81: 1e405 + 1e406 = 1.1e406, far beyond f64.
        let c = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1e-80];
        let w = WideTerms::new(&c, 1e81);
        let (v, b) = w.eval_with_bound();
        assert!(v > 0.0 && b < 1e-14 * v, "{v} {b}");
        // At -1e80 the two terms cancel: the value is within its bound.
        let w = WideTerms::new(&c, -1e80);
        let (v, b) = w.eval_with_bound();
        assert!(v.abs() <= b * 4.0, "{v} {b}");
        assert_eq!(split_exponent(-3.0), (1, -1.5));
        assert_eq!(split_exponent(5e-324).0, -1074);
    }
}
