//! Ray tracing an escape-time set by sphere tracing on its distance
//! estimate (Hart 1996), finished by bisection on the escape test.
//!
//! From where the ray enters the set's ball, each step advances by the
//! estimated distance (times 0.95, for the estimate's slack), but at least
//! half the hit tolerance `ε(t)`: near the surface the march steps into the
//! set within a few steps instead of creeping toward it. `ε(t)` is the
//! pixel footprint at the point, `α · t · |d|` for the camera's pixel angle
//! `α`, and never below `tolerance`; a feature thinner than half a
//! footprint may be stepped over, which is the detail a pixel cannot show.
//!
//! The first sample inside the set (its orbit stays bounded) and the sample
//! before it bracket the surface; bisection on the escape test shrinks the
//! bracket to a few ulps. The hit is its outside end, so a ray that passes
//! within `ε` of the set without entering it misses: the silhouette is the
//! set's own, not a band `ε` wide around it, and edges are not feathered.
//! The normal is the gradient of `|z_k|²` by forward-mode AD through the
//! iteration ([`super::escape`]).

use crate::math::cost;
use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::{Shape, SurfaceHit};

use super::escape::EscapeSet;

/// Marching steps per ray before giving up (a ray grazing the set for its
/// whole length takes about `length / (ε/2)` steps).
pub const MAX_STEPS: u32 = 4096;

/// Bisection steps: enough to shrink any f64 bracket to adjacent floats.
const BISECTION_STEPS: u32 = 64;

#[derive(Debug)]
pub struct DistanceEstimated<S> {
    set: S,
    /// Radians per pixel; `None`: `tolerance` everywhere.
    pixel_angle: Option<f64>,
    /// The smallest hit tolerance (object units).
    tolerance: f64,
}

impl<S: EscapeSet> DistanceEstimated<S> {
    pub fn new(set: S, tolerance: f64) -> Self {
        Self {
            set,
            pixel_angle: None,
            tolerance,
        }
    }

    pub fn with_pixel_angle(mut self, angle: f64) -> Self {
        self.pixel_angle = (angle > 0.0 && angle.is_finite()).then_some(angle);
        self
    }

    pub fn set(&self) -> &S {
        &self.set
    }

    /// The hit tolerance at parameter `t` (distance units).
    #[inline]
    fn tolerance_at(&self, t: f64, len: f64) -> f64 {
        let footprint = self.pixel_angle.map_or(0.0, |a| a * t.max(0.0) * len);
        footprint.max(self.tolerance)
    }

    /// The `t` range of the set's ball within `[t_min, t_max]`.
    fn ball_range(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, f64)> {
        let a = ray.dir.length_squared();
        if !(a > 0.0 && a.is_finite()) {
            return None;
        }
        let mid = -ray.origin.dot(ray.dir) / a;
        let perp = (ray.origin + mid * ray.dir).length();
        let r = self.set.radius() * (1.0 + 1e-9);
        if perp.is_nan() || perp > r {
            return None;
        }
        let half = ((r - perp) * (r + perp) / a).sqrt();
        let (t0, t1) = ((mid - half).max(t_min), (mid + half).min(t_max));
        (t0 <= t1).then_some((t0, t1))
    }

    /// The first sample in the set along the ray and the sample before it
    /// (`None` if the segment starts in the set): the bracket of the first
    /// surface point. Its march steps are the ray's work ([`cost`]).
    fn march(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(Option<f64>, f64)> {
        let (t0, t1) = self.ball_range(ray, t_min, t_max)?;
        let len = ray.dir.length();
        let mut t = t0;
        let mut prev = None;
        for n in 1..=MAX_STEPS {
            match self.set.distance(ray.at(t)) {
                None => {
                    cost::add(n as u64);
                    return Some((prev, t));
                }
                Some(de) => {
                    let step = (0.95 * de).max(0.5 * self.tolerance_at(t, len)) / len;
                    prev = Some(t);
                    t += step;
                    if t.is_nan() || t > t1 {
                        cost::add(n as u64);
                        return None;
                    }
                }
            }
        }
        cost::add(MAX_STEPS as u64);
        None
    }

    /// The first surface point along the ray: `(t_outside, t_inside)`, the
    /// final bracket.
    fn first_surface(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, f64)> {
        match self.march(ray, t_min, t_max)? {
            (Some(a), b) => Some(self.bisect(ray, a, b)),
            (None, t) => Some((t, t)),
        }
    }

    /// Shrinks `[a, b]` (`a` outside, `b` inside) to adjacent floats.
    ///
    /// Plain bisection, on purpose: where a thin sheet of the set lies
    /// within the bracket the escape test changes more than once, and a
    /// faster bracketing method (such as regula falsi on `ln |q_n|`) then
    /// picks another crossing than bisection does, so renders would change
    /// without becoming more right.
    ///
    /// Where the set tests three points for about the price of one
    /// ([`EscapeSet::contains3_is_parallel`]), two steps are taken at a
    /// time: the midpoint and both midpoints the second step could take
    /// are tested together, and the first answer picks which of the other
    /// two is used, so the steps, their points and the result are those
    /// of one step at a time.
    fn bisect(&self, ray: &Ray, mut a: f64, mut b: f64) -> (f64, f64) {
        let two_at_once = self.set.contains3_is_parallel();
        let mut steps = 0u64;
        while steps < BISECTION_STEPS as u64 {
            let m = 0.5 * (a + b);
            if !(m > a && m < b) {
                break;
            }
            if !two_at_once {
                steps += 1;
                if self.set.contains(ray.at(m)) {
                    b = m;
                } else {
                    a = m;
                }
                continue;
            }
            let (left, right) = (0.5 * (a + m), 0.5 * (m + b));
            let [in_m, in_left, in_right] =
                self.set.contains3([ray.at(m), ray.at(left), ray.at(right)]);
            steps += 1;
            let (next, in_next) = if in_m {
                b = m;
                (left, in_left)
            } else {
                a = m;
                (right, in_right)
            };
            if steps == BISECTION_STEPS as u64 || !(next > a && next < b) {
                break;
            }
            steps += 1;
            if in_next {
                b = next;
            } else {
                a = next;
            }
        }
        cost::add(steps);
        (a, b)
    }
}

impl<S: EscapeSet> Shape for DistanceEstimated<S> {
    fn kind(&self) -> &'static str {
        self.set.name()
    }

    fn bounds(&self) -> Aabb {
        let r = DVec3::splat(self.set.radius());
        Aabb::new(-r, r)
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let (a, b) = self.first_surface(ray, t_min, t_max)?;
        let p = ray.at(a);
        let g = self.set.gradient(p);
        let n = if g.is_finite() && g != DVec3::ZERO {
            g
        } else {
            -ray.dir
        };
        // The point is exact to the bracket, but the surface it stands for
        // is resolved to the tolerance: secondary rays start that far out.
        let len = ray.dir.length();
        let error = self.tolerance_at(a, len).max((b - a) * len) + gamma(4) * p.abs().max_element();
        Some(SurfaceHit::new(a, n, error))
    }

    /// A sample in the set within the segment proves occlusion: the
    /// bisection that would place the surface before it is not needed.
    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.march(ray, t_min, t_max).is_some()
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of_val(self)
    }
}
