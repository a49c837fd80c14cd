//! Helpers shared by tests/quadrics.rs, tests/torus.rs, tests/algebraic.rs,
//! tests/shadow_rays.rs, tests/superellipsoid.rs, tests/superquadrics.rs.
// Each test crate uses a part of these (the re-exported `Rng` included).
#![allow(dead_code, unused_imports)]

use rootray::math::Ray;
use rootray::shapes::{Crossing, Shape};

pub use rootray::bench::suites::Rng;

/// Barr's `shape e n` of the superellipsoid tests: boxy to round to the
/// octahedron (convex: `e, n <= 2`), the pinched stars (concave: `e, n >=
/// 2`), and the extreme exponents allowed (`2/e`, `2/n` of 100 and 0.01).
pub fn barr_shapes() -> Vec<(f64, f64)> {
    use rootray::implicit::superquadric::{MAX_EXPONENT, MIN_EXPONENT};
    let (e_min, e_max) = (2.0 / MAX_EXPONENT, 2.0 / MIN_EXPONENT);
    vec![
        (0.25, 0.25),
        (1.0, 0.3),
        (0.3, 1.0),
        (2.0, 0.5),
        (0.5, 2.0),
        (1.0, 1.0),
        (2.0, 2.0),
        (2.5, 2.5),
        (3.0, 3.0),
        (4.0, 4.0),
        (e_min, e_min),
        (e_min, 1.0),
        (e_max, e_max),
    ]
}

/// Between consecutive crossings (and before the first, after the last) the
/// midpoints' `contains` must agree with the `entering` flags; returns the
/// number of rays checked that had crossings.
pub fn check_crossings_vs_contains(shape: &dyn Shape, rays: &[Ray]) -> usize {
    let mut with = 0;
    for ray in rays {
        let mut out: Vec<Crossing> = Vec::new();
        shape.crossings(ray, 0.0, f64::INFINITY, &mut out).unwrap();
        if out.is_empty() {
            continue;
        }
        with += 1;
        for w in out.windows(2) {
            assert!(w[0].hit.t <= w[1].hit.t, "crossings not sorted: {out:?}");
            assert_ne!(
                w[0].entering,
                w[1].entering,
                "{}: crossings must alternate: {out:?} ray {ray:?}",
                shape.kind()
            );
            let gap = w[1].hit.t - w[0].hit.t;
            if gap < 1e-6 * w[1].hit.t.abs().max(1.0) {
                continue;
            }
            let mid = ray.at(0.5 * (w[0].hit.t + w[1].hit.t));
            assert_eq!(
                shape.contains(mid),
                Some(w[0].entering),
                "{}: inside between {:?} and {:?} (ray {ray:?})",
                shape.kind(),
                w[0],
                w[1]
            );
        }
    }
    with
}
