//! Sturm-sequence isolation with bisection and regula falsi, the approach
//! of POV-Ray's `polysolve`.
//!
//! The sequence `p, p', -rem(p, p'), ...` is built once in f64, each member
//! normalised by a power of two (signs are all that matter). The number of
//! sign changes `V(a) - V(b)` counts the distinct real roots in `(a, b]`;
//! intervals are bisected until they hold one root, which is then found by
//! the Illinois variant of regula falsi and polished with compensated
//! Newton. The count is exact in exact arithmetic, which also makes this the
//! root counter of the test-suite (see [`count_roots`]).
//!
//! A remainder whose coefficients are all below `1e-12` of the dividend's
//! scale is taken as zero: the sequence then ends at the (numerical) gcd of
//! `p` and `p'`, i.e. `p` has multiple roots, and the count stays that of
//! distinct roots.
//!
//! Tangent roots: an isolated interval holding one root but no sign change
//! of `p` contains a double root; it is located as the root of `p'` inside
//! (Illinois again) and reported if [`Poly::touches_zero`] holds.
//! Clusters that bisection cannot separate within 60 halvings (or down to a
//! few ulps) are reported once, at the interval midpoint.

use super::compensated::{polish_root, UNIT_ROUNDOFF};
use super::{Poly, Roots, SolveMode, MAX_DEGREE};

/// Remainders smaller than this (relative to the dividend) are zero.
const REMAINDER_ZERO: f64 = 1e-12;

/// A Sturm sequence of a polynomial.
pub struct SturmSequence {
    seq: [Poly; MAX_DEGREE + 1],
    len: usize,
}

impl SturmSequence {
    pub fn new(p: &Poly) -> Self {
        let mut seq = [Poly::zero(); MAX_DEGREE + 1];
        seq[0] = p.normalized();
        let mut len = 1;
        let d = p.derivative();
        if !d.is_zero() {
            seq[1] = d.normalized();
            len = 2;
        }
        while len >= 2 && seq[len - 1].degree() > 0 {
            let r = neg_remainder(&seq[len - 2], &seq[len - 1]);
            if r.is_zero() {
                break;
            }
            seq[len] = r.normalized();
            len += 1;
        }
        SturmSequence { seq, len }
    }

    /// Sign changes of the sequence at `x` (zeros skipped).
    pub fn sign_changes(&self, x: f64) -> usize {
        let mut changes = 0;
        let mut last = 0.0f64;
        for s in &self.seq[..self.len] {
            let v = s.eval(x);
            if v != 0.0 {
                if last != 0.0 && (v < 0.0) != (last < 0.0) {
                    changes += 1;
                }
                last = v;
            }
        }
        changes
    }
}

/// `-(a mod b)` with numerically-zero leading terms dropped.
fn neg_remainder(a: &Poly, b: &Poly) -> Poly {
    let (n, m) = (a.degree(), b.degree());
    let mut r = [0.0; MAX_DEGREE + 1];
    r[..=n].copy_from_slice(a.coeffs());
    let bc = b.coeffs();
    let lead = b.leading();
    for k in (m..=n).rev() {
        let q = r[k] / lead;
        for j in 0..=m {
            r[k - m + j] -= q * bc[j];
        }
        r[k] = 0.0;
    }
    let scale = a.coeffs().iter().fold(0.0f64, |s, c| s.max(c.abs()));
    let mut deg = m.saturating_sub(1);
    let mut out = [0.0; MAX_DEGREE + 1];
    for i in 0..m {
        out[i] = -r[i];
    }
    while deg > 0 && out[deg].abs() <= REMAINDER_ZERO * scale {
        out[deg] = 0.0;
        deg -= 1;
    }
    if out[0].abs() <= REMAINDER_ZERO * scale && deg == 0 {
        return Poly::zero();
    }
    Poly::new(&out[..=deg])
}

/// Number of distinct real roots of `p` in `(t0, t1]` by Sturm's theorem.
pub fn count_roots(p: &Poly, t0: f64, t1: f64) -> usize {
    if p.degree() == 0 {
        return 0;
    }
    let s = SturmSequence::new(p);
    s.sign_changes(t0).saturating_sub(s.sign_changes(t1))
}

pub fn solve(p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> Roots {
    // The "numerically zero remainder" test is relative to the coefficient
    // sizes, so it needs roots of order one: substitute x = k y with k the
    // power of two nearest the interval's scale (exact), solve in y.
    let m = t0.abs().max(t1.abs());
    let k = if m > 0.0 && m.is_finite() {
        2f64.powi(m.log2().round() as i32)
    } else {
        1.0
    };
    if k != 1.0 {
        let q = p.compose_affine(0.0, k).normalized();
        let mut r = solve_unit(&q, t0 / k, t1 / k, mode);
        let mut out = Roots::new();
        for &y in r.iter() {
            out.push(polish_root(p, y * k));
        }
        r.clear();
        return out;
    }
    solve_unit(p, t0, t1, mode)
}

fn solve_unit(p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> Roots {
    let s = SturmSequence::new(p);
    let slack = Roots::interval_slack(t0, t1);
    let (a, b) = (t0 - slack, t1 + slack);
    let mut out = Roots::new();
    isolate(
        &s,
        p,
        a,
        b,
        s.sign_changes(a),
        s.sign_changes(b),
        0,
        mode,
        &mut out,
    );
    out
}

#[allow(clippy::too_many_arguments)]
fn isolate(
    s: &SturmSequence,
    p: &Poly,
    a: f64,
    b: f64,
    na: usize,
    nb: usize,
    depth: u32,
    mode: SolveMode,
    out: &mut Roots,
) {
    // A non-monotone count (rounding in the sequence) is read as "none".
    let n = na.saturating_sub(nb);
    if n == 0 {
        return;
    }
    let m = 0.5 * (a + b);
    let exhausted = depth >= 60 || b - a <= 4.0 * UNIT_ROUNDOFF * a.abs().max(b.abs());
    if n == 1 {
        match single_root(p, a, b) {
            Some(x) => {
                out.push(x);
                return;
            }
            // No usable sign change (e.g. p(a) == 0 exactly, the root in
            // (a, b] elsewhere): bisect on; the counts stay reliable.
            None if !exhausted => {}
            None => return,
        }
    } else if exhausted {
        out.push(m);
        return;
    }
    let nm = s.sign_changes(m).clamp(nb, na);
    isolate(s, p, a, m, na, nm, depth + 1, mode, out);
    if mode == SolveMode::First && !out.is_empty() {
        return;
    }
    isolate(s, p, m, b, nm, nb, depth + 1, mode, out);
}

/// The single root of `p` in `(a, b]`: by Illinois if `p` changes sign,
/// else the tangent root at the extremum (root of `p'`) if `p` touches zero
/// there. `None` if neither applies yet (the caller bisects further).
fn single_root(p: &Poly, a: f64, b: f64) -> Option<f64> {
    let (fa, fb) = (p.eval(a), p.eval(b));
    if fb == 0.0 {
        return Some(b);
    }
    if fa == 0.0 {
        return None;
    }
    if (fa < 0.0) != (fb < 0.0) {
        return Some(polish_root(p, illinois(p, a, b, fa, fb)));
    }
    let d = p.derivative();
    let (da, db) = (d.eval(a), d.eval(b));
    if da != 0.0 && db != 0.0 && (da < 0.0) != (db < 0.0) {
        let x = illinois(&d, a, b, da, db);
        if p.touches_zero(x) {
            return Some(x);
        }
    }
    None
}

/// Regula falsi with the Illinois modification (halve the stale end's
/// value), which keeps superlinear convergence on convex pieces.
fn illinois(p: &Poly, mut a: f64, mut b: f64, mut fa: f64, mut fb: f64) -> f64 {
    let mut side = 0i8;
    let mut x = 0.5 * (a + b);
    for _ in 0..200 {
        let xn = (a * fb - b * fa) / (fb - fa);
        let xn = if xn > a && xn < b { xn } else { 0.5 * (a + b) };
        if xn == x || b - a <= 2.0 * UNIT_ROUNDOFF * xn.abs() {
            return xn;
        }
        x = xn;
        let fx = p.eval(x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == (fb < 0.0) {
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = x;
            fa = fx;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_solves() {
        let p = Poly::from_roots_and_pairs(&[0.1, 0.4, 0.8, 2.0], &[(0.5, 0.3)]);
        assert_eq!(count_roots(&p, 0.0, 1.0), 3);
        assert_eq!(count_roots(&p, -10.0, 10.0), 4);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        assert_eq!(r.len(), 3);
        for (x, e) in r.iter().zip([0.1, 0.4, 0.8]) {
            assert!((x - e).abs() < 1e-14);
        }
        let r = solve(&p, 0.0, 1.0, SolveMode::First);
        assert_eq!(r.len(), 1);
    }

    #[test]
    fn double_root_counted_once_and_found() {
        let p = Poly::from_roots(&[0.25, 0.5, 0.5, 0.75]);
        assert_eq!(count_roots(&p, 0.0, 1.0), 3);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        assert_eq!(r.len(), 3, "{r:?}");
        assert!((r[1] - 0.5).abs() < 1e-7);
    }
}
