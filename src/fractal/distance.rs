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

use std::ops::ControlFlow;

use crate::math::cost;
use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::group::{run_four, FourLaneSearch};
use crate::shapes::{GroupRay, Shape, SurfaceHit, GROUP_MAX};

use super::escape::EscapeSet;

/// Marching steps per ray before giving up (a ray grazing the set for its
/// whole length takes about `length / (ε/2)` steps).
pub const MAX_STEPS: u32 = 4096;

/// Bisection steps: enough to shrink any f64 bracket to adjacent floats.
const BISECTION_STEPS: u32 = 64;

/// Where a march stops: the last sample outside the set (`None` if the
/// segment starts inside) and the first sample inside.
type Bracket = (Option<f64>, f64);

/// One ray's march in progress.
#[derive(Clone, Copy, Debug)]
struct Walk {
    /// The next sample.
    t: f64,
    /// Where the ray leaves the set's ball.
    end: f64,
    /// `|d|`.
    len: f64,
    prev: Option<f64>,
    steps: u32,
}

/// One ray's bisection in progress: `a` outside, `b` inside, `mid` the
/// next point tested.
#[derive(Clone, Copy, Debug)]
struct Halving {
    a: f64,
    b: f64,
    mid: f64,
    steps: u32,
}

impl Halving {
    /// The bisection of `[a, b]`, or its result if `[a, b]` holds no float
    /// between its ends.
    #[inline]
    fn start(a: f64, b: f64) -> ControlFlow<(f64, f64), Halving> {
        Halving {
            a,
            b,
            mid: a,
            steps: 0,
        }
        .next()
    }

    /// The bracket after the answer for `mid` (`true`: in the set).
    #[inline]
    fn step(&mut self, inside: bool) -> ControlFlow<(f64, f64)> {
        self.steps += 1;
        if inside {
            self.b = self.mid;
        } else {
            self.a = self.mid;
        }
        *self = self.next()?;
        ControlFlow::Continue(())
    }

    /// The next midpoint, or the result where the steps are spent or no
    /// float lies strictly between the ends.
    #[inline]
    fn next(mut self) -> ControlFlow<(f64, f64), Halving> {
        self.mid = 0.5 * (self.a + self.b);
        if self.steps == BISECTION_STEPS || !(self.mid > self.a && self.mid < self.b) {
            cost::add(self.steps as u64);
            return ControlFlow::Break((self.a, self.b));
        }
        ControlFlow::Continue(self)
    }
}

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

    /// A march from where the ray enters the set's ball (`None` if it
    /// misses the ball).
    fn start(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Walk> {
        let (t0, t1) = self.ball_range(ray, t_min, t_max)?;
        Some(Walk {
            t: t0,
            end: t1,
            len: ray.dir.length(),
            prev: None,
            steps: 0,
        })
    }

    /// One march step, given the estimate at the walk's `t` (`None`: `t` is
    /// in the set): `Break` with the march's answer when it ends here.
    #[inline]
    fn advance(&self, w: &mut Walk, estimate: Option<f64>) -> ControlFlow<Option<Bracket>> {
        w.steps += 1;
        let Some(de) = estimate else {
            cost::add(w.steps as u64);
            return ControlFlow::Break(Some((w.prev, w.t)));
        };
        let step = (0.95 * de).max(0.5 * self.tolerance_at(w.t, w.len)) / w.len;
        w.prev = Some(w.t);
        w.t += step;
        if w.t.is_nan() || w.t > w.end || w.steps == MAX_STEPS {
            cost::add(w.steps as u64);
            return ControlFlow::Break(None);
        }
        ControlFlow::Continue(())
    }

    /// The first sample in the set along the ray and the sample before it
    /// (`None` if the segment starts in the set): the bracket of the first
    /// surface point. Its march steps are the ray's work ([`cost`]).
    fn march(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Bracket> {
        let mut walk = self.start(ray, t_min, t_max)?;
        loop {
            let estimate = self.set.distance(ray.at(walk.t));
            if let ControlFlow::Break(end) = self.advance(&mut walk, estimate) {
                return end;
            }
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
    /// Where the set tests four points for about the price of one
    /// ([`EscapeSet::runs_in_lanes`]), two steps are taken at a time: the
    /// midpoint and both midpoints the second step could take are tested
    /// together, and the first answer picks which of the other two is
    /// used, so the steps, their points and the result are those of one
    /// step at a time.
    fn bisect(&self, ray: &Ray, a: f64, b: f64) -> (f64, f64) {
        let two_at_once = self.set.runs_in_lanes();
        let mut h = match Halving::start(a, b) {
            ControlFlow::Continue(h) => h,
            ControlFlow::Break(ends) => return ends,
        };
        loop {
            let inside = if two_at_once {
                let (m, left, right) = (h.mid, 0.5 * (h.a + h.mid), 0.5 * (h.mid + h.b));
                let [in_m, in_left, in_right, _] =
                    self.set
                        .contains4([ray.at(m), ray.at(left), ray.at(right), ray.at(right)]);
                if let ControlFlow::Break(ends) = h.step(in_m) {
                    return ends;
                }
                // The next midpoint is the left or the right one just
                // tested, as the first answer chose.
                debug_assert!(h.mid == if in_m { left } else { right });
                if in_m {
                    in_left
                } else {
                    in_right
                }
            } else {
                self.set.contains(ray.at(h.mid))
            };
            if let ControlFlow::Break(ends) = h.step(inside) {
                return ends;
            }
        }
    }

    /// The hit at the final bracket `[a, b]` (`a` outside, `b` inside), if
    /// `a <= keep`.
    fn hit_at(&self, ray: &Ray, (a, b): (f64, f64), keep: f64) -> Option<SurfaceHit> {
        if a > keep {
            return None;
        }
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
}

/// The marches of a group's rays, four at a time through
/// [`EscapeSet::distance4`].
struct Marches<'a, S> {
    shape: &'a DistanceEstimated<S>,
    rays: &'a [GroupRay],
}

impl<S: EscapeSet> FourLaneSearch for Marches<'_, S> {
    type State = Walk;
    type Answer = Option<f64>;
    type Out = Option<Bracket>;

    fn start(&self, i: usize) -> ControlFlow<Option<Bracket>, Walk> {
        let r = &self.rays[i];
        match self.shape.start(&r.ray, r.t_min, r.t_max) {
            Some(w) => ControlFlow::Continue(w),
            None => ControlFlow::Break(None),
        }
    }

    #[inline]
    fn probe(&self, i: usize, w: &Walk) -> DVec3 {
        self.rays[i].ray.at(w.t)
    }

    #[inline]
    fn test(&self, points: [DVec3; 4]) -> [Option<f64>; 4] {
        self.shape.set.distance4(points)
    }

    #[inline]
    fn test_one(&self, point: DVec3) -> Option<f64> {
        self.shape.set.distance(point)
    }

    #[inline]
    fn step(&self, _: usize, w: &mut Walk, estimate: Option<f64>) -> ControlFlow<Option<Bracket>> {
        self.shape.advance(w, estimate)
    }
}

/// The bisections of a group's brackets, one step per ray at a time, four
/// rays at a time through [`EscapeSet::contains4`].
struct Bisections<'a, S> {
    shape: &'a DistanceEstimated<S>,
    rays: &'a [GroupRay],
    /// `(a, b)` of each ray with a bracket.
    brackets: &'a [(usize, f64, f64)],
}

impl<S: EscapeSet> FourLaneSearch for Bisections<'_, S> {
    type State = Halving;
    type Answer = bool;
    type Out = (f64, f64);

    fn start(&self, i: usize) -> ControlFlow<(f64, f64), Halving> {
        let (_, a, b) = self.brackets[i];
        Halving::start(a, b)
    }

    #[inline]
    fn probe(&self, i: usize, h: &Halving) -> DVec3 {
        self.rays[self.brackets[i].0].ray.at(h.mid)
    }

    #[inline]
    fn test(&self, points: [DVec3; 4]) -> [bool; 4] {
        self.shape.set.contains4(points)
    }

    #[inline]
    fn test_one(&self, point: DVec3) -> bool {
        self.shape.set.contains(point)
    }

    #[inline]
    fn step(&self, _: usize, h: &mut Halving, inside: bool) -> ControlFlow<(f64, f64)> {
        h.step(inside)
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
        self.intersect_before(ray, t_min, t_max, f64::INFINITY)
    }

    fn intersect_before(&self, ray: &Ray, t_min: f64, t_max: f64, keep: f64) -> Option<SurfaceHit> {
        let ends = match self.march(ray, t_min, t_max)? {
            (Some(a), b) => self.bisect(ray, a, b),
            (None, t) => (t, t),
        };
        self.hit_at(ray, ends, keep)
    }

    /// The marches, then the bisections, run four rays at a time (where the
    /// set's orbits run in SIMD lanes); each ray's march, bisection and hit
    /// are the ones it gets alone.
    fn intersect_group(&self, rays: &[GroupRay], out: &mut [Option<SurfaceHit>]) {
        for (rays, out) in rays.chunks(GROUP_MAX).zip(out.chunks_mut(GROUP_MAX)) {
            let mut ends = [None; GROUP_MAX];
            let mut brackets = [(0, 0.0, 0.0); GROUP_MAX];
            let mut n = 0;
            run_four(&Marches { shape: self, rays }, rays.len(), |i, m| match m {
                Some((Some(a), b)) => {
                    brackets[n] = (i, a, b);
                    n += 1;
                }
                Some((None, t)) => ends[i] = Some((t, t)),
                None => {}
            });
            let bisections = Bisections {
                shape: self,
                rays,
                brackets: &brackets[..n],
            };
            run_four(&bisections, n, |k, e| ends[brackets[k].0] = Some(e));
            for ((r, e), hit) in rays.iter().zip(ends).zip(out) {
                *hit = e.and_then(|e| self.hit_at(&r.ray, e, r.keep));
            }
        }
    }

    /// The marches four rays at a time, as in
    /// [`DistanceEstimated::intersect_group`].
    fn occluded_group(&self, rays: &[GroupRay], out: &mut [bool]) {
        for (rays, out) in rays.chunks(GROUP_MAX).zip(out.chunks_mut(GROUP_MAX)) {
            run_four(&Marches { shape: self, rays }, rays.len(), |i, m| {
                out[i] = m.is_some()
            });
        }
    }

    fn traces_groups(&self) -> bool {
        self.set.runs_in_lanes()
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
