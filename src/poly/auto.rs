//! `Solver::Auto`: the solver measured best (time at equal or better
//! accuracy, `docs/benchmarks.md`) for each degree and mode.

use super::{analytic, yuksel, Poly, Roots, SolveMode};

pub fn solve(p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> Roots {
    match p.degree() {
        0..=2 => analytic::solve(p, t0, t1, mode),
        _ => yuksel::solve(p, t0, t1, mode),
    }
}
