//! Interval lists along a ray and their boolean algebra.
//!
//! A [`SpanList`] is a sorted list of disjoint `[enter, exit]` intervals where
//! the ray is inside a solid. Lists may be non-contiguous (a ray through a
//! torus, or through `A ∪ B` with a gap). Combining two lists is one merge
//! sweep over their boundaries with the inside-state of each operand.
//!
//! Tiny intervals: a span thinner than the sum of its two boundaries' error
//! bounds in t cannot be told from an empty one (it is rounding, e.g. two
//! coincident faces); [`remove_slivers`] drops it. The bound comes from the
//! hits' own error estimates, not from a constant.

use smallvec::SmallVec;

use crate::shapes::{Crossing, SurfaceHit};

/// One end of a span: where and by which surface hit (None where the span
/// is cut by the ends of the ray range rather than by a surface).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundary {
    pub t: f64,
    pub hit: Option<SurfaceHit>,
    /// Normals of this boundary point into the result (it bounds a
    /// subtracted solid); flip them for an outward normal.
    pub flip: bool,
}

impl Boundary {
    pub fn clip(t: f64) -> Self {
        Self {
            t,
            hit: None,
            flip: false,
        }
    }

    /// Error bound of `t`, from the hit point's error along a ray of
    /// direction length `dir_len`.
    fn t_error(&self, dir_len: f64) -> f64 {
        self.hit
            .map_or(0.0, |h| h.error / dir_len.max(f64::MIN_POSITIVE))
    }

    /// The hit as it bounds the result: outward normal.
    pub fn outward_hit(&self) -> Option<SurfaceHit> {
        self.hit.map(|mut h| {
            if self.flip {
                h.normal = -h.normal;
                h.shading_normal = -h.shading_normal;
            }
            h
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    pub enter: Boundary,
    pub exit: Boundary,
}

/// Most rays cross few spans: keep them on the stack.
pub type SpanList = SmallVec<[Span; 8]>;

/// Spans of a solid from its crossings (sorted by t) within `[t_lo, t_hi]`,
/// the ray's range inside the solid's bounds: at `t_lo` the ray is outside
/// unless the first crossing says otherwise (an exit before any entry).
pub fn from_crossings(crossings: &[Crossing], t_lo: f64, t_hi: f64) -> SpanList {
    let mut out = SpanList::new();
    let mut open: Option<Boundary> = None;
    for c in crossings {
        let b = Boundary {
            t: c.hit.t,
            hit: Some(c.hit),
            flip: false,
        };
        match (c.entering, open) {
            (true, None) => open = Some(b),
            (false, Some(enter)) => {
                out.push(Span { enter, exit: b });
                open = None;
            }
            (false, None) if out.is_empty() => out.push(Span {
                enter: Boundary::clip(t_lo),
                exit: b,
            }),
            // A repeated entry or exit (a tangent touch reported once):
            // keep the state, ignore the event.
            _ => {}
        }
    }
    if let Some(enter) = open {
        out.push(Span {
            enter,
            exit: Boundary::clip(t_hi),
        });
    }
    out
}

/// The boolean operations, as functions of the two inside-states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    Union,
    Intersection,
    Difference,
}

impl Op {
    fn apply(self, a: bool, b: bool) -> bool {
        match self {
            Op::Union => a || b,
            Op::Intersection => a && b,
            Op::Difference => a && !b,
        }
    }
}

/// Combines two span lists. At equal t, exits are processed before entries
/// (and `a` before `b`), so coincident faces give a zero-length span at most,
/// which [`remove_slivers`] then drops: results are predictable.
pub fn combine(op: Op, a: &[Span], b: &[Span]) -> SpanList {
    // Events: (t, is_entry, from_b, boundary).
    let mut events: SmallVec<[(f64, bool, bool, Boundary); 32]> = SmallVec::new();
    for (list, from_b) in [(a, false), (b, true)] {
        for s in list {
            events.push((s.enter.t, true, from_b, s.enter));
            events.push((s.exit.t, false, from_b, s.exit));
        }
    }
    events.sort_by(|x, y| {
        x.0.total_cmp(&y.0)
            .then(x.1.cmp(&y.1)) // exits (false) first
            .then(x.2.cmp(&y.2))
    });
    let (mut in_a, mut in_b) = (false, false);
    let mut inside = false;
    let mut out = SpanList::new();
    let mut open: Option<Boundary> = None;
    for (_, entry, from_b, mut boundary) in events {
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
    out
}

/// Drops spans thinner than their boundaries' error bounds.
pub fn remove_slivers(spans: &mut SpanList, dir_len: f64) {
    spans.retain(|s| {
        let width = s.exit.t - s.enter.t;
        width > s.enter.t_error(dir_len) + s.exit.t_error(dir_len)
    });
}

/// Point membership of a t in a span list (for tests and oracles).
pub fn contains(spans: &[Span], t: f64) -> bool {
    spans.iter().any(|s| s.enter.t <= t && t <= s.exit.t)
}
