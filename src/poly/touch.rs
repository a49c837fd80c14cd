//! When a point where `p` shows no sign change is a root: the tangent and
//! interval-end rule shared by every solver.
//!
//! # The rule
//!
//! `x` is a root of `p` without a sign change (a double root, a grazing
//! ray, a root at an interval end) iff
//!
//! `|p(x)| <= 2 u Σ|c_i||x|^i`,
//!
//! i.e. `x` is an exact root of a polynomial within two unit roundoffs of
//! each coefficient of `p`: the rounding that made the f64 coefficients
//! (from roots given exactly: one unit; from a ray, whose coefficients are
//! formed by a few operations each: measured up to about two) is all that
//! can separate a true double root from `p`. The left side is evaluated by compensated
//! Horner, whose own rigorous error bound is added to the right side, so
//! the decision is that of the exact value of the f64 polynomial up to
//! that bound (about `u^2` relative), not of plain Horner's noise
//! (`2 gamma(2n)`, 40 units of `u` at degree 10, which let a complex
//! pair with backward error 9 `u` through).
//!
//! At a tangent candidate (an extremum of `p`: a vertex, a root of `p'`)
//! the point is first moved onto the extremum by Newton steps on `p'`, so
//! that `|p|` there is the minimum the rule is about. If compensated
//! Horner shows the extremum on the far side of zero (the value certain,
//! of the sign opposite to `p''`), the pair is real even though plain
//! Horner saw no sign change: both roots are reported. A complex pair
//! whose minimum is above the rule's bound gives no root.
//!
//! The plain-Horner test [`touches_zero_plain`](super::polynomial) is a
//! cheap superset of the rule (its bound `2 gamma(2n) Σ` exceeds `2 u Σ`
//! plus both evaluation errors); the callers run it first, so the hot path
//! pays for compensated evaluation only at points that are near zero
//! already. Where `|x|^n` leaves the f64 range the value comes from
//! [`WideTerms`] (plain Horner on scaled terms, its bound added).

use super::compensated::{horner_compensated, polish_root_coeffs};
use super::wide_range::WideTerms;
use super::{Accepted, Roots};
use crate::math::float::UNIT_ROUNDOFF;

/// The rule's line, relative to `Σ|c_i||x|^i`: two units of `u`, one for
/// the rounding of each coefficient and one more for the rounding in
/// forming it (a ray exactly tangent to a torus gives a minimum above
/// one unit). A pair 9 units off the axis stays clear.
const LINE: f64 = 2.0 * UNIT_ROUNDOFF;

/// Magnitude sums `Σ|c_i||x|^i` outside this range take the scaled path:
/// their plain evaluation overflows, or loses its relative accuracy to
/// subnormal rounding.
const SAFE_MAGNITUDE: std::ops::RangeInclusive<f64> = 1e-280..=1e280;

/// The rule of the module docs at `x`, without moving `x`.
#[cold]
#[inline(never)]
pub(crate) fn zero_within_rounding(c: &[f64], x: f64) -> bool {
    let m = magnitude_sum(c, x);
    if !SAFE_MAGNITUDE.contains(&m) {
        if !x.is_finite() {
            return false;
        }
        let w = WideTerms::new(c, x);
        let (v, bound) = w.eval_with_bound();
        return v.abs() <= LINE * w.magnitude_sum() + bound;
    }
    let (v, bound) = horner_compensated(c, x);
    v.abs() <= LINE * m + bound
}

/// `Σ|c_i||x|^i`.
fn magnitude_sum(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |m, v| m * x.abs() + v.abs())
}

/// What an extremum of `p` near `x` holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Extremum {
    /// No real root: `p` stays clear of zero beyond the rule's bound.
    Clear,
    /// A tangent (double) root by the rule.
    Touch(f64),
    /// Two real roots that plain Horner's noise hid.
    Pair(f64, f64),
}

/// Decides the extremum of `c` near the candidate `x` (see the module
/// docs). Cold: the callers reach it only when plain Horner put `p(x)`
/// near zero.
#[cold]
#[inline(never)]
pub(crate) fn resolve_extremum(c: &[f64], x: f64) -> Extremum {
    let x = onto_extremum(c, x);
    let m = magnitude_sum(c, x);
    if !SAFE_MAGNITUDE.contains(&m) {
        return if zero_within_rounding(c, x) {
            Extremum::Touch(x)
        } else {
            Extremum::Clear
        };
    }
    let (v, bound) = horner_compensated(c, x);
    let (_, _, second) = value_slope_curvature(c, x);
    if v.abs() > bound && second != 0.0 && (v < 0.0) != (second < 0.0) {
        // Past zero: the local model p(x) + p''(x)/2 s^2 puts the roots at
        // s = ±sqrt(-2 p / p''); Newton with compensated residuals from
        // there. They are kept only if they are two, on either side.
        // A near-double pair lies within ~1e-6 of its extremum (relative,
        // as in `analytic::near_pair`); a wider model (a triple root
        // flattens `p''`) is not one.
        let h = (-2.0 * v / second).sqrt();
        let near = 1e-5 * x.abs();
        if h <= near {
            let (a, b) = (polish_root_coeffs(c, x - h), polish_root_coeffs(c, x + h));
            if a < x && x < b && x - a <= 4.0 * h && b - x <= 4.0 * h {
                return Extremum::Pair(a, b);
            }
        }
    }
    if v.abs() <= LINE * m + bound {
        Extremum::Touch(x)
    } else {
        Extremum::Clear
    }
}

/// [`resolve_extremum`] at `x` for a caller whose plain test already
/// passed there, its roots pushed onto `out` where `accepted` holds them;
/// returns how many it pushed.
pub(crate) fn push_extremum(c: &[f64], x: f64, accepted: Accepted, out: &mut Roots) -> usize {
    // Roots already found about the extremum (the two of a real pair that
    // the caller's own sign changes caught) are not pushed again.
    let found_near = |out: &Roots, lo: f64, hi: f64| {
        let w = (hi - lo).max(1e-9 * (1.0 + x.abs()));
        out.iter().any(|&r| r >= lo - w && r <= hi + w)
    };
    let mut pushed = 0;
    let mut push = |r: f64, out: &mut Roots| {
        if accepted.contains(r) {
            out.push(r);
            pushed += 1;
        }
    };
    match resolve_extremum(c, x) {
        Extremum::Clear => {}
        Extremum::Touch(r) if !found_near(out, r, r) => push(r, out),
        Extremum::Pair(a, b) if !found_near(out, a, b) => {
            push(a, out);
            push(b, out);
        }
        _ => {}
    }
    pushed
}

/// `(p, p', p'')` at `x` by plain Horner.
fn value_slope_curvature(c: &[f64], x: f64) -> (f64, f64, f64) {
    let n = c.len() - 1;
    let (mut v, mut d, mut dd) = (c[n], 0.0, 0.0);
    for &a in c[..n].iter().rev() {
        dd = dd * x + d;
        d = d * x + v;
        v = v * x + a;
    }
    (v, d, 2.0 * dd)
}

/// `x` moved onto the nearby root of `p'` by up to four Newton steps on
/// `p'` (plain Horner: `p'` has a simple root there, so its roundoff moves
/// the point by `u cond(p')` only, and `p` changes by the square of that).
/// Steps that grow, or leave `1e-4 |x|`, stop the walk: no extremum is
/// that near.
fn onto_extremum(c: &[f64], x0: f64) -> f64 {
    if c.len() < 3 {
        return x0;
    }
    let mut x = x0;
    let mut prev = f64::INFINITY;
    for _ in 0..4 {
        let (_, d, dd) = value_slope_curvature(c, x);
        if d == 0.0 || dd == 0.0 {
            break;
        }
        let step = d / dd;
        let next = x - step;
        if !next.is_finite() || step.abs() >= prev || (next - x0).abs() > 1e-4 * x0.abs() {
            break;
        }
        prev = step.abs();
        x = next;
        if step.abs() <= UNIT_ROUNDOFF * x.abs() {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Poly;

    /// `(x - 1)^2 + k u Σ`-shaped pairs: the line of the rule at `k = 2`.
    fn pair_at(k: f64) -> Poly {
        // (x - 1)^2 (x - 3) (x + 2) (x - 2^-10) shifted up by k u Σ|c_i|
        // (at x = 1); dyadic roots, so the coefficients are exact and the
        // small constant term holds the shift without rounding it away.
        let p = Poly::from_roots(&[1.0, 1.0, 3.0, -2.0, 1.0 / 1024.0]);
        let m = magnitude_sum(p.coeffs(), 1.0);
        let mut c = p.coeffs().to_vec();
        // p(1) = 0 exactly; p''(1) = 2 (1 - 3)(1 + 2)(1 - 2^-10) < 0: a maximum,
        // so a shift up makes the pair real, down makes it complex.
        c[0] += k * UNIT_ROUNDOFF * m;
        Poly::new(&c)
    }

    #[test]
    fn both_sides_of_the_line() {
        // Complex pair, minimum (a maximum below zero) 0.25 u Σ: a touch.
        let x = 1.0 + 1e-9;
        assert!(
            matches!(resolve_extremum(pair_at(-0.25).coeffs(), x), Extremum::Touch(t) if (t - 1.0).abs() < 1e-12)
        );
        // 8 u Σ below zero: clear, although plain Horner cannot tell.
        assert_eq!(resolve_extremum(pair_at(-8.0).coeffs(), x), Extremum::Clear);
        // 8 u Σ above zero: two real roots about sqrt(16 u Σ / 12) apart.
        match resolve_extremum(pair_at(8.0).coeffs(), x) {
            Extremum::Pair(a, b) => assert!(a < 1.0 && b > 1.0 && b - a < 1e-6, "{a} {b}"),
            other => panic!("{other:?}"),
        }
        // Plain Horner's test passes on all three: the noise it allows is
        // 2 gamma(10) Σ = 20 u Σ.
        for k in [-8.0, -0.25, 8.0] {
            assert!(
                crate::poly::polynomial::touches_zero_plain(pair_at(k).coeffs(), 1.0),
                "{k}"
            );
        }
    }

    #[test]
    fn huge_interval_ends() {
        // x^5 + 1e-80 x^6: a root at -1e80, none at ±1e81 or at 0.5e80.
        let c = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1e-80];
        assert!(!zero_within_rounding(&c, 1e81));
        assert!(!zero_within_rounding(&c, -1e81));
        assert!(zero_within_rounding(&c, -1e80));
        assert!(zero_within_rounding(&c, 0.0));
    }
}
