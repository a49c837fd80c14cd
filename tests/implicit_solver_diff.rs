//! The root isolation of `src/implicit/solve.rs` against the solver it
//! replaced (kept below as it was, on the same tape evaluation, but with the
//! touch rule both share: a narrow segment whose enclosure holds 0 holds a
//! touch) over random
//! rays through several functions: a gyroid sheet, a sphere, a torus, a
//! `sin(1/r)`-like oscillation, a function that only touches 0 (a squared
//! sphere), a thin shell and a function undefined on half of space; plus
//! rays grazing a sphere. Every root the old solver finds, the new one finds
//! at the same `t` within the two roots' reported widths, of the same kind,
//! and nothing else (so it finds no root where the old one certified there
//! is none); its `First` search gives the old first root, and its `Any`
//! search says "hit" exactly when the old one found a root, near one of
//! them.

use std::collections::HashMap;

use rootray::bench::suites::Rng;
use rootray::implicit::solve::{self, RayFunction, Root, RootKind, Want};
use rootray::implicit::surface::{slabs, Buffers, TapeRay};
use rootray::implicit::{compile, Interval, Tape};
use rootray::math::{Aabb, DVec3, Ray};

/// The solver before: depth-first bisection, and Newton refinement that
/// bisects whenever a step would land within `dt_min / 4` of an end.
// `!(t0 <= t1)` is true for NaN, as in `src/implicit`.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
mod old {
    use super::*;

    pub const MAX_EVALS: u32 = 1 << 16;

    fn inside(v: f64) -> bool {
        v < 0.0
    }

    fn refine(
        g: &mut impl RayFunction,
        mut a: f64,
        mut b: f64,
        ga: f64,
        dt_min: f64,
    ) -> (f64, f64) {
        let a_in = inside(ga);
        let mut x = 0.5 * (a + b);
        for _ in 0..200 {
            let (v, dv) = g.value_deriv(x);
            if v == 0.0 {
                return (x, 0.0);
            }
            if v.is_nan() {
                b = x;
            } else if inside(v) == a_in {
                a = x;
            } else {
                b = x;
            }
            if b - a <= dt_min {
                break;
            }
            let n = x - v / dv;
            x = if n > a && n < b && n.is_finite() {
                n
            } else {
                0.5 * (a + b)
            };
            if (x - a).min(b - x) < 0.25 * dt_min {
                x = 0.5 * (a + b);
            }
        }
        (0.5 * (a + b), b - a)
    }

    /// All roots in increasing `t`; `Err` if the evaluation budget ran out.
    pub fn find_roots(
        g: &mut impl RayFunction,
        t0: f64,
        t1: f64,
        dt_min: f64,
        out: &mut Vec<Root>,
    ) -> Result<(), ()> {
        if !(t0 <= t1) {
            return Ok(());
        }
        let mut stack: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(64);
        stack.push((t0, t1, g.value(t0), g.value(t1)));
        let mut evals = 0u32;
        while let Some((a, b, ga, gb)) = stack.pop() {
            evals += 1;
            if evals > MAX_EVALS {
                return Err(());
            }
            let e = g.enclose(Interval::new(a, b), 0.5 * (a + b));
            let (v, dv) = (e.v, e.d);
            if v.is_empty() || !v.contains_zero() {
                continue;
            }
            let defined = !ga.is_nan() && !gb.is_nan();
            let narrow = b - a <= dt_min;
            if defined && (!dv.contains_zero() || narrow) {
                if inside(ga) != inside(gb) {
                    let (t, width) = refine(g, a, b, ga, dt_min);
                    out.push(Root {
                        t,
                        kind: RootKind::Crossing {
                            entering: !inside(ga),
                        },
                        width,
                    });
                    continue;
                }
                if !dv.contains_zero() {
                    continue;
                }
            }
            if narrow {
                let m = 0.5 * (a + b);
                let gm = g.value(m);
                let best = [(a, ga), (m, gm), (b, gb)]
                    .into_iter()
                    .filter(|(_, v)| !v.is_nan())
                    .min_by(|x, y| x.1.abs().total_cmp(&y.1.abs()));
                if let Some((t, _)) = best {
                    out.push(Root {
                        t,
                        kind: RootKind::Touch,
                        width: b - a,
                    });
                }
                continue;
            }
            let m = 0.5 * (a + b);
            let gm = g.value(m);
            stack.push((m, b, gm, gb));
            stack.push((a, m, ga, gm));
        }
        Ok(())
    }
}

/// How far from `t` the computed `g` cannot be told apart from 0: its
/// rounding enclosure at `t` over `|g'(t)|` (the term `hit()` adds to a
/// hit's error). A bracket of width 0 is an exact zero of the computed
/// function, and where a ray grazes the surface several floats are.
fn band(g: &mut TapeRay, t: f64) -> f64 {
    let r = g.rounding(t).width();
    let (_, d) = g.value_deriv(t);
    let b = r / d.abs();
    if b.is_nan() {
        f64::INFINITY
    } else {
        b
    }
}

/// The same root: kind, and `t` within both brackets (and, for a crossing,
/// both rounding bands).
fn same(g: &mut TapeRay, old: &Root, new: &Root) -> bool {
    if old.kind != new.kind {
        return false;
    }
    let d = (old.t - new.t).abs();
    d <= old.width + new.width
        || matches!(old.kind, RootKind::Crossing { .. })
            && d <= old.width + new.width + band(g, old.t) + band(g, new.t)
}

struct Case {
    name: &'static str,
    tape: Tape,
    bounds: Aabb,
}

fn case(name: &'static str, expr: &str, lo: f64, hi: f64) -> Case {
    Case {
        name,
        tape: compile(expr, &HashMap::new()).unwrap(),
        bounds: Aabb::new(DVec3::splat(lo), DVec3::splat(hi)),
    }
}

/// Compares the solvers on one ray; returns the number of old roots, or
/// `None` if the old solver ran out of its evaluation budget (the new one,
/// bisecting the same way, does too).
fn compare(c: &Case, ray: &Ray, buf: &mut Buffers) -> Option<usize> {
    let Some((t0, _, t1, _)) = slabs(&c.bounds, ray) else {
        return Some(0);
    };
    let scale = c.bounds.min.abs().max(c.bounds.max.abs()).max_element();
    let dt_min = solve::min_width(
        ray.origin.abs().max_element(),
        ray.dir.abs().max_element(),
        t0.abs().max(t1.abs()),
        scale,
    );
    let mut g = TapeRay {
        tape: &c.tape,
        o: ray.origin,
        d: ray.dir,
        buf,
    };
    let mut old = Vec::new();
    old::find_roots(&mut g, t0, t1, dt_min, &mut old).ok()?;
    let search = |g: &mut TapeRay, want| {
        let mut r = Vec::new();
        solve::find_roots(g, t0, t1, dt_min, want, &mut r);
        r
    };
    let all = search(&mut g, Want::All);
    let context = || {
        format!(
            "{} on {ray:?} in [{t0}, {t1}]:\nold {old:?}\nnew {all:?}",
            c.name
        )
    };
    assert_eq!(old.len(), all.len(), "{}", context());
    for (o, n) in old.iter().zip(&all) {
        assert!(same(&mut g, o, n), "{}", context());
        assert!(n.width <= dt_min || n.width == o.width, "{}", context());
    }
    let first = search(&mut g, Want::First);
    assert_eq!(first.len(), old.len().min(1), "First: {}", context());
    if let (Some(o), Some(n)) = (old.first(), first.first()) {
        assert!(same(&mut g, o, n), "First {n:?}: {}", context());
    }
    let any = search(&mut g, Want::Any);
    assert_eq!(any.len(), old.len().min(1), "Any: {}", context());
    if let Some(n) = any.first() {
        let near = |g: &mut TapeRay, o: &Root| {
            (o.t - n.t).abs() <= o.width + n.width + band(g, o.t) + band(g, n.t)
        };
        assert!(
            old.iter().any(|o| near(&mut g, o)),
            "Any {n:?}: {}",
            context()
        );
    }
    Some(old.len())
}

#[test]
fn the_new_solver_finds_exactly_the_roots_of_the_old_one() {
    let cases = [
        case(
            "gyroid",
            "abs(sin(2.5*x)*cos(2.5*y) + sin(2.5*y)*cos(2.5*z) + sin(2.5*z)*cos(2.5*x)) - 0.3",
            -2.0,
            2.0,
        ),
        case("sphere", "x^2 + y^2 + z^2 - 1", -1.2, 1.2),
        case(
            "torus",
            "(x^2 + y^2 + z^2 + 1 - 0.16)^2 - 4*(x^2 + y^2)",
            -1.5,
            1.5,
        ),
        case("sin(1/r)", "z - 0.4*sin(1/(x^2 + y^2 + 0.01))", -1.0, 1.0),
        case("touching", "(x^2 + y^2 + z^2 - 1)^2", -1.2, 1.2),
        case(
            "thin shell",
            "abs(sqrt(x^2 + y^2 + z^2) - 1) - 0.002",
            -1.1,
            1.1,
        ),
        case("half-defined", "sqrt(x) + y^2 + z^2 - 1", -1.2, 1.2),
    ];
    let mut rng = Rng::new(2024);
    let mut buf = Buffers::default();
    for c in &cases {
        let (mut rays, mut roots) = (0, 0);
        for _ in 0..1500 {
            let ray = rng.ray_at(4.0, 1.2);
            roots += compare(c, &ray, &mut buf).unwrap_or_else(|| {
                panic!("{}: the old solver ran out of budget on {ray:?}", c.name)
            });
            rays += 1;
        }
        eprintln!("{}: {rays} rays, {roots} roots agree", c.name);
        assert!(roots > 100, "{}: too few roots to compare", c.name);
    }
}

#[test]
fn rays_grazing_a_sphere_agree() {
    // Rays passing the centre at distance 1 + e, e from -1e-6 to 1e-6 and
    // exactly 0: two close crossings, a tangent touch, or nothing. Grazing
    // the squared sphere, the interval of x² + y² + z² - 1 (x, y, z taken
    // as independent) straddles 0 on every segment wider than about e, and
    // exactly tangent the function is 0 within rounding along some 1e-8 of
    // the ray: there the budget stops both solvers (about 40 % of these
    // rays), and those rays are counted, not compared.
    let cases = [
        case("sphere", "x^2 + y^2 + z^2 - 1", -1.2, 1.2),
        case("touching", "(x^2 + y^2 + z^2 - 1)^2", -1.2, 1.2),
    ];
    let mut rng = Rng::new(7);
    let mut buf = Buffers::default();
    for c in &cases {
        let (mut roots, mut over_budget) = (0, 0);
        for i in 0..800 {
            let dir = rng.unit_vector();
            let side = dir.any_orthonormal_vector();
            let e = if i % 8 == 0 {
                0.0
            } else {
                rng.range(-1e-6, 1e-6)
            };
            let ray = Ray::new(side * (1.0 + e) - dir * 3.0, dir);
            match compare(c, &ray, &mut buf) {
                Some(n) => roots += n,
                None => over_budget += 1,
            }
        }
        eprintln!(
            "{} grazing: {roots} roots agree, {over_budget} rays over the budget",
            c.name
        );
        assert!(over_budget < 400 && roots > 500, "{}", c.name);
    }
}
