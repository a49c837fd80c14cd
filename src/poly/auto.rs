//! `Solver::Auto`: the solver measured best for each degree and mode
//! (fewest missed roots, then accuracy, then time; `docs/benchmarks.md`).
//!
//! * Degree <= 4: `Analytic` — no misses on any suite, the best p99 error,
//!   and 1.3–2.8x faster than `Yuksel` in `All` mode. In `First` mode
//!   `Yuksel` stops at the first bracket and is within noise of it, so
//!   `Analytic` serves both modes.
//! * Degree >= 5: `Yuksel` — no misses up to degree 10, and at 16 fewer
//!   than every solver but `Sturm` (`Laguerre` misses 3.5x more; `Sturm`
//!   misses 10x fewer but is 13x slower). With its lockstep Laguerre
//!   iterations (`yuksel.rs`) it is 1.5x (degree 6) to 2.0x (degree 16)
//!   faster than the previous Newton version, and faster than both
//!   third-party baselines at every degree: `polycool` by 1.35–3.6x, the
//!   `roots` crate by 1.2–1.4x at degrees 6–10 and 1.05–1.07x at 16 (thin:
//!   the machine's noise is of that order), while the latter misses
//!   71–90 % of the roots. (`run_roots_bench(false)`, 2 shared cores, 2026-12-16.)
//!   Bernstein/Descartes subdivision was not tried: the `magnitudes` suite
//!   (roots over 12 decades on `[0, 2e6]`) needs deep subdivision, and
//!   tangent roots would need the derivative levels anyway.

use super::{analytic, yuksel, Poly, Roots, SolveMode};

pub fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    match p.degree() {
        0..=4 => analytic::solve_into(p, t0, t1, mode, out),
        _ => yuksel::solve_into(p, t0, t1, mode, out),
    }
}
