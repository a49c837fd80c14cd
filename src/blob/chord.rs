//! A component's squared normalized distance along one ray, as a parabola
//! about the closest approach.
//!
//! Where `d²` is a quadratic along every ray (points, and ellipsoids in
//! their own metric), `q(t) = d(o + t v)² / R²` is `p + s (t - tc)²`: `tc`
//! the ray parameter of the closest approach, `p` the `q` there, `s` the
//! curvature `|v|² / R²`. Written about `tc` it is a sum of non-negative
//! terms, so it is evaluated without cancellation however far the ray
//! starts (the expanded `c0 + c1 t + c2 t²` loses `log10(c0)` digits
//! there). One chord per component and ray gives both the support interval
//! (`q <= 1`, with the bits of [`sphere_interval`]'s arithmetic) and, on
//! every span, the exact range of `q` up to rounding, hence the range of
//! the potential (every kernel is decreasing in `q`): the span cull of
//! [`super::shape`] reads it instead of evaluating the field.

use crate::math::float::gamma;
use crate::math::{DVec3, Ray};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chord {
    /// Ray parameter of the closest approach.
    pub tc: f64,
    /// `q(tc)`.
    pub p: f64,
    /// `q(t) - p = s (t - tc)²`.
    pub s: f64,
    /// Absolute bound on the rounding of `q` through `tc` and `p`.
    slack: f64,
}

impl Chord {
    /// The chord of `q = |x - c|² / r²` and the ray's interval in the
    /// sphere `|x - c| <= r`, widened by a few ulps so rounding never clips
    /// the support; `None` when the ray misses the sphere.
    #[inline]
    pub fn sphere(ray: &Ray, c: DVec3, r: f64) -> Option<(Chord, f64, f64)> {
        // The perpendicular distance first, as in `shapes::sphere`: no
        // cancellation in the chord's half-length.
        let o = ray.origin - c;
        let a = ray.dir.length_squared();
        let tc = -o.dot(ray.dir) / a;
        let perp2 = (o + tc * ray.dir).length_squared();
        let r2 = r * r;
        let h2 = r2 - perp2;
        if h2 < 0.0 {
            return None;
        }
        let h = (h2 / a).sqrt();
        let pad = 1e-12 * (tc.abs() + h);
        let inv_r2 = 1.0 / r2;
        // `tc` is off by a few ulps of `|o| / |v|` and the perpendicular's
        // coordinates by a few of `|o|`; in units of `r²` that moves `q` by
        // a few ulps of `|o|² / r² + 1` inside the support.
        let slack = gamma(32) * (o.length_squared() * inv_r2 + 1.0);
        let chord = Chord {
            tc,
            p: perp2 * inv_r2,
            s: a * inv_r2,
            slack,
        };
        Some((chord, tc - h - pad, tc + h + pad))
    }

    /// A lower bound of `q` along the whole ray (at the closest approach).
    #[inline]
    pub fn q_min(&self) -> f64 {
        self.p * (1.0 - gamma(6)) - self.slack
    }

    /// An enclosure `[q_lo, q_hi]` of `q(t)` over `t in [t0, t1]`: the
    /// parabola's values at the points of the span nearest to and farthest
    /// from `tc`, widened by their rounding.
    #[inline]
    pub fn q_range(&self, t0: f64, t1: f64) -> (f64, f64) {
        let (near, far) = if self.tc <= t0 {
            (t0 - self.tc, t1 - self.tc)
        } else if self.tc >= t1 {
            (self.tc - t1, self.tc - t0)
        } else {
            (0.0, (self.tc - t0).max(t1 - self.tc))
        };
        let rel = gamma(6);
        let lo = (self.p + self.s * near * near) * (1.0 - rel) - self.slack;
        let hi = (self.p + self.s * far * far) * (1.0 + rel) + self.slack;
        (lo, hi)
    }
}

/// Ray interval inside the sphere `|x - c| <= r` (see [`Chord::sphere`]).
#[inline]
pub fn sphere_interval(ray: &Ray, c: DVec3, r: f64) -> Option<(f64, f64)> {
    Chord::sphere(ray, c, r).map(|(_, e, x)| (e, x))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `q` at samples of a span lies in the chord's range, the range's ends
    /// are attained to rounding, and the interval's ends are at `q = 1`,
    /// from near and far ray origins.
    #[test]
    fn range_encloses_q_and_interval_ends_are_on_the_sphere() {
        let mut rng = crate::bench::suites::Rng::new(7);
        for k in 0..400 {
            let c = DVec3::new(
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
            );
            let r = rng.range(0.2, 1.5);
            let far = if k % 2 == 0 { 5.0 } else { 1e4 };
            let origin = DVec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), far);
            let target = c + DVec3::new(rng.range(-r, r), rng.range(-r, r), rng.range(-r, r));
            let ray = Ray::new(origin, (target - origin) * rng.range(0.1, 3.0));
            let Some((chord, e, x)) = Chord::sphere(&ray, c, r) else {
                continue;
            };
            let q = |t: f64| (ray.at(t) - c).length_squared() / (r * r);
            let tol = 1e-9 * (1.0 + (origin - c).length_squared() / (r * r));
            assert!((q(e) - 1.0).abs() < tol && (q(x) - 1.0).abs() < tol, "{k}");
            let (t0, t1) = (e + 0.3 * (x - e), e + 0.9 * (x - e));
            let (lo, hi) = chord.q_range(t0, t1);
            for i in 0..=100 {
                let v = q(t0 + (t1 - t0) * i as f64 / 100.0);
                assert!(v >= lo && v <= hi, "{k}: {v} not in [{lo}, {hi}]");
            }
            let nearest = chord.tc.clamp(t0, t1);
            let farthest = if chord.tc - t0 > t1 - chord.tc {
                t0
            } else {
                t1
            };
            assert!(
                (q(nearest) - lo).abs() < tol && (q(farthest) - hi).abs() < tol,
                "{k}"
            );
        }
    }
}
