//! Per-ray active sets: the component BVH finds the components whose
//! support the ray crosses, each gives a [`Support`] (its entry and exit
//! `t`, exact for points and ellipsoids, and the [`Chord`] of `q` along
//! the ray where the skeleton has one), and the [`Walk`] visits the entries
//! and exits in `t` order, cutting the ray into spans with a constant
//! active set. A ray then costs `O(log n + k log k)` for `k` active
//! components, not `O(n)`.
//!
//! Components whose kernel is polynomial only near the skeleton (the
//! three-piece soft object inside `r = b/3`) have a core interval too, so
//! a span knows whether every active component is polynomial on it.
//!
//! The walk merges the supports' events instead of sorting them all: the
//! supports are sorted by entry, and the next event is the earlier of the
//! next entry and the pending events of the active supports (a handful). A
//! support is active on a span `[t0, t1]` exactly when its entry is at or
//! before `t0` and its exit after it, and polynomial there when its
//! kernel is, or `t0` lies in its core interval.

use crate::blob::bvh::ComponentBvh;
use crate::blob::chord::Chord;
use crate::blob::field::Component;
use crate::math::Ray;

/// A component's support on one ray.
#[derive(Clone, Copy, Debug)]
pub struct Support {
    pub comp: u32,
    /// Which of `events` happens next (4: none).
    stage: u32,
    /// Entry (clipped to the sweep's `t_min`), the polynomial core's entry
    /// and exit, exit: in increasing order, and `+inf` after the last.
    /// Without a core both core events are at the exit.
    events: [f64; 5],
    /// Polynomial along the ray on the whole support.
    poly: bool,
    pub chord: Option<Chord>,
    /// [`Component::peak`].
    peak: f64,
}

impl Support {
    pub fn enter(&self) -> f64 {
        self.events[0]
    }

    pub fn exit(&self) -> f64 {
        self.events[3]
    }

    /// The next event, `+inf` after the last.
    #[inline]
    fn event(&self) -> f64 {
        self.events[self.stage as usize]
    }

    /// Passes the events at `t`.
    #[inline]
    fn pass(&mut self, t: f64) {
        while self.event() == t {
            self.stage += 1;
        }
    }

    fn done(&self) -> bool {
        self.stage >= 4
    }

    fn polynomial(&self) -> bool {
        self.poly || self.stage == 2
    }
}

/// Per-ray scratch, reused across rays (thread-local in the shape).
#[derive(Default, Debug)]
pub struct Scratch {
    pub supports: Vec<Support>,
    pub walk: Walk,
    /// The active components of the last span that ended inside.
    pub last: Vec<u32>,
}

/// The active set on the current span, in increasing component order (so
/// every sum over it has one fixed order).
#[derive(Default, Debug)]
pub struct Walk {
    active: Vec<Active>,
    /// The supports by entry, as [`entry_key`]s.
    order: Vec<u128>,
    /// The first of `order` not entered yet.
    next: usize,
    /// How many active components are not polynomial on the span.
    non_poly: usize,
    /// The active components, filled by [`Walk::components`].
    comps: Vec<u32>,
}

/// An active support: its next event, where it is, its peak.
#[derive(Clone, Copy, Debug)]
struct Active {
    t: f64,
    comp: u32,
    sup: u32,
    peak: f64,
}

impl Walk {
    /// The time of the first event; `None` without supports.
    pub fn start(&mut self, sups: &[Support]) -> Option<f64> {
        self.active.clear();
        self.next = 0;
        self.non_poly = 0;
        self.order.clear();
        self.order.extend(
            sups.iter()
                .enumerate()
                .map(|(k, s)| entry_key(s.enter(), s.comp, k as u32)),
        );
        self.order.sort_unstable();
        self.order.first().map(|&e| sups[e as u32 as usize].enter())
    }

    pub fn is_empty(&self) -> bool {
        self.active.is_empty()
    }

    /// The supports of the active components, in component order.
    pub fn supports<'s>(&'s self, all: &'s [Support]) -> impl Iterator<Item = &'s Support> + 's {
        self.active.iter().map(move |a| &all[a.sup as usize])
    }

    /// The active components, in increasing order.
    pub fn components(&mut self) -> &[u32] {
        self.comps.clear();
        self.comps.extend(self.active.iter().map(|a| a.comp));
        &self.comps
    }

    /// An upper bound of the sum of the active values on the whole ray
    /// (an all-sum tree's field there), from the supports' peaks.
    pub fn peak_sum(&self) -> f64 {
        self.active.iter().map(|a| a.peak).sum()
    }

    /// Whether every active component is polynomial on the span.
    pub fn all_polynomial(&self) -> bool {
        self.non_poly == 0
    }

    /// Applies every event at `t` (the time [`Walk::start`] or the last
    /// call returned) and returns the time of the next one, if any is left.
    pub fn advance(&mut self, sups: &mut [Support], t: f64) -> Option<f64> {
        let mut next = f64::INFINITY;
        let mut k = 0;
        while k < self.active.len() {
            let a = &mut self.active[k];
            if a.t == t {
                let s = &mut sups[a.sup as usize];
                let was = s.polynomial();
                s.pass(t);
                if s.done() {
                    self.non_poly -= !was as usize;
                    self.active.remove(k);
                    continue;
                }
                self.non_poly = self.non_poly + was as usize - s.polynomial() as usize;
                a.t = s.event();
            }
            if a.t < next {
                next = a.t;
            }
            k += 1;
        }
        while let Some(&e) = self.order.get(self.next) {
            let sup = e as u32;
            let s = &mut sups[sup as usize];
            let (enter, comp) = (s.enter(), s.comp);
            if enter != t {
                next = next.min(enter);
                break;
            }
            s.pass(t);
            if !s.done() {
                let a = Active {
                    t: s.event(),
                    comp,
                    sup,
                    peak: s.peak,
                };
                // In component order: from the back (entries come
                // roughly in component order along a ray, and the set is
                // a handful long).
                self.active.push(a);
                let mut j = self.active.len() - 1;
                while j > 0 && self.active[j - 1].comp > comp {
                    self.active.swap(j - 1, j);
                    j -= 1;
                }
                self.non_poly += !s.polynomial() as usize;
                next = next.min(a.t);
            }
            self.next += 1;
        }
        (next != f64::INFINITY).then_some(next)
    }
}

/// [`Walk::peak_sum`] over all of `sups`: a bound of the field on the
/// whole ray.
pub fn peak_sum(sups: &[Support]) -> f64 {
    sups.iter().map(|s| s.peak).sum()
}

/// A sort key of support `sup` of component `comp` entered at `t`: by
/// entry, then component (one integer comparison: the bits of `t` mapped
/// to an order-preserving `u64`, negative numbers reversed below the
/// positive ones).
#[inline]
fn entry_key(t: f64, comp: u32, sup: u32) -> u128 {
    let b = t.to_bits();
    let key = if b >> 63 == 1 { !b } else { b | 1 << 63 };
    (key as u128) << 64 | (comp as u128) << 32 | sup as u128
}

/// Collects the supports of the components the ray meets in
/// `[t_min, t_max]`. Entries before `t_min` are clipped to
/// it; exits are kept as they are (independent of `t_max`, so the spans
/// before `t_max` do not depend on it). `cores[i]`: the `q` below which
/// component `i`'s field is a polynomial along rays (1: everywhere, 0:
/// nowhere). Returns whether any support contains the ray at `t_min`.
pub fn collect(
    comps: &[Component],
    bvh: &ComponentBvh,
    cores: &[f64],
    ray: &Ray,
    t_min: f64,
    t_max: f64,
    out: &mut Vec<Support>,
) -> bool {
    out.clear();
    let mut clipped = false;
    let mut add = |i: u32, c: &Component, (chord, e, x): (Option<Chord>, f64, f64)| {
        // (NaN ends: no support.)
        if e.is_nan() || x.is_nan() || e > x || x < t_min || e > t_max {
            return;
        }
        if e <= t_min {
            clipped = true;
        }
        let enter = e.max(t_min);
        let mut events = [enter, x, x, x, f64::INFINITY];
        let core = cores[i as usize];
        if core > 0.0 && core < 1.0 {
            if let Some((ce, cx)) = c.skeleton.support_interval(ray, c.radius() * core.sqrt()) {
                let (ce, cx) = (ce.max(enter), cx.min(x));
                if ce < cx {
                    events[1..3].copy_from_slice(&[ce, cx]);
                }
            }
        }
        out.push(Support {
            comp: i,
            stage: 0,
            events,
            poly: core >= 1.0,
            peak: c.peak(chord.as_ref()),
            chord,
        });
    };
    bvh.visit_leaves(ray, t_min, t_max, |leaf| {
        for &i in leaf {
            let c = &comps[i as usize];
            if let Some(s) = c.support(ray) {
                add(i, c, s);
            }
        }
    });
    clipped
}
