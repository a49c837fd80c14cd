//! A fixed list of polynomials solved by one solver, to be counted by
//! cachegrind: the instructions per solve of `Solver::solve_into`.
//!
//! ```text
//! cargo build --release --example solve_instructions
//! valgrind --tool=cachegrind --cache-sim=no target/release/examples/solve_instructions sturm tangle first 1
//! valgrind --tool=cachegrind --cache-sim=no target/release/examples/solve_instructions sturm tangle first 11
//! ```
//!
//! The difference of the two totals divided by 10 times the list's length
//! (printed) is the cost per solve with the set-up (generating the list)
//! subtracted. The lists:
//!
//! * `torus`: the ray quartics of a torus (R = 1, r = 0.3) for 1024 rays
//!   from 6 units away aimed into its box (those of `benches/primitives.rs`),
//!   on the conditioned segment `[0, 1]` as the renderer forms them;
//! * `tangle`: likewise for the tangle cube of
//!   `benches/povray/scenes/poly-sturm.kdl`, rays from 10 units away;
//! * `deg6`, `deg10`, `deg16`: 64 cases of every from-roots suite of
//!   `rootray::bench::suites` at that degree.
//!
//! A ray missing the box gives no polynomial; the list keeps the rest.

use std::hint::black_box;

use rootray::bench::suites::{generate, Rng, SuiteKind};
use rootray::math::{Aabb, DVec3};
use rootray::poly::{Poly, Roots, SolveMode, Solver};
use rootray::shapes::algebraic::{parse, Algebraic, NormalMethod};
use rootray::shapes::raypoly::PolynomialSurface;
use rootray::shapes::torus::Torus;

const RAYS: usize = 1024;

/// `(p, t0, t1)` for the rays of `rng` that meet the surface's box.
fn ray_polys<S: PolynomialSurface>(s: &S, dist: f64, spread: f64) -> Vec<(Poly, f64, f64)> {
    let mut rng = Rng::new(42);
    (0..RAYS)
        .filter_map(|_| {
            let ray = rng.ray_at(dist, spread);
            let seg = s.segment(&ray, 0.0, f64::INFINITY)?;
            let (s0, s1) = seg.s_range();
            Some((s.segment_poly(&seg), s0, s1))
        })
        .collect()
}

fn list(name: &str) -> Option<Vec<(Poly, f64, f64)>> {
    let suites = |degree: usize| {
        SuiteKind::FROM_ROOTS
            .iter()
            .flat_map(|&k| generate(k, degree, 64, 7))
            .map(|c| (c.poly, c.t0, c.t1))
            .collect()
    };
    Some(match name {
        "torus" => ray_polys(&Torus::new(1.0, 0.3, Solver::Sturm), 6.0, 1.3),
        "tangle" => {
            let f = parse::parse("x^4 - 5*x^2 + y^4 - 5*y^2 + z^4 - 5*z^2 + 11.8", &[]).ok()?;
            let bounds = Aabb::new(DVec3::splat(-2.4), DVec3::splat(2.4));
            let a = Algebraic::new(f, bounds, None, Solver::Sturm, NormalMethod::Gradient);
            ray_polys(&a, 10.0, 2.4)
        }
        "deg6" => suites(6),
        "deg10" => suites(10),
        "deg16" => suites(16),
        _ => return None,
    })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: solve_instructions SOLVER torus|tangle|deg6|deg10|deg16 all|first REPS";
    let parsed = (|| {
        let solver: Solver = args.get(1)?.parse().ok()?;
        let polys = list(args.get(2)?)?;
        let mode: SolveMode = args.get(3)?.parse().ok()?;
        let reps: usize = args.get(4)?.parse().ok()?;
        Some((solver, polys, mode, reps))
    })();
    let Some((solver, polys, mode, reps)) = parsed else {
        eprintln!("{usage}");
        std::process::exit(2);
    };
    let mut roots = Roots::new();
    let mut found = 0usize;
    for _ in 0..reps {
        for (p, t0, t1) in &polys {
            solver.solve_into(black_box(p), *t0, *t1, mode, &mut roots);
            found += black_box(&roots).len();
        }
    }
    println!(
        "{solver} {} {mode:?}: {} polynomials, {found} roots over {reps} reps",
        args[2],
        polys.len()
    );
}
