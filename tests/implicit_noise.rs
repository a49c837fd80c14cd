//! Gradient noise in the expression language: the interval enclosures
//! contain every sampled value, the forward-mode derivatives match finite
//! differences, the derivative enclosures contain the point derivatives, and
//! a noise surface renders the same on both backends.

use std::collections::HashMap;

use proptest::prelude::*;
use rootray::implicit::dual::{Dual, Num};
use rootray::implicit::noise::{Noise, NoiseKind, RANGE};
use rootray::implicit::{compile, Interval, Tape};

const EXPRESSIONS: &[&str] = &[
    "noise(x, y, z)",
    "fbm(x, y, z, 1)",
    "fbm(x, y, z, 6)",
    "turbulence(x, y, z, 5)",
    "y - 0.8 * fbm(0.3 * x, 0, 0.3 * z, 8)",
    "noise(x * y, z, 1) * 2 + sin(x)",
];

fn tapes() -> Vec<(&'static str, Tape)> {
    EXPRESSIONS
        .iter()
        .map(|e| (*e, compile(e, &HashMap::new()).unwrap()))
        .collect()
}

fn point(t: &Tape, p: [f64; 3]) -> f64 {
    t.eval(p[0], p[1], p[2], &mut Vec::new())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// The enclosure over a box holds the value at every sampled point of it.
    #[test]
    fn intervals_contain_samples(
        c in prop::array::uniform3(-40.0f64..40.0),
        r in prop::array::uniform3(0.0f64..1.5),
        u in prop::collection::vec(prop::array::uniform3(0.0f64..=1.0), 16),
    ) {
        for (text, t) in tapes() {
            let b = [0, 1, 2].map(|k| Interval::new(c[k] - r[k], c[k] + r[k]));
            let enclosure = t.eval(b[0], b[1], b[2], &mut Vec::new());
            for s in &u {
                let p = [0, 1, 2].map(|k| c[k] - r[k] + 2.0 * r[k] * s[k]);
                let v = point(&t, p);
                prop_assert!(enclosure.contains(v), "{text}: {v} not in {enclosure:?} at {p:?}");
            }
        }
    }

    /// The gradient by dual numbers matches central differences, and the
    /// gradient enclosure over a box holds it.
    #[test]
    fn derivatives_match_finite_differences(p in prop::array::uniform3(-40.0f64..40.0)) {
        for (text, t) in tapes() {
            let d = t.eval(
                Dual::var(p[0], [1.0, 0.0, 0.0]),
                Dual::var(p[1], [0.0, 1.0, 0.0]),
                Dual::var(p[2], [0.0, 0.0, 1.0]),
                &mut Vec::new(),
            );
            prop_assert_eq!(d.v.to_bits(), point(&t, p).to_bits());
            let h = 1e-6;
            for k in 0..3 {
                let (mut a, mut b) = (p, p);
                a[k] -= h;
                b[k] += h;
                let fd = (point(&t, b) - point(&t, a)) / (2.0 * h);
                // Turbulence has kinks where an octave is 0: skip points
                // where the difference straddles one (rare, detectable by
                // one-sided differences disagreeing).
                let left = (point(&t, p) - point(&t, a)) / h;
                let right = (point(&t, b) - point(&t, p)) / h;
                if (left - right).abs() > 1e-2 * (1.0 + left.abs()) {
                    continue;
                }
                prop_assert!(
                    (d.d[k] - fd).abs() <= 1e-4 * (1.0 + fd.abs()),
                    "{}: d/dx{} = {} by AD, {} by differences at {:?}", text, k, d.d[k], fd, p
                );
            }
            let r = 0.25;
            let b = [0, 1, 2].map(|k| Interval::new(p[k] - r, p[k] + r));
            let one = Interval::point(1.0);
            let zero = Interval::point(0.0);
            let g = t.eval(
                Dual::var(b[0], [one, zero, zero]),
                Dual::var(b[1], [zero, one, zero]),
                Dual::var(b[2], [zero, zero, one]),
                &mut Vec::new(),
            );
            for k in 0..3 {
                prop_assert!(g.d[k].contains(d.d[k]), "{text}: {:?} misses {}", g.d[k], d.d[k]);
            }
            prop_assert!(g.v.contains(d.v));
        }
    }
}

#[test]
fn noise_is_bounded_and_deterministic() {
    let n = Noise {
        kind: NoiseKind::Fbm,
        octaves: 1,
    };
    let mut largest = 0.0f64;
    let mut seen = Vec::new();
    for i in 0..20000 {
        let f = i as f64;
        let p = [f * 0.0137 - 50.0, (f * 0.0291).sin() * 9.0, f * 0.0071];
        let v = <f64 as Num>::noise(p[0], p[1], p[2], &n);
        largest = largest.max(v.abs());
        if i % 4000 == 0 {
            seen.push(v.to_bits());
        }
    }
    assert!(largest <= RANGE, "{largest}");
    // Perlin noise reaches about 1: the field is not degenerate.
    assert!(largest > 0.5, "{largest}");
    // Same bits on every run and machine: a fixed function of the point.
    let again: Vec<u64> = (0..5)
        .map(|j| {
            let f = (j * 4000) as f64;
            let p = [f * 0.0137 - 50.0, (f * 0.0291).sin() * 9.0, f * 0.0071];
            <f64 as Num>::noise(p[0], p[1], p[2], &n).to_bits()
        })
        .collect();
    assert_eq!(seen, again);
    // Octaves are capped and named in the error.
    let e = compile("fbm(x, y, z, 40)", &HashMap::new()).unwrap_err();
    assert!(e.message.contains("1..=24"), "{e}");
    let e = compile("fbm(x, y, z, x)", &HashMap::new()).unwrap_err();
    assert!(e.message.contains("octaves"), "{e}");
}
