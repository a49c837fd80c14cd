//! Soundness of the interval sine and cosine (`src/implicit/trig.rs`): every
//! libm value at a point of the interval lies in the enclosure, for narrow
//! and wide intervals, near the extrema and at large arguments; intervals
//! that hold a true extremum (between two floats) reach exactly ±1; and the
//! tape's fused `SinCos` gives the same point values and derivative
//! enclosures as `sin` and `cos` apart.

use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

use rootray::bench::suites::Rng;
use rootray::implicit::dual::{Dual, Num};
use rootray::implicit::tape::Op;
use rootray::implicit::{compile, Interval};

/// Checks the enclosures of `[lo, hi]` against libm at its ends, at the
/// floats next to the ends inside it, and at `n` random points.
fn check(lo: f64, hi: f64, rng: &mut Rng, n: usize) {
    let x = Interval::new(lo, hi);
    let (s, c) = x.sin_cos();
    assert_eq!((s, c), (x.sin(), x.cos()));
    let mut points = vec![lo, hi, lo.next_up().min(hi), hi.next_down().max(lo)];
    points.extend((0..n).map(|_| (lo + rng.unit() * (hi - lo)).clamp(lo, hi)));
    for p in points {
        assert!(
            s.contains(p.sin()),
            "sin({p:e}) = {:e} not in sin([{lo:e}, {hi:e}]) = {s:?}",
            p.sin()
        );
        assert!(
            c.contains(p.cos()),
            "cos({p:e}) = {:e} not in cos([{lo:e}, {hi:e}]) = {c:?}",
            p.cos()
        );
    }
}

#[test]
fn random_intervals_enclose_every_sampled_value() {
    let mut rng = Rng::new(1);
    for i in 0..200_000 {
        // Centres up to 1e6 (where the reduction modulo pi is hard), widths
        // from a few ulps to past 2 pi, log-uniform.
        let scale = [4.0, 60.0, 1e3, 1e6][i % 4];
        let centre = rng.range(-scale, scale);
        let w = 10f64.powf(rng.range(-15.0, 1.0));
        check(centre - 0.5 * w, centre + 0.5 * w, &mut rng, 8);
    }
}

#[test]
fn intervals_near_the_extrema_enclose_every_sampled_value() {
    let mut rng = Rng::new(42);
    for k in -2000i32..2000 {
        // k pi / 2: extrema of sin (k odd) and cos (k even); the f64 nearest
        // is within an ulp of it.
        let x = k as f64 * FRAC_PI_2;
        for _ in 0..10 {
            let (a, b) = (
                10f64.powf(rng.range(-17.0, 0.0)),
                10f64.powf(rng.range(-17.0, 0.0)),
            );
            // Straddling, and ending just before or just after it.
            check(
                x - a * x.abs().max(1.0),
                x + b * x.abs().max(1.0),
                &mut rng,
                8,
            );
            check(x - a, x, &mut rng, 4);
            check(x, x + b, &mut rng, 4);
            check(x.next_up(), x.next_up() + b, &mut rng, 4);
        }
    }
}

#[test]
fn wide_intervals_enclose_every_sampled_value() {
    let mut rng = Rng::new(7);
    for _ in 0..20_000 {
        let lo = rng.range(-100.0, 100.0);
        let w = rng.range(PI - 0.1, TAU + 0.1);
        check(lo, lo + w, &mut rng, 64);
    }
    let whole = Interval::new(-1.0, 1.0);
    assert_eq!(Interval::new(0.0, TAU).sin_cos(), (whole, whole));
    assert_eq!(Interval::new(f64::NEG_INFINITY, 0.0).sin(), whole);
    assert!(Interval::EMPTY.sin_cos().0.is_empty());
}

#[test]
fn a_true_extremum_between_two_floats_reaches_one() {
    // pi / 2 lies between FRAC_PI_2 and the next float, pi between PI and
    // the next float; 3 pi / 2 within 2 ulps of 3 FRAC_PI_2.
    let between = |x: f64| Interval::new(x, x.next_up());
    assert_eq!(between(FRAC_PI_2).sin().hi, 1.0);
    assert_eq!(between(PI).cos().lo, -1.0);
    let x = 3.0 * FRAC_PI_2;
    assert_eq!(Interval::new(x - 4e-16 * x, x + 4e-16 * x).sin().lo, -1.0);
    // An interval clear of every extremum stays strictly inside (-1, 1).
    let (s, c) = Interval::new(0.2, 0.3).sin_cos();
    assert!(s.hi < 0.3 && s.lo > 0.19 && c.hi < 0.99 && c.lo > 0.95);
}

#[test]
fn a_point_keeps_the_libm_value_within_a_few_ulps() {
    let mut rng = Rng::new(3);
    for _ in 0..10_000 {
        let x = rng.range(-1e3, 1e3);
        let (s, c) = Interval::point(x).sin_cos();
        assert!(s.contains(x.sin()) && c.contains(x.cos()));
        assert!(s.width() <= 8.0 * f64::EPSILON * x.sin().abs().max(f64::MIN_POSITIVE));
        assert!(c.width() <= 8.0 * f64::EPSILON * x.cos().abs().max(f64::MIN_POSITIVE));
    }
}

#[test]
fn fused_sin_cos_gives_the_same_values_and_derivative_enclosures() {
    let p = HashMap::new();
    let fused = compile("sin(3*x)*cos(3*x) + cos(x - 1)*sin(x - 1)", &p).unwrap();
    let pairs = fused.ops().iter().filter(|op| matches!(op, Op::SinCos(_)));
    assert_eq!(pairs.count(), 2, "{:?}", fused.ops());
    let mut rng = Rng::new(11);
    for _ in 0..10_000 {
        let x = rng.range(-20.0, 20.0);
        let direct = (3.0 * x).sin() * (3.0 * x).cos() + (x - 1.0).cos() * (x - 1.0).sin();
        assert_eq!(fused.eval_point(x, 0.0, 0.0).to_bits(), direct.to_bits());
        let w = 10f64.powf(rng.range(-12.0, 0.0));
        let i = fused.eval(
            Dual::var(Interval::new(x, x + w), [Interval::point(1.0)]),
            Dual::konst(0.0),
            Dual::konst(0.0),
            &mut Vec::new(),
        );
        for t in [0.0, 0.3, 0.7, 1.0] {
            let px = (x + t * w).min(x + w);
            let d = fused.eval(
                Dual::var(px, [1.0]),
                Dual::konst(0.0),
                Dual::konst(0.0),
                &mut Vec::new(),
            );
            assert!(i.v.contains(d.v), "value {} not in {:?}", d.v, i.v);
            assert!(
                i.d[0].contains(d.d[0]),
                "derivative {} not in {:?}",
                d.d[0],
                i.d[0]
            );
        }
        assert_eq!(Num::sin_cos(x), (x.sin(), x.cos()));
    }
}
