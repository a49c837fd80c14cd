//! `Solver::Auto`: the solver measured best for each degree and mode
//! (fewest missed roots, then accuracy, then time; `docs/benchmarks.md`).
//!
//! * Degree <= 4: `Analytic` — no misses on any suite, the best p99 error,
//!   2.3x faster than `Yuksel` and 4.8x than `Laguerre` on the mean over
//!   the degree-4 suites, in both modes (the certified no-root test lets a
//!   missed torus skip the closed form); degree-4 input takes the fast
//!   path of [`quartic`](super::quartic) before it gets here.
//! * Degree >= 5 with roots spread over more than six decades inside the
//!   interval (estimated from the coefficients' exponents): `Laguerre`,
//!   see [`WIDE_SPREAD_LOG2`].
//! * Degree >= 5 otherwise: `Yuksel` — no misses up to degree 10, and at
//!   16 fewer than every solver but `Sturm` (`Laguerre` misses 3.7x more;
//!   `Sturm` 10x fewer but is 15x slower).
//!
//! With both rules `Auto` is faster than the third-party baselines at
//! degrees 6–16, and those baselines miss roots it finds (the sweeps are in
//! `docs/benchmarks.md`, "Auto against the baselines"). Bernstein/Descartes
//! subdivision was not tried: the `magnitudes` suite (roots over 12 decades
//! on `[0, 2e6]`) needs deep subdivision, and tangent roots would need the
//! derivative levels anyway.

use super::analytic::binary_exponent;
use super::{analytic, laguerre, yuksel, Poly, Roots, SolveMode};

pub fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    match p.degree() {
        0..=4 => analytic::solve_into(p, t0, t1, mode, out),
        _ if root_spread_log2(p, t0.abs().max(t1.abs())) > WIDE_SPREAD_LOG2 => {
            laguerre::solve_into(p, t0, t1, mode, out)
        }
        _ => yuksel::solve_into(p, t0, t1, mode, out),
    }
}

/// Root magnitudes spread over more than `2^20` (six decades) inside the
/// interval: `Yuksel`'s brackets then span decades and its steps crawl
/// (geometric bisection), while `Laguerre` converges from anywhere; on the
/// `magnitudes` suite (roots `1e-6..1e6`) it is 1.4–2.6x faster at degrees
/// 6–16 with no miss and equal or lower error (`docs/benchmarks.md`).
const WIDE_SPREAD_LOG2: f64 = 20.0;

/// `log2` of (an upper bound of the root magnitudes that can lie in the
/// interval, `min(Fujiwara bound, x_max)`) over (a lower bound of the
/// nonzero root magnitudes, Fujiwara's bound of the reciprocal
/// polynomial), from the coefficients' binary exponents only: a cheap
/// estimate, exact to a factor of a few, of how many octaves the roots
/// that matter span. Roots at 0 (trailing zero coefficients) are ignored.
fn root_spread_log2(p: &Poly, x_max: f64) -> f64 {
    const INV: [f64; 17] = [
        0.0,
        1.0,
        1.0 / 2.0,
        1.0 / 3.0,
        1.0 / 4.0,
        1.0 / 5.0,
        1.0 / 6.0,
        1.0 / 7.0,
        1.0 / 8.0,
        1.0 / 9.0,
        1.0 / 10.0,
        1.0 / 11.0,
        1.0 / 12.0,
        1.0 / 13.0,
        1.0 / 14.0,
        1.0 / 15.0,
        1.0 / 16.0,
    ];
    let c = p.coeffs();
    let n = p.degree();
    let z = c.iter().take_while(|&&v| v == 0.0).count();
    let (Some(e_lead), Some(e_low)) = (binary_exponent(c[n]), binary_exponent(c[z])) else {
        return 0.0;
    };
    let (mut upper, mut lower) = (f64::NEG_INFINITY, f64::INFINITY);
    for (i, &v) in c.iter().enumerate().take(n).skip(z) {
        if let Some(e) = binary_exponent(v) {
            // |c_i / c_n|^(1/(n-i)) and |c_z / c_i|^(1/(i-z)).
            upper = upper.max((e - e_lead) as f64 * INV[n - i]);
            if i > z {
                lower = lower.min((e_low - e) as f64 * INV[i - z]);
            }
        }
    }
    lower = lower.min((e_low - e_lead) as f64 * INV[n - z]);
    let upper = (upper + 1.0).min(binary_exponent(x_max).map_or(f64::INFINITY, f64::from));
    upper - (lower - 1.0)
}
