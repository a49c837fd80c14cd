//! A solid bounded by an implicit function: `{ p in box : F(p) < 0 }`.
//!
//! Convention: `F < 0` inside, `F >= 0` outside (`F = 0` counts as outside,
//! so [`Shape::contains`] and the crossing directions agree). The box is part
//! of the definition: where it cuts through the inside, its faces are flat
//! caps of the solid (a clipped super-hyperboloid, a gyroid in a box). A
//! box that encloses the zero set strictly never shows a cap.
//!
//! Rays are clipped to the box first; the root search then runs on
//! `[t_enter, t_exit]` with the methods of [`super::solve`]. Normals come
//! from forward-mode AD over the tape (`Dual<f64, 3>`), or, on request,
//! central differences with the step scaled to the box (`h = u^(1/3) L`,
//! the step that balances truncation `O(h²)` against rounding `O(u/h)`).

use std::sync::Arc;

use super::centred::Centred;
use super::dual::Dual;
use super::interval::Interval;
use super::solve::{self, Enclosure, Method, RayFunction, Root, RootKind, Want};
use super::tape::Tape;
use crate::math::float::{gamma, UNIT_ROUNDOFF};
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::{Crossing, NotSolid, Shape, SurfaceHit};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalMode {
    AutoDiff,
    Central,
}

/// Scratch buffers of one tape evaluation per number type, and the roots
/// and events of one ray.
#[derive(Default)]
pub struct Buffers {
    f: Vec<f64>,
    d1: Vec<Dual<f64, 1>>,
    d3: Vec<Dual<f64, 3>>,
    i: Vec<Interval>,
    centred: Vec<Centred>,
    roots: Vec<Root>,
    events: Vec<Event>,
}

/// A boundary event on a ray: a box face where it caps the solid, or a root
/// of `F`.
#[derive(Clone, Copy, Debug)]
enum Event {
    Cap { t: f64, axis: usize, entering: bool },
    Root(Root),
}

/// `g(t) = F(o + t d)` over a tape.
pub struct TapeRay<'a> {
    pub tape: &'a Tape,
    pub o: DVec3,
    pub d: DVec3,
    pub buf: &'a mut Buffers,
}

impl RayFunction for TapeRay<'_> {
    #[inline]
    fn value(&mut self, t: f64) -> f64 {
        let p = self.o + t * self.d;
        self.tape.eval(p.x, p.y, p.z, &mut self.buf.f)
    }

    #[inline]
    fn value_deriv(&mut self, t: f64) -> (f64, f64) {
        let p = self.o + t * self.d;
        let v = |a: f64, b: f64| Dual::var(a, [b]);
        let r = self.tape.eval(
            v(p.x, self.d.x),
            v(p.y, self.d.y),
            v(p.z, self.d.z),
            &mut self.buf.d1,
        );
        (r.v, r.d[0])
    }

    #[inline]
    fn enclose(&mut self, t: Interval, m: f64) -> Enclosure {
        let c = |o: f64, d: f64| {
            let dd = Interval::point(d);
            Centred {
                mid: Dual::var(o + m * d, [d]),
                seg: Dual::var(Interval::point(o).add(t.mul(dd)), [dd]),
            }
        };
        let r = self.tape.eval(
            c(self.o.x, self.d.x),
            c(self.o.y, self.d.y),
            c(self.o.z, self.d.z),
            &mut self.buf.centred,
        );
        Enclosure {
            v: r.seg.v,
            d: r.seg.d[0],
            gm: r.mid.v,
            dgm: r.mid.d[0],
        }
    }

    fn continuous(&self) -> bool {
        self.tape.is_continuous()
    }

    #[inline]
    fn rounding(&mut self, t: f64) -> Interval {
        let p = self.o + t * self.d;
        self.tape.eval(
            Interval::point(p.x),
            Interval::point(p.y),
            Interval::point(p.z),
            &mut self.buf.i,
        )
    }
}

/// Box slab entry/exit with the axis of each (for cap normals).
pub fn slabs(b: &Aabb, ray: &Ray) -> Option<(f64, usize, f64, usize)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut ai, mut ao) = (0, 0);
    for axis in 0..3 {
        let inv = 1.0 / ray.dir[axis];
        let mut tn = (b.min[axis] - ray.origin[axis]) * inv;
        let mut tf = (b.max[axis] - ray.origin[axis]) * inv;
        if tn > tf {
            std::mem::swap(&mut tn, &mut tf);
        }
        tf *= 1.0 + 2.0 * gamma(3);
        if tn > lo {
            lo = tn;
            ai = axis;
        }
        if tf < hi {
            hi = tf;
            ao = axis;
        }
    }
    (lo <= hi).then_some((lo, ai, hi, ao))
}

#[derive(Clone, Debug)]
pub struct ImplicitSurface {
    pub name: &'static str,
    pub tape: Arc<Tape>,
    pub bounds: Aabb,
    pub method: Method,
    pub normals: NormalMode,
    /// Tape evaluations per ray before the search gives up (counted in
    /// [`solve::budget_exhausted`]).
    pub budget: u32,
}

impl ImplicitSurface {
    pub fn new(name: &'static str, tape: Tape, bounds: Aabb) -> Self {
        Self {
            name,
            tape: Arc::new(tape),
            bounds,
            method: Method::Interval,
            normals: NormalMode::AutoDiff,
            budget: solve::MAX_EVALS,
        }
    }

    pub fn with_method(mut self, m: Method) -> Self {
        self.method = m;
        self
    }

    pub fn with_normals(mut self, n: NormalMode) -> Self {
        self.normals = n;
        self
    }

    pub fn with_budget(mut self, evals: u32) -> Self {
        self.budget = evals;
        self
    }

    fn scale(&self) -> f64 {
        self.bounds
            .min
            .abs()
            .max(self.bounds.max.abs())
            .max_element()
    }

    pub fn value(&self, p: DVec3) -> f64 {
        self.tape.eval(p.x, p.y, p.z, &mut Vec::new())
    }

    /// Gradient by forward-mode AD.
    pub fn gradient(&self, p: DVec3) -> DVec3 {
        self.gradient_in(p, &mut Vec::new())
    }

    fn gradient_in(&self, p: DVec3, buf: &mut Vec<Dual<f64, 3>>) -> DVec3 {
        let v = |a: f64, i: usize| {
            let mut d = [0.0; 3];
            d[i] = 1.0;
            Dual::var(a, d)
        };
        let r = self.tape.eval(v(p.x, 0), v(p.y, 1), v(p.z, 2), buf);
        DVec3::from_array(r.d)
    }

    /// Gradient by central differences (the lecture's formula) with the step
    /// scaled to the box.
    pub fn gradient_central(&self, p: DVec3) -> DVec3 {
        let h = UNIT_ROUNDOFF.cbrt() * self.scale().max(f64::MIN_POSITIVE);
        let f = |q: DVec3| self.value(q);
        DVec3::new(
            f(p + DVec3::X * h) - f(p - DVec3::X * h),
            f(p + DVec3::Y * h) - f(p - DVec3::Y * h),
            f(p + DVec3::Z * h) - f(p - DVec3::Z * h),
        ) / (2.0 * h)
    }

    fn gradient_by_mode(&self, p: DVec3, buf: &mut Buffers) -> DVec3 {
        match self.normals {
            NormalMode::AutoDiff => self.gradient_in(p, &mut buf.d3),
            NormalMode::Central => self.gradient_central(p),
        }
    }

    /// The normal at the root `t` of `ray` (found to within `width`).
    fn normal_at(&self, ray: &Ray, t: f64, width: f64, buf: &mut Buffers) -> DVec3 {
        let usable = |g: DVec3| g.is_finite() && g != DVec3::ZERO;
        let p = ray.at(t);
        let g = self.gradient_by_mode(p, buf);
        if usable(g) {
            return g;
        }
        // A zero of higher order (`G²`, `|G|` at G = 0 exactly) has no
        // gradient on the surface, but the gradient's direction next to it
        // is `±grad G`: step back along the ray, where the ray came from,
        // until it shows (the shading side is chosen from the ray anyway).
        let mut h = width.max(8.0 * UNIT_ROUNDOFF * (t.abs() + 1.0));
        for _ in 0..8 {
            let g = self.gradient_by_mode(ray.at(t - h), buf);
            if usable(g) {
                return g;
            }
            h *= 16.0;
        }
        // A cusp or crease point: the one-sided gradient is infinite or
        // undefined; the central difference still has a direction.
        let c = self.gradient_central(p);
        if usable(c) {
            c
        } else {
            DVec3::Z
        }
    }

    fn hit(&self, ray: &Ray, root: &Root, buf: &mut Buffers) -> SurfaceHit {
        let p = ray.at(root.t);
        let n = self.normal_at(ray, root.t, root.width, buf);
        let mut g = TapeRay {
            tape: &self.tape,
            o: ray.origin,
            d: ray.dir,
            buf,
        };
        // Position error: the bracket, F's own rounding turned into a
        // distance through |grad F|, and the rounding of o + t d.
        let fr = g.rounding(root.t).width();
        let fr = if fr.is_finite() { fr / n.length() } else { 0.0 };
        let error = ray.dir.abs().max_element() * root.width
            + if fr.is_finite() { fr } else { 0.0 }
            + gamma(4) * (p.abs().max_element() + self.scale());
        SurfaceHit::new(root.t, n, error)
    }

    fn cap(&self, ray: &Ray, t: f64, axis: usize, entering: bool) -> SurfaceHit {
        let mut n = DVec3::ZERO;
        // Outward normal of the face: against the ray when entering.
        n[axis] = if (ray.dir[axis] < 0.0) == entering {
            1.0
        } else {
            -1.0
        };
        let p = ray.at(t);
        SurfaceHit::new(t, n, gamma(8) * (p.abs().max_element() + self.scale()))
    }

    /// The boundary events `want` asks for in `[t_min, t_max]`, caps and
    /// roots in increasing `t`, as `SurfaceHit`s made by `f` from the ray's
    /// buffers (in which `buf.events` holds them). The buffers are reused per
    /// thread, so a ray allocates nothing once they have grown to the tape's
    /// size (a nested call, if any, gets fresh ones).
    fn events<R>(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        want: Want,
        f: impl FnOnce(&Self, &mut Buffers) -> R,
    ) -> R {
        let mut buf = BUFFERS.with(|b| std::mem::take(&mut *b.borrow_mut()));
        self.events_with(ray, t_min, t_max, want, &mut buf);
        let r = f(self, &mut buf);
        BUFFERS.with(|b| *b.borrow_mut() = buf);
        r
    }

    fn events_with(&self, ray: &Ray, t_min: f64, t_max: f64, want: Want, buf: &mut Buffers) {
        buf.events.clear();
        let Some((t_in, ax_in, t_out, ax_out)) = slabs(&self.bounds, ray) else {
            return;
        };
        let (a, b) = (t_in.max(t_min), t_out.min(t_max));
        if !(a <= b) {
            return;
        }
        let mut g = TapeRay {
            tape: &self.tape,
            o: ray.origin,
            d: ray.dir,
            buf: &mut *buf,
        };
        // A face is a cap where the solid reaches it; `a` is the entry face
        // when the ray starts before it, `b` the exit face when it ends after.
        let ga = g.value(a);
        let entry = t_in >= t_min && inside_value(ga);
        let gb = g.value(b);
        let exit = t_out <= t_max && inside_value(gb);
        if entry {
            buf.events.push(Event::Cap {
                t: t_in,
                axis: ax_in,
                entering: true,
            });
        }
        if entry && want != Want::All || exit && want == Want::Any {
            if exit && !entry {
                buf.events.push(Event::Cap {
                    t: t_out,
                    axis: ax_out,
                    entering: false,
                });
            }
            return;
        }
        let dir_mag = ray.dir.abs().max_element();
        let dt_min = solve::min_width(
            ray.origin.abs().max_element(),
            dir_mag,
            a.abs().max(b.abs()),
            self.scale(),
        );
        let mut roots = std::mem::take(&mut buf.roots);
        roots.clear();
        let mut g = TapeRay {
            tape: &self.tape,
            o: ray.origin,
            d: ray.dir,
            buf: &mut *buf,
        };
        match self.method {
            Method::Interval => solve::find_roots_from(
                &mut g,
                ((a, ga), (b, gb)),
                dt_min,
                want,
                self.budget,
                &mut roots,
            ),
            Method::Lipschitz => {
                solve::find_roots_lipschitz(&mut g, a, b, dt_min, want, self.budget, &mut roots)
            }
        }
        buf.events.extend(roots.iter().map(|&r| Event::Root(r)));
        let found = !roots.is_empty();
        buf.roots = roots;
        if exit && !(found && want != Want::All) {
            buf.events.push(Event::Cap {
                t: t_out,
                axis: ax_out,
                entering: false,
            });
        }
    }

    /// The hit of an event and whether it enters the solid (`None` for a
    /// touch).
    fn event_hit(&self, ray: &Ray, e: Event, buf: &mut Buffers) -> (SurfaceHit, Option<bool>) {
        match e {
            Event::Cap { t, axis, entering } => (self.cap(ray, t, axis, entering), Some(entering)),
            Event::Root(r) => {
                let entering = match r.kind {
                    RootKind::Crossing { entering } => Some(entering),
                    RootKind::Touch => None,
                };
                (self.hit(ray, &r, buf), entering)
            }
        }
    }
}

thread_local! {
    static BUFFERS: std::cell::RefCell<Buffers> = std::cell::RefCell::new(Buffers::default());
}

#[inline]
fn inside_value(v: f64) -> bool {
    v < 0.0
}

impl Shape for ImplicitSurface {
    fn kind(&self) -> &'static str {
        self.name
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        self.events(ray, t_min, t_max, Want::First, |s, buf| {
            let e = *buf.events.first()?;
            Some(s.event_hit(ray, e, buf).0)
        })
    }

    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.events(ray, t_min, t_max, Want::Any, |_, buf| {
            !buf.events.is_empty()
        })
    }

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        self.events(ray, t_min, t_max, Want::All, |s, buf| {
            for i in 0..buf.events.len() {
                let e = buf.events[i];
                // A touch does not change inside-ness: not a crossing.
                if let (hit, Some(entering)) = s.event_hit(ray, e, buf) {
                    out.push(Crossing { hit, entering });
                }
            }
        });
        Ok(())
    }

    fn contains(&self, p: DVec3) -> Option<bool> {
        Some(self.bounds.contains(p) && inside_value(self.value(p)))
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of_val(self) + self.tape.memory_bytes()
    }
}
