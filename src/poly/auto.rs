//! `Solver::Auto`: the solver measured best for each degree and mode
//! (fewest missed roots, then accuracy, then time; `docs/benchmarks.md`).
//!
//! * Degree <= 4: `Analytic` — no misses on any suite, the best p99 error,
//!   and 1.3–2.8x faster than `Yuksel` in `All` mode. In `First` mode
//!   `Yuksel` stops at the first bracket and is within noise of it, so
//!   `Analytic` serves both modes.
//! * Degree >= 5: `Yuksel` — no misses up to degree 10 and the fewest at 16
//!   (`Laguerre` is faster at 16 but misses 3.5x more roots).

use super::{analytic, yuksel, Poly, Roots, SolveMode};

pub fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    match p.degree() {
        0..=4 => analytic::solve_into(p, t0, t1, mode, out),
        _ => yuksel::solve_into(p, t0, t1, mode, out),
    }
}
