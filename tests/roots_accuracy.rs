//! Accuracy and robustness of every solver against roots known by
//! construction (double-double coefficients) or computed in double-double
//! (torus rays). Set `ROOTRAY_STRESS=1` for 20x more cases.

use proptest::prelude::*;
use rootray::bench::suites::{generate, root_condition, Case, SuiteKind};
use rootray::poly::sturm::count_roots;
use rootray::poly::{Poly, SolveMode, Solver};

fn count(base: usize) -> usize {
    if std::env::var("ROOTRAY_STRESS").is_ok_and(|v| v == "1") {
        base * 20
    } else {
        base
    }
}

/// Totals of one solver over a suite.
struct Totals {
    max_err: f64,
    /// Worst ratio of a root's error to what its conditioning allows:
    /// `1e-12` for well-conditioned roots (`cond <= 1e3`), `64 u cond`
    /// beyond (a backward-stable solver's forward error).
    worst_vs_cond: f64,
    missed: usize,
    spurious: usize,
    reference: usize,
}

fn allowed_error(cond: f64) -> f64 {
    if cond <= 1e3 {
        1e-12
    } else {
        64.0 * f64::EPSILON * 0.5 * cond
    }
}

fn run(s: Solver, cases: &[Case], mode: SolveMode) -> Totals {
    let mut t = Totals {
        max_err: 0.0,
        worst_vs_cond: 0.0,
        missed: 0,
        spurious: 0,
        reference: 0,
    };
    for c in cases {
        let r = s.solve(&c.poly, c.t0, c.t1, mode);
        assert!(r.windows(2).all(|w| w[0] < w[1]), "unsorted {r:?}");
        assert!(r.iter().all(|&x| x >= c.t0 && x <= c.t1));
        let sc = c.score(&r, mode);
        t.max_err = sc.errors.iter().fold(t.max_err, |m, &e| m.max(e));
        for (&e, &k) in sc.errors.iter().zip(&sc.conds) {
            t.worst_vs_cond = t.worst_vs_cond.max(e / allowed_error(k));
        }
        t.missed += sc.missed;
        t.spurious += sc.spurious;
        t.reference += sc.reference;
    }
    t
}

/// The solvers valid at every degree.
const ITERATIVE: [Solver; 4] = [
    Solver::Auto,
    Solver::Yuksel,
    Solver::Sturm,
    Solver::Laguerre,
];

#[test]
fn torus_suites_no_miss_and_conditioned_accuracy() {
    for shifted in [false, true] {
        for kind in SuiteKind::torus(shifted) {
            let cases = generate(kind, 4, count(300), 7);
            for mode in [SolveMode::All, SolveMode::First] {
                for s in Solver::ALL {
                    let t = run(s, &cases, mode);
                    let name = kind.name();
                    assert_eq!(t.missed, 0, "{s} {name} {mode:?} missed");
                    assert_eq!(t.spurious, 0, "{s} {name} {mode:?} spurious");
                    if shifted {
                        // The origin shift is what buys full precision:
                        // 1e-13 (grazing pairs ~1e-6 apart: 1e-8, as the
                        // rounding of the shifted ray itself moves them).
                        // The reference is the *unshifted* ray's, so this is
                        // end-to-end accuracy.
                        let bound = match kind {
                            SuiteKind::TorusGrazing { .. } => 1e-8,
                            _ => 1e-13,
                        };
                        assert!(
                            t.max_err <= bound,
                            "{s} {name} {mode:?} err {:e}",
                            t.max_err
                        );
                    } else {
                        // Reference and input are the same polynomial here:
                        // the error must be what its conditioning allows.
                        assert!(
                            t.worst_vs_cond <= 1.0,
                            "{s} {name} {mode:?} {}",
                            t.worst_vs_cond
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn well_separated_roots_full_accuracy() {
    for d in [1, 2, 3, 4, 5, 6, 8] {
        let cases = generate(SuiteKind::Random, d, count(200), 11);
        for s in ITERATIVE.into_iter().chain([Solver::Analytic]) {
            if s == Solver::Analytic && d > 4 {
                continue;
            }
            for mode in [SolveMode::All, SolveMode::First] {
                let t = run(s, &cases, mode);
                assert_eq!(t.missed, 0, "{s} d={d} {mode:?}");
                assert_eq!(t.spurious, 0, "{s} d={d} {mode:?}");
                // Roots >= 0.02 apart in [-0.2, 1.2]: 1e-12 where the root
                // is well-conditioned, 64 u cond beyond.
                assert!(
                    t.worst_vs_cond <= 1.0,
                    "{s} d={d} {mode:?} {}",
                    t.worst_vs_cond
                );
            }
        }
    }
}

/// Every from-roots suite at every benchmark degree, for `Auto`: misses and
/// spurious roots within the rates measured over 2000 cases per suite
/// (`examples/survey.rs`), errors within what conditioning allows.
#[test]
fn all_suites_auto_within_measured_bounds() {
    for kind in SuiteKind::FROM_ROOTS {
        for d in [2, 3, 4, 6, 8, 10, 16] {
            if d < kind.min_degree() {
                continue;
            }
            let cases = generate(kind, d, count(150), 5);
            let t = run(Solver::Auto, &cases, SolveMode::All);
            // Degree 16 loses digits in clusters (roots ~1e-4 apart move
            // by more than the match tolerance).
            let (miss_rate, spurious_rate) = if d <= 10 {
                (0.001, 0.001)
            } else {
                (0.01, 0.02)
            };
            let name = kind.name();
            assert!(
                t.missed as f64 <= miss_rate * t.reference as f64,
                "{name} d={d}: missed {} of {}",
                t.missed,
                t.reference
            );
            assert!(
                t.spurious as f64 <= spurious_rate * t.reference.max(1) as f64,
                "{name} d={d}: spurious {}",
                t.spurious
            );
            assert!(t.worst_vs_cond <= 1.0, "{name} d={d}: {}", t.worst_vs_cond);
        }
    }
}

/// Rounding turns about half of the double roots into complex pairs, which
/// a sign-change count cannot see; Sturm's tangent pass over the critical
/// points (roots of p') reports them anyway, without spurious roots.
#[test]
fn sturm_reports_double_roots() {
    let cases = generate(SuiteKind::Double, 4, count(200), 5);
    let t = run(Solver::Sturm, &cases, SolveMode::All);
    assert_eq!(t.missed, 0, "missed {} of {}", t.missed, t.reference);
    assert_eq!(t.spurious, 0, "spurious {}", t.spurious);
    let first = run(Solver::Sturm, &cases, SolveMode::First);
    assert_eq!(first.missed, 0, "First mode missed {}", first.missed);
}

#[test]
fn degenerate_inputs_give_no_roots() {
    let bad = [
        Poly::new(&[f64::NAN, 1.0]),
        Poly::new(&[1.0, f64::INFINITY, 1.0]),
        Poly::zero(),
        Poly::new(&[3.0]),
    ];
    for s in Solver::ALL {
        for p in &bad {
            assert!(s.solve(p, 0.0, 1.0, SolveMode::All).is_empty(), "{s} {p:?}");
        }
        let p = Poly::from_roots(&[0.5]);
        assert!(s.solve(&p, 1.0, 0.0, SolveMode::All).is_empty());
        assert!(s.solve(&p, f64::NAN, 1.0, SolveMode::All).is_empty());
        assert!(s.solve(&p, 0.0, f64::INFINITY, SolveMode::All).is_empty());
    }
}

#[test]
fn sturm_counts_match_reference() {
    for d in [2, 4, 6, 8] {
        for c in generate(SuiteKind::Random, d, count(100), 3) {
            assert_eq!(count_roots(&c.poly, c.t0, c.t1), c.roots.len(), "{c:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(count(128) as u32))]

    /// Random well-separated roots (some outside the interval), any
    /// magnitude scale: every solver finds exactly the ones inside, to
    /// 1e-12 where well-conditioned and 64 u cond beyond.
    #[test]
    fn random_separated_roots(
        raw in prop::collection::vec(-1.0f64..2.0, 1..=6),
        scale_exp in -6i32..=6,
    ) {
        let mut roots = raw.clone();
        roots.sort_by(f64::total_cmp);
        prop_assume!(roots.windows(2).all(|w| w[1] - w[0] > 0.05));
        prop_assume!(roots.iter().all(|r| (r.abs() > 0.02) && ((r - 1.0).abs() > 0.02)));
        let k = 10f64.powi(scale_exp);
        let scaled: Vec<f64> = roots.iter().map(|r| r * k).collect();
        let p = Poly::from_roots(&scaled);
        let want: Vec<f64> = scaled.iter().copied().filter(|&r| r >= 0.0 && r <= k).collect();
        for s in ITERATIVE {
            let got = s.solve(&p, 0.0, k, SolveMode::All);
            prop_assert_eq!(got.len(), want.len(), "{} {:?} -> {:?}", s, scaled, &*got);
            for (g, w) in got.iter().zip(&want) {
                let allowed = allowed_error(root_condition(&p, *w));
                prop_assert!((g - w).abs() <= allowed * w.abs(), "{} {:?} -> {:?}", s, scaled, &*got);
            }
        }
    }

    /// A double root anywhere inside is reported (once or as a close pair).
    /// Sturm is excluded: a double root that rounding turned into a complex
    /// pair has Sturm count 0 (documented in `sturm.rs`).
    #[test]
    fn double_roots_reported(c in 0.05f64..0.95, other in -1.0f64..2.0) {
        prop_assume!((other - c).abs() > 0.05);
        let p = Poly::from_roots(&[c, c, other]);
        for s in [Solver::Auto, Solver::Analytic, Solver::Yuksel, Solver::Laguerre] {
            let got = s.solve(&p, 0.0, 1.0, SolveMode::All);
            prop_assert!(got.iter().any(|x| (x - c).abs() <= 1e-6), "{} {} -> {:?}", s, c, &*got);
        }
    }
}

#[test]
fn origin_shift_buys_digits_for_far_eyes() {
    let far = generate(SuiteKind::TorusFarEye { shifted: false }, 4, count(200), 9);
    let near = generate(SuiteKind::TorusFarEye { shifted: true }, 4, count(200), 9);
    let (a, b) = (
        run(Solver::Auto, &far, SolveMode::All),
        run(Solver::Auto, &near, SolveMode::All),
    );
    assert!(a.reference > 0 && a.reference == b.reference);
    assert!(
        b.max_err * 1e4 <= a.max_err,
        "shifted {:e} vs unshifted {:e}",
        b.max_err,
        a.max_err
    );
}

#[test]
fn first_is_the_smallest_of_all() {
    for kind in [
        SuiteKind::Random,
        SuiteKind::TorusGrazing { shifted: true },
        SuiteKind::Double,
    ] {
        for d in [3, 4, 8] {
            for c in generate(kind, d, count(100), 13) {
                for s in Solver::ALL {
                    let all = s.solve(&c.poly, c.t0, c.t1, SolveMode::All);
                    let first = s.solve(&c.poly, c.t0, c.t1, SolveMode::First);
                    assert!(first.len() <= 1);
                    match (all.first(), first.first()) {
                        (Some(a), Some(f)) => assert!(
                            (a - f).abs() <= 1e-9 * (1.0 + a.abs()),
                            "{s} {all:?} {first:?}"
                        ),
                        (None, None) => {}
                        _ => panic!("{s} {kind:?}: all {all:?} first {first:?}"),
                    }
                }
            }
        }
    }
}

#[test]
fn compose_affine_preserves_roots() {
    for c in generate(SuiteKind::Random, 6, count(50), 17) {
        let q = c.poly.compose_affine(0.25, 2.0); // x = 0.25 + 2 s
        let r = Solver::Auto.solve(&q, -0.125, 0.375, SolveMode::All);
        let mapped: Vec<f64> = r.iter().map(|s| 0.25 + 2.0 * s).collect();
        assert_eq!(mapped.len(), c.roots.len());
        for (m, w) in mapped.iter().zip(&c.roots) {
            assert!((m - w).abs() <= 1e-9, "{mapped:?} {:?}", c.roots);
        }
    }
}

/// The quartic no-real-root certificate that lets `Auto` skip the closed
/// form on missed rays must never fire on a quartic with a real root (in
/// exact arithmetic on its f64 coefficients: Sturm counts in
/// double-double), including double roots, tight clusters and grazing
/// rays; and it must fire on nearly every ray that misses a torus.
#[test]
fn quartic_no_root_certificate_is_sound_and_effective() {
    use rootray::poly::quartic::quartic_has_no_real_root;
    let mut checked = 0;
    for kind in SuiteKind::FROM_ROOTS
        .into_iter()
        .chain(SuiteKind::torus(false))
        .chain(SuiteKind::torus(true))
    {
        if 4 < kind.min_degree() {
            continue;
        }
        for c in generate(kind, 4, count(300), 77) {
            let q = c.poly.normalized();
            if quartic_has_no_real_root(q.coeffs()) {
                // Every real root lies within the Cauchy bound.
                let k = q.coeffs();
                let bound = 1.0 + k[..4].iter().fold(0.0f64, |m, v| m.max(v.abs())) / k[4].abs();
                assert_eq!(
                    count_roots(&q, -bound, bound),
                    0,
                    "{kind:?}: certified rootless but has roots {:?}",
                    c.roots
                );
                assert!(c.roots.is_empty(), "{kind:?}: {:?}", c.roots);
                checked += 1;
            }
        }
    }
    assert!(checked > 0);
    // Effectiveness on misses of ordinary (conditioned) torus rays.
    let cases = generate(SuiteKind::TorusRandom { shifted: true }, 4, count(2000), 5);
    let misses: Vec<_> = cases.iter().filter(|c| c.roots.is_empty()).collect();
    let certified = misses
        .iter()
        .filter(|c| quartic_has_no_real_root(c.poly.normalized().coeffs()))
        .count();
    assert!(misses.len() > 100);
    assert!(
        certified as f64 >= 0.95 * misses.len() as f64,
        "{certified} of {} misses certified",
        misses.len()
    );
}

proptest! {
    /// Random quartics with at least one real root (possibly double) are
    /// never certified rootless.
    #[test]
    fn certificate_never_hides_a_real_root(
        r1 in -10.0f64..10.0,
        r2 in -10.0f64..10.0,
        double in proptest::bool::ANY,
        re in -10.0f64..10.0,
        im in 0.0f64..5.0,
        scale in -30i32..30,
    ) {
        let r2 = if double { r1 } else { r2 };
        let p = Poly::from_roots_and_pairs(&[r1, r2], &[(re, im)]).scale(2f64.powi(scale));
        let q = p.normalized();
        prop_assert!(!rootray::poly::quartic::quartic_has_no_real_root(q.coeffs()), "{p:?}");
    }
}
