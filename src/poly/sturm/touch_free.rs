//! A certificate that the tangent pass of a Sturm level would add nothing,
//! so that it can be skipped.
//!
//! The pass ([`super::solve_level`]) finds the critical points of `p` (the
//! roots of its derivative, by a full Sturm solve one degree lower, which
//! runs its own pass in turn) and keeps those where the plain tangent test
//! `|p(c)| <= 2 gamma(2n) Σ|c_i||c|^i` passes. It costs more than the count
//! that found the sign-changing roots; and on a ray that misses the
//! surface, or crosses it cleanly, it finds nothing. That is certified
//! here, for a fraction of its cost, by covering `[t0, t1]` with pieces on
//! each of which one of two bounds from the Taylor expansion
//! `p(m + s) = Σ t_k s^k` about the piece's centre `m` (radius `r`) holds:
//!
//! * (B) `|t_0| - Σ_{k>=1} |t_k| r^k` exceeds four plain-Horner bounds of
//!   `p` on the interval (plus the change of `p` over a few ulps, for
//!   critical points found that far outside their piece): no point of the
//!   piece passes the tangent test, whatever the pass finds there;
//! * (A) `|t_1| - Σ_{k>=2} k |t_k| r^(k-1)` exceeds six plain-Horner bounds
//!   of `p'`: the derivative, as rounded for the pass (its coefficients and
//!   its rescaled variable each within `u` of `p'`'s) and as evaluated
//!   there, has one certain sign on the piece, so the pass has no root of
//!   it and no tangent of it to report there.
//!
//! Every point the pass could report (a sign change of the rounded
//! derivative, an exhausted bracket's midpoint, a touch of the derivative)
//! then lies in a (B) piece or within ulps of one, where the test fails:
//! the pass would add nothing, and skipping it leaves the roots the same
//! bits. The Taylor coefficients are computed by repeated synthetic
//! division, each within `gamma(4n)` of the same computation on `|c_i|`
//! and `|m|`, which is subtracted too. A piece that satisfies neither bound
//! is halved, up to [`MAX_PIECES`] in all; past that (a grazing ray, a
//! near-double root) the pass runs.

use super::super::MAX_DEGREE;
use crate::math::float::{gamma, UNIT_ROUNDOFF};

/// Pieces examined before giving up: enough for the clean crossings of
/// quartics and sextics on their ray segments (each simple root needs a few
/// levels of halving before `p'` is certain near it), few enough that a
/// failed certificate costs a small part of the pass.
const MAX_PIECES: u32 = 24;

/// The most roots a level may have found for the attempt to be worth it:
/// each simple root needs a few pieces of (A) about it, and with more the
/// budget runs out, the pass runs anyway and the attempt was wasted (the
/// trade-off between suites is measured in docs/benchmarks.md, "Sturm
/// built in place").
pub(super) const MAX_ROOTS: usize = 4;

/// True only if the tangent pass on `p` (constant term first, degree at
/// least 2) over `[t0, t1]` provably adds no root (module docs).
pub(super) fn no_touch_possible(p: &[f64], t0: f64, t1: f64) -> bool {
    let n = p.len() - 1;
    let ordered = t0.partial_cmp(&t1).is_some_and(|o| o.is_le());
    if !(2..=MAX_DEGREE).contains(&n) || !ordered || !p.iter().all(|c| c.is_finite()) {
        return false;
    }
    let x = t0.abs().max(t1.abs());
    if !x.is_finite() {
        return false;
    }
    // Σ|c_i| x^i and Σ i|c_i| x^(i-1), the magnitudes of p and p'.
    let (mut m, mut md) = (0.0f64, 0.0f64);
    for (i, &c) in p.iter().enumerate().rev() {
        md = md * x + i as f64 * c.abs();
        m = m * x + c.abs();
    }
    // `md` above is Σ i|c_i| x^i / x: one Horner step too many.
    let md = if x > 0.0 { md / x } else { p[1].abs() };
    let slack = 1.0 + 1e-9;
    let bounds = Bounds {
        value: slack * (4.0 * gamma(2 * n) * m + 8.0 * UNIT_ROUNDOFF * x * md),
        slope: slack * 6.0 * gamma(2 * n + 2) * md,
    };
    if !(bounds.value.is_finite() && bounds.slope.is_finite()) {
        return false;
    }
    let mut budget = MAX_PIECES;
    covered(p, &bounds, t0, t1, &mut budget)
}

/// The thresholds of (B) and (A) in the module docs.
struct Bounds {
    value: f64,
    slope: f64,
}

/// Whether `[a, b]` is covered by pieces satisfying (A) or (B), halving
/// while `budget` lasts.
fn covered(p: &[f64], bounds: &Bounds, a: f64, b: f64, budget: &mut u32) -> bool {
    if *budget == 0 {
        return false;
    }
    *budget -= 1;
    let m = 0.5 * (a + b);
    let r = 0.5 * (b - a);
    if piece_certified(p, bounds, m, r) {
        return true;
    }
    r > 0.0 && covered(p, bounds, a, m, budget) && covered(p, bounds, m, b, budget)
}

/// (B) or (A) on `[m - r, m + r]`.
#[inline]
fn piece_certified(p: &[f64], bounds: &Bounds, m: f64, r: f64) -> bool {
    let n = p.len() - 1;
    // Taylor coefficients of p about m (t) and of Σ|c_i| x^i about |m|
    // (e, for the rounding bound).
    let mut t = [0.0; MAX_DEGREE + 1];
    let mut e = [0.0; MAX_DEGREE + 1];
    for (i, &c) in p.iter().enumerate() {
        t[i] = c;
        e[i] = c.abs();
    }
    let am = m.abs();
    for k in 0..n {
        for j in (k..n).rev() {
            t[j] += m * t[j + 1];
            e[j] += am * e[j + 1];
        }
    }
    let g = gamma(4 * n + 2);
    // Σ_{k>=1} (|t_k| + g e_k) r^k and Σ_{k>=2} k (|t_k| + g e_k) r^(k-1),
    // by Horner in r (nonnegative terms: rounding only shrinks them by
    // a relative gamma(2n), covered by the factor below).
    let mag = |k: usize| t[k].abs() + g * e[k];
    let (mut rest, mut slope_rest) = (0.0, 0.0);
    for k in (1..=n).rev() {
        rest = rest * r + mag(k);
        if k >= 2 {
            slope_rest = slope_rest * r + k as f64 * mag(k);
        }
    }
    let cover = 1.0 + 1e-12;
    let value_low = t[0].abs() - g * e[0] - cover * rest * r;
    if value_low > bounds.value {
        return true;
    }
    let slope_low = t[1].abs() - g * e[1] - cover * slope_rest * r;
    slope_low > bounds.slope
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Poly;

    #[test]
    fn clean_crossings_are_certified_and_touches_are_not() {
        // Simple, well separated roots: nothing for the pass to find.
        let p = Poly::from_roots(&[0.2, 0.45, 0.7, 1.6]);
        assert!(no_touch_possible(p.coeffs(), 0.0, 1.0));
        // No root, far from zero on the interval.
        let p = Poly::from_roots_and_pairs(&[], &[(0.5, 0.3), (-1.0, 1.0)]);
        assert!(no_touch_possible(p.coeffs(), 0.0, 1.0));
        // A double root (a touch) and a complex pair 1e-9 off the axis
        // (within the tangent test's reach): never certified.
        let p = Poly::from_roots(&[0.3, 0.5, 0.5, 2.0]);
        assert!(!no_touch_possible(p.coeffs(), 0.0, 1.0));
        let p = Poly::from_roots_and_pairs(&[0.1, 2.0], &[(0.6, 1e-9)]);
        assert!(!no_touch_possible(p.coeffs(), 0.0, 1.0));
        // Bad input is not certified.
        assert!(!no_touch_possible(&[1.0, f64::NAN, 1.0], 0.0, 1.0));
        assert!(!no_touch_possible(&[1.0, 0.0, 1.0], 0.0, f64::INFINITY));
    }

    #[test]
    fn where_certified_no_critical_point_passes_the_tangent_test() {
        // The pass's own view: the critical points (roots of p', by the
        // full Sturm solve) in the interval all fail the plain tangent
        // test wherever the certificate holds; pairs from 1e-3 down to
        // 1e-9 apart, real and complex, and clean crossings.
        use crate::bench::suites::Rng;
        use crate::poly::polynomial::touches_zero_plain;
        use crate::poly::{SolveMode, Solver};
        let mut rng = Rng::new(3);
        let (mut certified, mut refused) = (0, 0);
        for i in 0..600 {
            let c = rng.range(0.1, 0.9);
            let gap = 10f64.powf(-rng.range(3.0, 9.0));
            let others: Vec<f64> = (0..2).map(|_| rng.range(-0.5, 1.5)).collect();
            let p = match i % 3 {
                0 => Poly::from_roots(&[&others[..], &[c - gap, c + gap]].concat()),
                1 => Poly::from_roots_and_pairs(&others, &[(c, gap)]),
                _ => Poly::from_roots(&[&others[..], &[c, rng.range(-0.5, 1.5)]].concat()),
            };
            if !no_touch_possible(p.coeffs(), 0.0, 1.0) {
                refused += 1;
                continue;
            }
            certified += 1;
            let d = p.derivative();
            for &x in Solver::Sturm.solve(&d, 0.0, 1.0, SolveMode::All).iter() {
                assert!(
                    !touches_zero_plain(p.coeffs(), x),
                    "{:?} at {x}",
                    p.coeffs()
                );
            }
        }
        assert!(certified > 150 && refused > 50, "{certified} {refused}");
    }
}
