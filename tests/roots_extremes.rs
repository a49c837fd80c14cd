//! Every solver at the extremes (issue 22): root magnitudes over 1e±150,
//! degree drops, roots at or near the interval ends, near-double real and
//! complex pairs on both sides of the tangent rule's line, huge intervals;
//! no missed and no spurious root in either mode, judged against the exact
//! roots of the f64 polynomial (`rootray::bench::extremes`). Set
//! `ROOTRAY_STRESS=1` for 20x more cases.

use rootray::bench::suites::{generate, reference_roots_dd, root_condition, Case, SuiteKind};
use rootray::poly::{DoubleDouble, Poly, SolveMode, Solver};

fn count(base: usize) -> usize {
    if std::env::var("ROOTRAY_STRESS").is_ok_and(|v| v == "1") {
        base * 20
    } else {
        base
    }
}

const DEGREES: [usize; 9] = [2, 3, 4, 5, 6, 8, 10, 12, 16];

/// `(missed, spurious, reference)` of `s` over `cases`, with the first
/// failing case for the message.
fn run(s: Solver, cases: &[Case], mode: SolveMode) -> (usize, usize, usize, Option<String>) {
    let (mut missed, mut spurious, mut reference) = (0, 0, 0);
    let mut first = None;
    for c in cases {
        let r = s.solve(&c.poly, c.t0, c.t1, mode);
        assert!(r.windows(2).all(|w| w[0] < w[1]), "unsorted {r:?}");
        assert!(r.iter().all(|&x| x >= c.t0 && x <= c.t1));
        let sc = c.score(&r, mode);
        if (sc.missed > 0 || sc.spurious > 0) && first.is_none() {
            first = Some(format!(
                "{:?} on [{:e}, {:e}]: got {:?}, want {:?} (optional {:?})",
                c.poly.coeffs(),
                c.t0,
                c.t1,
                &*r,
                c.expected(mode),
                c.optional
            ));
        }
        missed += sc.missed;
        spurious += sc.spurious;
        reference += sc.reference;
    }
    (missed, spurious, reference, first)
}

#[test]
fn extreme_families_no_miss_no_spurious() {
    let mut failures = Vec::new();
    for kind in SuiteKind::EXTREMES {
        for d in DEGREES {
            if d < kind.min_degree() {
                continue;
            }
            let cases = generate(kind, d, count(60), 22);
            for mode in [SolveMode::All, SolveMode::First] {
                for s in Solver::ALL {
                    let (missed, spurious, reference, first) = run(s, &cases, mode);
                    if missed + spurious > 0 {
                        failures.push(format!(
                            "{s} {} d={d} {mode:?}: missed {missed} spurious {spurious} of {reference}\n    {}",
                            kind.name(),
                            first.unwrap_or_default()
                        ));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn solve_all(p: &[f64], t0: f64, t1: f64) -> Vec<(Solver, SolveMode, Vec<f64>)> {
    let p = Poly::new(p);
    let mut out = Vec::new();
    for s in Solver::ALL {
        for mode in [SolveMode::All, SolveMode::First] {
            out.push((s, mode, s.solve(&p, t0, t1, mode).to_vec()));
        }
    }
    out
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

/// `x^5 + 1e-80 x^6` on `[-1e81, 1e81]`: roots 0 (quintuple) and
/// `-1e80` (condition number 2); the interval ends, where `p` is `1e405`
/// times larger than its rounding, are none.
#[test]
fn huge_interval_ends_are_not_roots() {
    for (s, mode, r) in solve_all(&[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1e-80], -1e81, 1e81) {
        let want: &[f64] = match mode {
            SolveMode::All => &[-1e80, 0.0],
            SolveMode::First => &[-1e80],
        };
        assert_eq!(r.len(), want.len(), "{s} {mode:?} {r:?}");
        assert!(close(r[0], -1e80, 1e-14), "{s} {mode:?} {r:?}");
        if mode == SolveMode::All {
            assert!(r[1].abs() <= 1e-60, "{s} {r:?}");
        }
    }
}

/// `x^8 - 4e38 x` on `[0, 2e12]`: 0 and `(4e38)^(1/7) = 327024.28...`.
#[test]
fn wide_spread_octic() {
    let p = [0.0, -4e38, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
    for (s, mode, r) in solve_all(&p, 0.0, 2e12) {
        let want: &[f64] = match mode {
            SolveMode::All => &[0.0, 327_024.280_452_292],
            SolveMode::First => &[0.0],
        };
        assert_eq!(r.len(), want.len(), "{s} {mode:?} {r:?}");
        for (x, w) in r.iter().zip(want) {
            assert!(
                (x - w).abs() <= 1e-12 * w.abs().max(1e-300),
                "{s} {mode:?} {r:?}"
            );
        }
    }
}

/// `x^5 + 4x - 0.004` on `[0.001, 1000]`: increasing, its root
/// `0.001 - 2.5e-16` (exactly: `p(0.001) > 0`) is within the solvers'
/// end slack of `t0`, so it may be reported there; nothing else may.
#[test]
fn root_just_below_the_interval() {
    for (s, mode, r) in solve_all(&[-0.004, 4.0, 0.0, 0.0, 0.0, 1.0], 0.001, 1000.0) {
        assert!(r.iter().all(|&x| x == 0.001), "{s} {mode:?} {r:?}");
    }
}

/// `7e-14 x^3 + 2 x^2 + 7 x` on `[-1e16, 1e16]`: roots
/// `-2.857e13`, `-3.5` and `0`, fourteen decades apart.
#[test]
fn roots_fourteen_decades_apart() {
    for (s, mode, r) in solve_all(&[0.0, 7.0, 2.0, 7e-14], -1e16, 1e16) {
        let want: &[f64] = match mode {
            SolveMode::All => &[-28_571_428_571_425.07, -3.500_000_000_000_428_5, 0.0],
            SolveMode::First => &[-28_571_428_571_425.07],
        };
        assert_eq!(r.len(), want.len(), "{s} {mode:?} {r:?}");
        for (x, w) in r.iter().zip(want) {
            assert!((x - w).abs() <= 1e-13 * w.abs(), "{s} {mode:?} {r:?}");
        }
    }
}

/// A cubic with a real pair `2.3e-7` apart near 2.28 and its third root
/// near -1.99: exactly two roots in `[0, 10]`. Decided in double-double:
/// the value at the midpoint of the pair is `-5.4e-14`, and at points
/// `1e-9` beyond each root `p` is positive; the evaluation error there is
/// below `1e-29` (degree 3, `Σ|c_i||x|^i < 50`).
#[test]
fn close_real_pair_is_two_roots() {
    let p = [
        10.366_844_198_083_7,
        -3.895_163_388_244_2,
        -2.565_832_500_653_52,
        1.0,
    ];
    let dd: Vec<DoubleDouble> = p.iter().map(|&v| DoubleDouble::new(v)).collect();
    let at = |x: f64| DoubleDouble::horner(&dd, DoubleDouble::new(x)).to_f64();
    let (a, b) = (2.280_018_556_327_972_7, 2.280_018_781_979_113);
    assert!(at(0.5 * (a + b)) < -1e-14);
    assert!(at(a - 1e-9) > 0.0 && at(b + 1e-9) > 0.0);
    assert!(at(0.0) > 0.0 && at(10.0) > 0.0);
    for (s, mode, r) in solve_all(&p, 0.0, 10.0) {
        let want: &[f64] = match mode {
            SolveMode::All => &[a, b],
            SolveMode::First => &[a],
        };
        assert_eq!(r.len(), want.len(), "{s} {mode:?} {r:?}");
        for (x, w) in r.iter().zip(want) {
            // Each root's condition number is about 2e7.
            assert!((x - w).abs() <= 1e-8 * w, "{s} {mode:?} {r:?}");
        }
    }
}

/// A grazing ray through a degree-10 surface: a pair at `t = 4` among
/// eight other roots and pairs on `[0, 8]`, its extremum `k` units of
/// `u Σ|c_i| 4^i` from zero. Complex at 0.5 units (inside the tangent
/// rule's line of 2): a touch at 4, or nothing, may be reported; complex
/// at 9 units (the grazing ray): nothing; real at 9 units: both
/// roots, or one within their conditioning of both.
#[test]
fn grazing_degree_ten_on_both_sides_of_the_line() {
    let others = [0.5, 1.5, 2.75, 6.0, 7.25, 7.75];
    let pairs = [(3.0, 1.5)];
    let rest = Poly::from_roots_and_pairs(&others, &pairs);
    let double = Poly::from_roots_and_pairs(&[&others[..], &[4.0, 4.0]].concat(), &pairs);
    let sigma: f64 = double
        .coeffs()
        .iter()
        .rev()
        .fold(0.0, |m, v| m * 4.0 + v.abs());
    let u = f64::EPSILON / 2.0;
    let delta = |k: f64| (k * u * sigma / rest.eval(4.0).abs()).sqrt();
    let complex = |k: f64| Poly::from_roots_and_pairs(&others, &[pairs[0], (4.0, delta(k))]);
    let real = |k: f64| {
        let d = delta(k);
        Poly::from_roots_and_pairs(&[&others[..], &[4.0 - d, 4.0 + d]].concat(), &pairs)
    };
    let in_range = |r: &[f64]| r.iter().filter(|&&x| (x - 4.0).abs() < 1e-3).count();
    for s in Solver::ALL {
        let r = s.solve(&complex(0.5), 0.0, 8.0, SolveMode::All);
        assert!(in_range(&r) <= 1, "{s} inside the line: {r:?}");
        assert_eq!(r.len() - in_range(&r), 6, "{s} {r:?}");
        let r = s.solve(&complex(9.0), 0.0, 8.0, SolveMode::All);
        assert_eq!(in_range(&r), 0, "{s} beyond the line: {r:?}");
        assert_eq!(r.len(), 6, "{s} {r:?}");
        let d = delta(9.0);
        let r = s.solve(&real(9.0), 0.0, 8.0, SolveMode::All);
        let near: Vec<f64> = r
            .iter()
            .copied()
            .filter(|x| (x - 4.0).abs() < 1e-3)
            .collect();
        assert!(!near.is_empty(), "{s} real pair missed: {r:?}");
        for x in near {
            assert!(
                (x - (4.0 - d)).abs() <= 0.6 * d || (x - (4.0 + d)).abs() <= 0.6 * d,
                "{s} {x} vs 4 ± {d}"
            );
        }
    }
}

/// Every solver in both modes finds exactly the real roots `want` of `p`
/// on `[t0, t1]` (the double-double reference, checked here), each to
/// `max(1e-12, 16 u cond)` relative as the suites judge it.
fn assert_near_double_roots(p: &[f64], t0: f64, t1: f64, want: &[f64]) {
    let dd: Vec<DoubleDouble> = p.iter().map(|&v| DoubleDouble::new(v)).collect();
    let mut reference = reference_roots_dd(&dd, t0, t1);
    reference.sort_by(f64::total_cmp);
    assert_eq!(reference, want, "the double-double reference");
    let poly = Poly::new(p);
    let u = f64::EPSILON / 2.0;
    for (s, mode, r) in solve_all(p, t0, t1) {
        let want = match mode {
            SolveMode::All => want,
            SolveMode::First => &want[..1],
        };
        assert_eq!(r.len(), want.len(), "{s} {mode:?} {r:?}");
        for (x, w) in r.iter().zip(want) {
            let tol = (16.0 * u * root_condition(&poly, *w)).max(1e-12);
            assert!(
                (x - w).abs() <= tol * w.abs(),
                "{s} {mode:?} {r:?}, tolerance {tol:e}"
            );
        }
    }
}

/// A quartic from the `near-double` family (stress run) with a real pair
/// `7.3e-6` apart at 4.48: its factorisation was accepted with a backward
/// error that put the pair `3.2e-6` apart, and the polish could not move
/// seeds from inside the pair (each Newton step overshoots to a larger
/// residual); the pair is now seeded from the compensated local model.
#[test]
fn quartic_near_double_pair_from_an_inexact_factor() {
    assert_near_double_roots(
        &[
            541.5985895561704,
            -435.38380884176496,
            133.4856036642019,
            -18.606486587036294,
            1.0,
        ],
        0.0,
        8.0,
        &[4.4813152342343265, 4.481322565493931],
    );
}

/// Degree 12 (`near-double` stress case): a real pair `3.7e-6` apart at
/// 2.61 where Laguerre stopped at the pair's midpoint off the axis
/// (`2.6138792 + 5.3e-6 i`, inside its convergence disc) and deflated it
/// as a conjugate pair: both roots were lost.
#[test]
fn laguerre_near_double_pair_degree_twelve() {
    assert_near_double_roots(
        &[
            -10740480.322634699,
            -6000058.527622003,
            20588606.60617305,
            -16875482.068913303,
            8491654.563016566,
            -3093185.5366717223,
            858152.4366864992,
            -188354.90200595092,
            32567.490305234493,
            -4396.208611436071,
            445.1886939404117,
            -30.108568549573913,
            1.0,
        ],
        0.0,
        8.0,
        &[2.6138773358744563, 2.613881034987032, 7.624517776630153],
    );
}

/// Degree 16 (`near-double` stress case): a real pair `2.1e-5` apart at
/// 0.669, the same Laguerre stop between the pair (`0.6693652 - 5.5e-6 i`).
#[test]
fn laguerre_near_double_pair_degree_sixteen() {
    assert_near_double_roots(
        &[
            0.052759350731365805,
            -0.6859457026592032,
            4.399662371930474,
            -18.549205106275693,
            57.677008712128426,
            -140.42310716777808,
            276.8951953266019,
            -450.5003378781699,
            609.7392513832569,
            -686.7018936623986,
            639.1475573793663,
            -484.69202498939205,
            292.5219667040008,
            -135.3425700269009,
            45.12428644726677,
            -9.661439703152318,
            1.0,
        ],
        0.0,
        1.0,
        &[0.6693547830310047, 0.6693756357470203],
    );
}
