//! Interval lists along a ray and their boolean algebra.
//!
//! A span list ([`Spans`]) is a sorted list of disjoint `[enter, exit]` intervals where
//! the ray is inside a solid. Lists may be non-contiguous (a ray through a
//! torus, or through `A ∪ B` with a gap). Combining two lists is one merge
//! sweep over their boundaries with the inside-state of each operand.
//!
//! Tiny intervals: a span thinner than the sum of its two boundaries' error
//! bounds in t cannot be told from an empty one (it is rounding, e.g. two
//! coincident faces); [`remove_slivers`] drops it. The bound comes from the
//! hits' own error estimates, not from a constant.

use crate::math::cost;
use crate::shapes::{Crossing, SurfaceHit};

/// The `hit` of a boundary that is no surface (a clip end of the ray range).
const NO_HIT: u32 = u32::MAX;

/// One end of a span: where, how uncertain, and by which surface hit (an
/// index into [`Spans::hits`], so spans stay small: they are sorted, merged
/// and copied at every node of a tree).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundary {
    pub t: f64,
    /// Bound on the error of `t`: the hit point's error along the ray.
    t_error: f64,
    hit: u32,
    /// Normals of this boundary point into the result (it bounds a
    /// subtracted solid); flip them for an outward normal.
    pub flip: bool,
}

impl Boundary {
    /// A span end cut by the ends of the ray range rather than by a surface.
    pub fn clip(t: f64) -> Self {
        Self {
            t,
            t_error: 0.0,
            hit: NO_HIT,
            flip: false,
        }
    }

    pub fn is_surface(&self) -> bool {
        self.hit != NO_HIT
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    pub enter: Boundary,
    pub exit: Boundary,
}

/// A solid's spans along one ray and the surface hits their boundaries
/// name.
#[derive(Clone, Debug, Default)]
pub struct Spans {
    pub list: Vec<Span>,
    pub hits: Vec<SurfaceHit>,
}

impl Spans {
    pub fn clear(&mut self) {
        self.list.clear();
        self.hits.clear();
    }

    /// Calls `f(hit, entering)` for the solid's crossings in
    /// `[t_lo, t_hi]`: every surface boundary there, in order, its normal
    /// outward.
    #[inline]
    pub fn each_crossing_in(&self, t_lo: f64, t_hi: f64, mut f: impl FnMut(SurfaceHit, bool)) {
        for sp in &self.list {
            for (b, entering) in [(&sp.enter, true), (&sp.exit, false)] {
                if let Some(hit) = self.outward_hit(b) {
                    if b.t >= t_lo && b.t <= t_hi {
                        f(hit, entering);
                    }
                }
            }
        }
    }

    /// The hit of a boundary as it bounds the result: outward normal.
    pub fn outward_hit(&self, b: &Boundary) -> Option<SurfaceHit> {
        let mut h = *self.hits.get(b.hit as usize)?;
        if b.flip {
            h.normal = -h.normal;
            h.shading_normal = -h.shading_normal;
        }
        Some(h)
    }
}

/// Appends to `out` the spans of a solid from its crossings (sorted by t)
/// within `[t_lo, t_hi]`, the ray's range inside the solid's bounds: at
/// `t_lo` the ray is outside unless the first crossing says otherwise (an
/// exit before any entry). The crossings' hits go to `hits`; `dir_len` is
/// the length of the ray's direction, which turns a point's error into an
/// error of `t`.
pub fn from_crossings(
    crossings: &[Crossing],
    t_lo: f64,
    t_hi: f64,
    dir_len: f64,
    out: &mut Vec<Span>,
    hits: &mut Vec<SurfaceHit>,
) {
    let mut builder = SpanBuilder::new(t_lo, dir_len, out, hits);
    for c in crossings {
        builder.push(c.hit, c.entering);
    }
    builder.finish(t_hi);
}

/// The inside-state machine of [`from_crossings`]: crossings in, spans out
/// (`push` each in order, then `finish`).
pub struct SpanBuilder<'a> {
    t_lo: f64,
    dir_len: f64,
    first: usize,
    open: Option<Boundary>,
    out: &'a mut Vec<Span>,
    hits: &'a mut Vec<SurfaceHit>,
}

impl<'a> SpanBuilder<'a> {
    pub fn new(
        t_lo: f64,
        dir_len: f64,
        out: &'a mut Vec<Span>,
        hits: &'a mut Vec<SurfaceHit>,
    ) -> Self {
        Self {
            t_lo,
            dir_len,
            first: out.len(),
            open: None,
            out,
            hits,
        }
    }

    #[inline]
    pub fn push(&mut self, hit: SurfaceHit, entering: bool) {
        let b = Boundary {
            t: hit.t,
            t_error: hit.error / self.dir_len.max(f64::MIN_POSITIVE),
            hit: self.hits.len() as u32,
            flip: false,
        };
        self.hits.push(hit);
        match (entering, self.open) {
            (true, None) => self.open = Some(b),
            (false, Some(enter)) => {
                self.out.push(Span { enter, exit: b });
                self.open = None;
            }
            (false, None) if self.out.len() == self.first => self.out.push(Span {
                enter: Boundary::clip(self.t_lo),
                exit: b,
            }),
            // A repeated entry or exit (a tangent touch reported once):
            // keep the state, ignore the event.
            _ => {}
        }
    }

    pub fn finish(self, t_hi: f64) {
        if let Some(enter) = self.open {
            self.out.push(Span {
                enter,
                exit: Boundary::clip(t_hi),
            });
        }
    }
}

/// The boolean operations, as functions of the two inside-states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    Union,
    Intersection,
    Difference,
}

impl Op {
    /// The scene-format node name.
    pub fn name(self) -> &'static str {
        match self {
            Op::Union => "union",
            Op::Intersection => "intersection",
            Op::Difference => "difference",
        }
    }

    fn apply(self, a: bool, b: bool) -> bool {
        match self {
            Op::Union => a || b,
            Op::Intersection => a && b,
            Op::Difference => a && !b,
        }
    }
}

/// A span boundary in the merge: `(t, is_entry, from_b, boundary)`.
pub type Event = (f64, bool, bool, Boundary);

/// Combines two span lists into `out` (`events` is scratch). At equal t,
/// exits are processed before entries (and `a` before `b`), so coincident
/// faces give a zero-length span at most, which [`remove_slivers`] then
/// drops: results are predictable.
///
/// An operand's span of no width (a tangent touch, a ray through a box's
/// edge) bounds no volume, so it takes no part: its exit would sort before
/// its own entry and leave the operand inside for the rest of the sweep.
pub fn combine(op: Op, a: &[Span], b: &[Span], events: &mut Vec<Event>, out: &mut Vec<Span>) {
    events.clear();
    for (list, from_b) in [(a, false), (b, true)] {
        for s in list.iter().filter(|s| s.exit.t > s.enter.t) {
            events.push((s.enter.t, true, from_b, s.enter));
            events.push((s.exit.t, false, from_b, s.exit));
        }
    }
    events.sort_by(|x, y| {
        x.0.total_cmp(&y.0)
            .then(x.1.cmp(&y.1)) // exits (false) first
            .then(x.2.cmp(&y.2))
    });
    // A merged span end is the unit of a combine's work.
    cost::add(events.len() as u64);
    let (mut in_a, mut in_b) = (false, false);
    let mut inside = false;
    let mut open: Option<Boundary> = None;
    for &(_, entry, from_b, mut boundary) in events.iter() {
        if from_b {
            in_b = entry;
        } else {
            in_a = entry;
        }
        let now = op.apply(in_a, in_b);
        if now == inside {
            continue;
        }
        // A boundary of b in a difference bounds the subtracted solid.
        if from_b && op == Op::Difference {
            boundary.flip = !boundary.flip;
        }
        if now {
            open = Some(boundary);
        } else if let Some(enter) = open.take() {
            out.push(Span {
                enter,
                exit: boundary,
            });
        }
        inside = now;
    }
}

/// Drops spans thinner than their boundaries' error bounds.
pub fn remove_slivers(spans: &mut Vec<Span>) {
    spans.retain(|s| {
        let width = s.exit.t - s.enter.t;
        width > s.enter.t_error + s.exit.t_error
    });
}

/// Point membership of a t in a span list (for tests and oracles).
pub fn contains(spans: &[Span], t: f64) -> bool {
    spans.iter().any(|s| s.enter.t <= t && t <= s.exit.t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn span(t0: f64, t1: f64) -> Span {
        Span {
            enter: Boundary::clip(t0),
            exit: Boundary::clip(t1),
        }
    }

    /// A span of no width in either operand changes nothing, before or
    /// after the other operand's spans.
    #[test]
    fn spans_of_no_width_take_no_part() {
        let (mut events, mut out) = (Vec::new(), Vec::new());
        let cases = [
            (
                Op::Difference,
                vec![span(5.0, 6.0)],
                vec![span(2.0, 2.0), span(7.0, 8.0)],
                vec![span(5.0, 6.0)],
            ),
            (
                Op::Intersection,
                vec![span(1.0, 1.0), span(5.0, 6.0)],
                vec![span(4.0, 9.0)],
                vec![span(5.0, 6.0)],
            ),
            (
                Op::Union,
                vec![span(2.0, 2.0)],
                vec![span(5.0, 6.0)],
                vec![span(5.0, 6.0)],
            ),
            (
                Op::Union,
                vec![span(5.0, 6.0)],
                vec![span(3.0, 3.0)],
                vec![span(5.0, 6.0)],
            ),
        ];
        for (op, a, b, want) in cases {
            out.clear();
            combine(op, &a, &b, &mut events, &mut out);
            assert_eq!(out, want, "{op:?} of {a:?} and {b:?}");
        }
    }
}
