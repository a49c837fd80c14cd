//! The sign of a polynomial over `[0, 1]` from its Bernstein coefficients.
//!
//! In the Bernstein basis of degree `n`, `p(x) = Σ b_k C(n,k) x^k (1-x)^(n-k)`
//! is at every `x` in `[0, 1]` a convex combination of the `b_k`, so when
//! all of them lie beyond their rounding bound on one side of zero, `p` has
//! that sign on the whole interval and no root in it: a certificate at the
//! cost of `n²/2` additions, where a solve costs a closed form or an
//! isolation. From the power basis, `b_k = Σ_{i <= k} C(k,i) / C(n,i) a_i`:
//! the `a_i / C(n,i)` are summed by the Pascal recurrence (the binomial
//! transform), every weight in `[0, 1]`, so each `b_k` is within
//! `γ(2n + 2) Σ |a_i|` of its exact value.

use super::MAX_DEGREE;
use crate::math::float::gamma;

/// `1 / C(n, i)` for `n <= MAX_DEGREE`.
const INV_BINOMIAL: [[f64; MAX_DEGREE + 1]; MAX_DEGREE + 1] = {
    let mut t = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
    let mut n = 0;
    while n <= MAX_DEGREE {
        // C(n, i) exactly (at most 12870 for n = 16).
        let mut c = 1.0;
        let mut i = 0;
        while i <= n {
            t[n][i] = 1.0 / c;
            c = c * (n - i) as f64 / (i + 1) as f64;
            i += 1;
        }
        n += 1;
    }
    t
};

/// `Some(positive)` when `p` (constant term first, degree at most
/// [`MAX_DEGREE`]) provably has that sign everywhere on `[0, 1]`; `None`
/// when its Bernstein coefficients do not decide (a root, or too close to
/// zero to tell).
#[inline]
pub fn sign_on_unit_interval(a: &[f64]) -> Option<bool> {
    // Fixed lengths unroll; the blob's spans are of degree 2, 4 and 6.
    match a.len() {
        0 => None,
        1 => fixed::<1>(a),
        2 => fixed::<2>(a),
        3 => fixed::<3>(a),
        4 => fixed::<4>(a),
        5 => fixed::<5>(a),
        6 => fixed::<6>(a),
        7 => fixed::<7>(a),
        n if n <= MAX_DEGREE + 1 => fixed::<{ MAX_DEGREE + 1 }>(a),
        _ => None,
    }
}

/// The certificate on the first `a.len()` of `N` slots (`a.len() <= N`).
#[inline(always)]
fn fixed<const N: usize>(a: &[f64]) -> Option<bool> {
    let n = a.len() - 1;
    let mut b = [0.0; N];
    let mut mag = 0.0;
    for i in 0..=n {
        b[i] = a[i] * INV_BINOMIAL[n][i];
        mag += a[i].abs();
    }
    for step in 1..=n {
        for i in (step..=n).rev() {
            b[i] += b[i - 1];
        }
    }
    if !mag.is_finite() {
        return None;
    }
    let margin = gamma(2 * n + 4) * mag;
    let (mut lo, mut hi) = (b[0], b[0]);
    for &v in &b[1..=n] {
        lo = if v < lo { v } else { lo };
        hi = if v > hi { v } else { hi };
    }
    if lo > margin {
        Some(true)
    } else if hi < -margin {
        Some(false)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Poly;

    #[test]
    fn binomials_are_exact() {
        assert_eq!(1.0 / INV_BINOMIAL[16][8], 12870.0);
        assert_eq!(1.0 / INV_BINOMIAL[4][2], 6.0);
        assert_eq!(INV_BINOMIAL[5][0], 1.0);
    }

    /// A certified sign holds at dense samples; polynomials with a root in
    /// `[0, 1]` are never certified; one-signed ones away from zero are.
    #[test]
    fn certified_signs_hold_and_roots_are_never_certified() {
        let mut rng = crate::bench::suites::Rng::new(11);
        let mut certified = 0;
        for k in 0..2000 {
            let n = 1 + k % 6;
            let c: Vec<f64> = (0..=n).map(|_| rng.range(-2.0, 2.0)).collect();
            let p = Poly::new(&c);
            let sign = sign_on_unit_interval(&c);
            let values: Vec<f64> = (0..=400).map(|i| p.eval(i as f64 / 400.0)).collect();
            if let Some(pos) = sign {
                certified += 1;
                assert!(values.iter().all(|&v| (v > 0.0) == pos), "{c:?}");
            }
            if values.windows(2).any(|w| (w[0] > 0.0) != (w[1] > 0.0)) {
                assert_eq!(sign, None, "{c:?}");
            }
        }
        assert!(certified > 200, "{certified}");
        // (x - 2)(x - 3) > 0 and -(1 + x^4) < 0 on [0, 1].
        assert_eq!(sign_on_unit_interval(&[6.0, -5.0, 1.0]), Some(true));
        assert_eq!(
            sign_on_unit_interval(&[-1.0, 0.0, 0.0, 0.0, -1.0]),
            Some(false)
        );
        assert_eq!(sign_on_unit_interval(&[-0.25, 0.0, 1.0]), None);
    }
}
