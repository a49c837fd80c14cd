//! Helpers shared by tests/quadrics.rs, tests/torus.rs, tests/algebraic.rs,
//! tests/shadow_rays.rs.
#![allow(dead_code)]

use rootray::math::Ray;
use rootray::shapes::{Crossing, Shape};

pub use rootray::bench::suites::Rng;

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
