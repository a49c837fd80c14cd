//! Derivative-interval bracketing (C. Yuksel, "High-Performance Polynomial
//! Root Finding for Graphics", HPG 2022).
//!
//! The roots of `p'` split `[t0, t1]` into pieces on which `p` is monotonic,
//! so each piece holds at most one root, and exactly one iff `p` changes
//! sign across it. The roots of `p'` come recursively from `p''`, down to a
//! quadratic derivative, solved in closed form. Inside a bracket, Newton's
//! method is safeguarded by bisection (a step leaving the bracket, or not at
//! least halving the previous step, is replaced by the midpoint), so
//! convergence is guaranteed and usually quadratic from the regula-falsi
//! start. Derivatives are taken as `p^(k)/k!` (binomial coefficients, exact)
//! and formed level by level, with nothing allocated.
//!
//! Precision: critical points stop once plain Horner's value is within its
//! own error bound. For the returned roots the iteration continues on the
//! compensated value from there (in a tight cluster the plain noise region
//! is wide, and stopping in it costs digits), or, when plain Newton
//! converged first, one compensated Newton step supplies the last digits.
//!
//! Tangent roots: an interior critical point whose two neighbouring
//! brackets both show no sign change is a local extremum; it is reported if
//! [`Poly::touches_zero`] holds there. In `First` mode the scan stops at the
//! first bracket (or tangent point) that yields a root.

use super::compensated::{horner_compensated_with_derivative, UNIT_ROUNDOFF};
use super::{analytic, Poly, Roots, SolveMode};

pub fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    let n = p.degree();
    // Level n-1 (a scaled derivative) is linear; level n-2 is quadratic and
    // solved in closed form (one Newton level saved). Their roots are the
    // critical points of the next level up. Each level's polynomial is formed
    // on the fly from `p` (no derivative chain kept in memory).
    let mut crit = Roots::new();
    if n == 1 {
        let x = -p.coeffs()[0] / p.coeffs()[1];
        if x >= t0 && x <= t1 {
            out.push(x);
        }
        return;
    }
    let mut next = Roots::new();
    if n == 2 {
        let lin = p.scaled_derivative(1);
        let x = -lin.coeffs()[0] / lin.coeffs()[1];
        if x > t0 && x < t1 {
            crit.push(x);
        }
    } else {
        let q = p.scaled_derivative(n - 2);
        let c = q.coeffs();
        let mut r = analytic::Found::default();
        analytic::quadratic(c[2], c[1], c[0], 1.0, &mut r);
        let (mut x0, mut x1) = (r.roots.first().copied(), r.roots.get(1).copied());
        if let (Some(a), Some(b)) = (x0, x1) {
            if b < a {
                (x0, x1) = (Some(b), Some(a));
            }
        }
        for x in [x0, x1].into_iter().flatten() {
            if x > t0 && x < t1 {
                crit.push(x);
            }
        }
        for k in (1..n - 2).rev() {
            bracket_roots(
                &p.scaled_derivative(k),
                &crit,
                t0,
                t1,
                SolveMode::All,
                false,
                &mut next,
            );
            std::mem::swap(&mut crit, &mut next);
        }
    }
    bracket_roots(p, &crit, t0, t1, mode, true, out);
}

/// Roots of `q` in `[t0, t1]` given the sorted roots `crit` of `q'` inside.
/// `top` enables the tangent test and the compensated last digits, which
/// only matter for the polynomial whose roots are returned.
fn bracket_roots(
    q: &Poly,
    crit: &[f64],
    t0: f64,
    t1: f64,
    mode: SolveMode,
    top: bool,
    out: &mut Roots,
) {
    out.clear();
    let mut lo = t0;
    let mut flo = q.eval(t0);
    if flo == 0.0 {
        out.push(t0);
        if mode == SolveMode::First {
            return;
        }
    }
    // Interior critical point whose left bracket had no sign change.
    let mut pending: Option<f64> = None;
    for i in 0..=crit.len() {
        let x = if i < crit.len() { crit[i] } else { t1 };
        let fx = q.eval(x);
        let changed = flo != 0.0 && fx != 0.0 && (flo < 0.0) != (fx < 0.0);
        if let Some(c) = pending.take() {
            if !changed && q.touches_zero(c) {
                out.push(c);
                if mode == SolveMode::First {
                    return;
                }
            }
        }
        if changed {
            let r = bracketed_newton(q, lo, x, flo, fx, top);
            out.push(r);
            if mode == SolveMode::First {
                return;
            }
        } else if fx == 0.0 && x > lo {
            out.push(x);
            if mode == SolveMode::First {
                return;
            }
        } else if top && i < crit.len() && fx != 0.0 {
            pending = Some(x);
        }
        lo = x;
        flo = fx;
    }
}

/// The root of `q` in `[a, b]` where `q(a) = fa` and `q(b) = fb` have
/// opposite signs and `q` is monotonic.
fn bracketed_newton(q: &Poly, mut a: f64, mut b: f64, fa: f64, fb: f64, precise: bool) -> f64 {
    let a_negative = fa < 0.0;
    let mut x = a - fa * (b - a) / (fb - fa);
    if !(x > a && x < b) {
        x = 0.5 * (a + b);
    }
    let mut last_step = b - a;
    // Once plain Horner's value is within its error bound its sign is
    // noise (a tight cluster makes that region wide). For the returned roots
    // (`precise`) the value is from there on computed by compensated Horner,
    // accurate to u^2 cond; for critical points the noise level is enough.
    let mut compensated = false;
    for _ in 0..100 {
        let (mut f, mut df, mut bound) = if compensated {
            horner_compensated_with_derivative(q.coeffs(), x)
        } else {
            q.eval_with_derivative_and_bound(x)
        };
        if f.abs() <= bound {
            if compensated || !precise {
                return x;
            }
            compensated = true;
            (f, df, bound) = horner_compensated_with_derivative(q.coeffs(), x);
            if f.abs() <= bound {
                return x;
            }
        }
        if (f < 0.0) == a_negative {
            a = x;
        } else {
            b = x;
        }
        let newton = f / df;
        if newton.abs() <= 2.0 * UNIT_ROUNDOFF * x.abs() {
            // Converged to an ulp. (Checked before the bracket test: with
            // the bracket end at x itself, this step could fall outside.)
            return x - newton;
        }
        let mut xn = x - newton;
        // NaN (df == 0) fails the comparison and falls back to bisection.
        if !(xn > a && xn < b) || (xn - x).abs() > 0.5 * last_step {
            xn = 0.5 * (a + b);
        }
        let step = (xn - x).abs();
        // Quadratic convergence: after a step below 1e-11 |x| the error is
        // far below an ulp (for simple roots), so stop without another
        // evaluation; the bracket width test covers bisection steps.
        if step <= 1e-11 * xn.abs() + f64::MIN_POSITIVE
            || b - a <= 2.0 * UNIT_ROUNDOFF * xn.abs() + f64::MIN_POSITIVE
        {
            if precise && !compensated {
                // The last digits: one Newton step on the compensated value.
                // (Not clamped to the bracket: its ends came from plain
                // signs, themselves off by the plain noise. A step beyond
                // 1e-8 relative is not a last-digit correction: refused.)
                let (f, df, _) = horner_compensated_with_derivative(q.coeffs(), xn);
                let step = f / df;
                if step.abs() <= 1e-8 * xn.abs() {
                    return xn - step;
                }
            }
            return xn;
        }
        last_step = step;
        x = xn;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve(p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> Roots {
        let mut r = Roots::new();
        super::solve_into(p, t0, t1, mode, &mut r);
        r
    }

    #[test]
    fn finds_all_and_first() {
        let p = Poly::from_roots(&[0.1, 0.2, 0.5, 0.9, 1.5, -0.3]);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        assert_eq!(r.len(), 4);
        for (x, e) in r.iter().zip([0.1, 0.2, 0.5, 0.9]) {
            assert!((x - e).abs() < 1e-14, "{r:?}");
        }
        let r = solve(&p, 0.15, 1.0, SolveMode::First);
        assert_eq!(r.len(), 1);
        assert!((r[0] - 0.2).abs() < 1e-14);
    }

    #[test]
    fn tangent_root_is_reported() {
        let p = Poly::from_roots(&[0.3, 0.3, 0.7]);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        // Rounded, the double root is a tangent or two reals ~1e-9 apart.
        assert!(r.len() == 2 || r.len() == 3, "{r:?}");
        assert!((r[0] - 0.3).abs() < 1e-7 && (r[r.len() - 1] - 0.7).abs() < 1e-14);
        let p = Poly::from_roots_and_pairs(&[0.7], &[(0.3, 1e-9)]);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        assert_eq!(r.len(), 2, "near-tangent pair reported: {r:?}");
    }
}
