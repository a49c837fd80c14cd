//! The closed-form fast path of [`Solver::solve`](super::Solver::solve):
//! a degree-2, 3 or 4 polynomial solved by `Auto` or `Analytic` takes the
//! whole of `solve` (conditioning, the quartic certificate, the closed
//! form, polish, interval ends, sorting) on a fixed-size array, so the
//! slice kernels it shares with the general path inline with their loops
//! unrolled and nothing is copied into a 17-coefficient [`Poly`](super::Poly).
//!
//! The general path's copies, out-of-line conditioning and dispatch cost
//! more than the closed form itself at these degrees (the figures are in
//! `docs/benchmarks.md`), and every quadric and torus hit in the renderer is
//! such a polynomial.
//!
//! Each degree has its own entry point, so a quadratic does not pay the
//! quartic's register saves and stack frame. Only input whose leading term
//! is negligible to rounding on the interval (the general conditioning
//! drops it: a lower degree) goes to the general path; test
//! `fast_path_matches_general_path` checks that both paths give the same
//! bits.

use super::analytic;
use super::dispatch::cpu_dispatch;
use super::ordered::max_sel;
use super::polynomial::conditioning;
use super::quartic::certainly_rootless;
use super::wide_range::variable_scale_exponent;
use super::{Roots, SolveMode};

/// `Solver::solve_into` for `Auto` and `Analytic` on `p` (constant term
/// first, as given: unconditioned) of degree 2 to 4. Returns `false`, with
/// `out` empty, when the general path must take it (other degrees, and the
/// degree drops above).
#[inline]
pub(crate) fn solve_into(p: &[f64], t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) -> bool {
    if let Ok(c) = <&[f64; 5]>::try_from(p) {
        quartic(c, t0, t1, mode, out)
    } else if let Ok(c) = <&[f64; 3]>::try_from(p) {
        quadratic(c, t0, t1, mode, out)
    } else if let Ok(c) = <&[f64; 4]>::try_from(p) {
        cubic(c, t0, t1, mode, out)
    } else {
        false
    }
}

// Features as in [`analytic::solve_into`].
cpu_dispatch! {
    fn quadratic(p: &[f64; 3], t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) -> bool = solve_body<3>["fma"];
}
cpu_dispatch! {
    fn cubic(p: &[f64; 4], t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) -> bool = solve_body<4>["fma"];
}
cpu_dispatch! {
    fn quartic(p: &[f64; 5], t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) -> bool = solve_body<5>["fma"];
}

/// The steps of `Solver::solve_into` (`prepare`, the certificate,
/// `analytic::solve_into`, the interval ends and `finalize`), each decided
/// exactly as there, so both paths return the same bits.
#[inline(always)]
fn solve_body<const N: usize, const FMA: bool>(
    p: &[f64; N],
    t0: f64,
    t1: f64,
    mode: SolveMode,
    out: &mut Roots,
) -> bool {
    out.clear();
    if !(t0.is_finite() && t1.is_finite() && t0 <= t1) {
        return true;
    }
    // NaN or an infinity: no roots. A leading term negligible to rounding
    // on the interval is trimmed by the general path (degree drop).
    let x_max = max_sel(t0.abs(), t1.abs());
    let Some((deg, k)) = conditioning(p, x_max) else {
        return true;
    };
    // An interval so wide that the terms overflow is solved in a scaled
    // variable by the general path.
    if deg + 1 != N || variable_scale_exponent(deg, x_max).is_some() {
        return false;
    }
    let q = p.map(|c| c * k);
    // (Quartics only; `false` at once for the other lengths.)
    if certainly_rootless(&q) {
        return true;
    }
    analytic::solve_coeffs(&q, t0, t1, mode, out);
    super::add_end_roots_and_finalize(&q, t0, t1, mode, out);
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::{Poly, Solver};

    #[test]
    fn fast_path_matches_general_path() {
        // `solve_into` must return exactly what `Solver::solve` computes
        // without it: its general path (prepare, certificate, analytic,
        // ends, finalize) on the same input.
        let cases: [&[f64]; 17] = [
            &[1.0, 2.0, 3.0, 4.0],
            &[0.0, 0.25, 0.75, 1.5],
            &[0.3, 0.5, 0.7, 1e9],
            &[0.25, 0.25, 0.75, 1.5],
            &[-1e-3, 1e-3, 7.0, 7.0001],
            &[0.3, 0.3, -2.0, 5.0],
            &[200.0, 200.5, 201.0, 201.25],
            &[0.1, 0.4, 0.4, 0.4],
            &[0.1, 0.4, 0.4],
            &[0.0, 0.37, 1e7],
            &[0.4, 0.4000001, -3.0],
            &[200.0, 200.5, 201.0],
            &[0.25, 0.75],
            &[0.4, 0.4],
            &[0.0, 0.3],
            &[-1e-9, 1e9],
            &[0.35, 300.0],
        ];
        for roots in cases {
            let p = Poly::from_roots(roots).scale(-3.0);
            for (t0, t1) in [(0.0, 1.0), (-10.0, 300.0), (0.35, 0.45)] {
                for mode in [SolveMode::All, SolveMode::First] {
                    let mut fast = Roots::new();
                    assert!(solve_into(p.coeffs(), t0, t1, mode, &mut fast), "{roots:?}");
                    let mut general = Roots::new();
                    Solver::Analytic.solve_general(&p, t0, t1, mode, &mut general);
                    assert_eq!(fast, general, "{roots:?} on [{t0}, {t1}] {mode:?}");
                    assert_eq!(fast, Solver::Analytic.solve(&p, t0, t1, mode));
                }
            }
        }
    }

    #[test]
    fn general_path_takes_only_degree_drops() {
        // `Some(roots)` if the fast path answered on [0, 1] (`All` mode),
        // `None` if it left `p` to the general path.
        let fast = |p: &[f64]| {
            let mut r = Roots::new();
            solve_into(p, 0.0, 1.0, SolveMode::All, &mut r).then(|| r.to_vec())
        };
        // A leading term below rounding on the interval: the general
        // conditioning makes these a cubic and a linear polynomial.
        assert_eq!(fast(&[0.1, -1.0, 1.0, 0.5, 1e-20]), None);
        assert_eq!(fast(&[0.1, -1.0, 1e-20]), None);
        // Other degrees are not taken at all.
        assert_eq!(fast(&[0.1, -1.0]), None);
        assert_eq!(fast(&[0.1, -1.0, 0.0, 0.0, 0.0, 1.0]), None);
        // Zero roots and leading terms the closed form drops (but the
        // polish keeps) stay on the fast path.
        let zero_root = Poly::from_roots(&[0.0, 0.5, 0.7, 2.0]);
        assert_eq!(fast(zero_root.coeffs()).map(|r| r.len()), Some(3));
        assert!(fast(&[0.1, -1.0, 1.0, 0.0, 1e-9]).is_some());
        let zero_root = Poly::from_roots(&[0.0, 0.5]);
        assert_eq!(fast(zero_root.coeffs()), Some(vec![0.0, 0.5]));
        // Bad input is answered here: no roots.
        assert_eq!(fast(&[f64::NAN, 1.0, 1.0, 1.0, 1.0]), Some(vec![]));
        assert_eq!(fast(&[1.0, f64::INFINITY, 1.0]), Some(vec![]));
        let mut r = Roots::new();
        assert!(solve_into(
            &[1.0, -4.0, 1.0, 1.0, 1.0],
            1.0,
            0.0,
            SolveMode::All,
            &mut r
        ));
        assert!(r.is_empty());
        assert!(solve_into(
            &[-0.25, 0.0, 1.0],
            f64::NAN,
            1.0,
            SolveMode::All,
            &mut r
        ));
        assert!(r.is_empty());
    }
}
