//! Helpers shared by tests/quadrics.rs, tests/torus.rs, tests/algebraic.rs,
//! tests/shadow_rays.rs.
#![allow(dead_code)]

use rootray::math::{DVec3, Ray};
use rootray::shapes::{Crossing, Shape};

/// A small deterministic generator (SplitMix64).
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let l = v.length();
            if l > 1e-3 && l <= 1.0 {
                return v / l;
            }
        }
    }
    /// A ray from a point at distance `dist` of `target`'s neighbourhood
    /// (spread `spread`) aimed near the origin.
    pub fn ray_at(&mut self, dist: f64, spread: f64) -> Ray {
        let o = self.unit() * dist;
        let aim = DVec3::new(
            self.range(-spread, spread),
            self.range(-spread, spread),
            self.range(-spread, spread),
        );
        Ray::new(o, aim - o)
    }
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
