//! A CSG node: a boolean operation over two solids, itself a solid `Shape`.
//!
//! Per ray, each child's crossings inside the child's own box become a span
//! list ([`spans::from_crossings`]), the lists are combined, slivers removed,
//! and the nearest surviving boundary in `[t_min, t_max]` is the hit.
//! Bounds follow the operation (intersection: both boxes' overlap;
//! difference: the left box), so a ray that misses them costs one box test,
//! and an operand whose result cannot matter is not intersected at all.

use std::any::Any;
use std::cell::RefCell;
use std::sync::Arc;

use crate::csg::spans::{self, Event, Op, Span, SpanBuilder, Spans};
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::{Crossing, NotSolid, Shape, SurfaceHit};

pub type CsgOp = Op;

#[derive(Debug)]
pub struct Csg {
    op: Op,
    left: Arc<dyn Shape>,
    right: Arc<dyn Shape>,
    bounds: Aabb,
    /// The operands' bounds, read once per ray each.
    operand_bounds: [Aabb; 2],
    left_parts: u32,
    depth: u32,
}

/// What one node needs per ray, reused across rays: no allocation once
/// warm, and no span list copied between the steps.
#[derive(Default)]
struct Scratch {
    crossings: Vec<Crossing>,
    left: Vec<Span>,
    right: Vec<Span>,
    events: Vec<Event>,
    result: Spans,
}

thread_local! {
    /// A stack, not one value: a node's operands may be CSG nodes, which
    /// take their own scratch while the parent holds its.
    /// (Boxed, so taking one out and putting it back moves a pointer, not
    /// the scratch itself.)
    #[allow(clippy::vec_box)]
    static SCRATCH: RefCell<Vec<Box<Scratch>>> = const { RefCell::new(Vec::new()) };
}

impl Csg {
    /// Both operands must be solids (`crossings` implemented); the scene
    /// loader checks it with [`Csg::check_solid`] and reports the position.
    pub fn new(op: Op, left: Arc<dyn Shape>, right: Arc<dyn Shape>) -> Self {
        let (lb, rb) = (left.bounds(), right.bounds());
        let bounds = match op {
            Op::Union => lb.union(rb),
            Op::Intersection => lb.intersection(rb),
            Op::Difference => lb,
        };
        let left_parts = left.part_count();
        let depth = left.depth().max(right.depth()) + 1;
        Self {
            op,
            left,
            right,
            bounds,
            operand_bounds: [lb, rb],
            left_parts,
            depth,
        }
    }

    /// Whether a shape can be a CSG operand.
    pub fn check_solid(shape: &dyn Shape) -> Result<(), NotSolid> {
        let probe = Ray::new(DVec3::ZERO, DVec3::X);
        let mut out = Vec::new();
        shape.crossings(&probe, 0.0, 0.0, &mut out)
    }

    /// Appends the spans of one operand along the whole line within its
    /// box, the line's `t` range `(lo, hi)` there, to `out`, its parts
    /// renumbered into this node's part range.
    #[allow(clippy::too_many_arguments)]
    fn child_spans(
        &self,
        child: &dyn Shape,
        (lo, hi): (f64, f64),
        part_offset: u32,
        ray: &Ray,
        inv_dir: DVec3,
        crossings: &mut Vec<Crossing>,
        out: &mut Vec<Span>,
        hits: &mut Vec<SurfaceHit>,
    ) {
        // A CSG operand's spans are taken as they are (the box test its
        // own `crossings` would repeat is the one just done).
        if let Some(csg) = (child as &dyn Any).downcast_ref::<Csg>() {
            let mut s = SCRATCH.with(|p| p.borrow_mut().pop()).unwrap_or_default();
            csg.spans_in_box(ray, inv_dir, (lo, hi), &mut s);
            let mut spans = SpanBuilder::new(lo, ray.dir.length(), out, hits);
            s.result.each_crossing_in(lo, hi, |mut hit, entering| {
                hit.part += part_offset;
                spans.push(hit, entering);
            });
            spans.finish(hi);
            SCRATCH.with(|p| p.borrow_mut().push(s));
            return;
        }
        crossings.clear();
        if child.crossings(ray, lo, hi, crossings).is_err() {
            return;
        }
        if part_offset != 0 {
            for c in crossings.iter_mut() {
                c.hit.part += part_offset;
            }
        }
        spans::from_crossings(crossings, lo, hi, ray.dir.length(), out, hits);
    }

    /// The result's spans along the ray into `s.result` (empty when the ray
    /// misses the box).
    fn spans_into(&self, ray: &Ray, s: &mut Scratch) {
        // One reciprocal for the three box tests (the same bits as each
        // test dividing on its own).
        let inv_dir = DVec3::ONE / ray.dir;
        let range = match self.bounds.is_empty() {
            true => None,
            false => self
                .bounds
                .ray_range_inv(ray, inv_dir, f64::NEG_INFINITY, f64::INFINITY),
        };
        let Some(range) = range else {
            s.result.clear();
            return;
        };
        self.spans_in_box(ray, inv_dir, range, s);
    }

    /// [`Csg::spans_into`] for a ray known to meet the node's box, over the
    /// line's `t` range `range` there (`inv_dir` = `1 / ray.dir`).
    fn spans_in_box(&self, ray: &Ray, inv_dir: DVec3, range: (f64, f64), s: &mut Scratch) {
        s.result.clear();
        s.left.clear();
        s.right.clear();
        let hits = &mut s.result.hits;
        let line = |b: &Aabb| b.ray_range_inv(ray, inv_dir, f64::NEG_INFINITY, f64::INFINITY);
        // A difference's box is its left operand's: the same range.
        let left = match self.op {
            Op::Difference => Some(range),
            _ => line(&self.operand_bounds[0]),
        };
        if let Some(range) = left {
            self.child_spans(
                self.left.as_ref(),
                range,
                0,
                ray,
                inv_dir,
                &mut s.crossings,
                &mut s.left,
                hits,
            );
        }
        let right = line(&self.operand_bounds[1]);
        if self.op != Op::Union {
            // Skip the right operand where it cannot change the result:
            // the left is empty, or the right's spans (within its box's
            // range) all lie strictly before or after the left's, so that
            // the combination is the left (a difference) or empty (an
            // intersection).
            let apart = match (right, s.left.first(), s.left.last()) {
                (None, _, _) => true,
                (Some((lo, hi)), Some(first), Some(last)) => hi < first.enter.t || lo > last.exit.t,
                (Some(_), _, _) => true,
            };
            if apart {
                if self.op == Op::Difference {
                    std::mem::swap(&mut s.result.list, &mut s.left);
                    spans::remove_slivers(&mut s.result.list);
                }
                return;
            }
        }
        let Some(right) = right else {
            // A union with nothing of the right operand on this line.
            std::mem::swap(&mut s.result.list, &mut s.left);
            spans::remove_slivers(&mut s.result.list);
            return;
        };
        let right_parts = self.left_parts;
        self.child_spans(
            self.right.as_ref(),
            right,
            right_parts,
            ray,
            inv_dir,
            &mut s.crossings,
            &mut s.right,
            hits,
        );
        match (self.op, s.right.is_empty()) {
            (Op::Union | Op::Difference, true) => std::mem::swap(&mut s.result.list, &mut s.left),
            _ => spans::combine(
                self.op,
                &s.left,
                &s.right,
                &mut s.events,
                &mut s.result.list,
            ),
        }
        spans::remove_slivers(&mut s.result.list);
    }

    /// Runs `f` on the result's spans along the ray.
    fn with_spans<R>(&self, ray: &Ray, f: impl FnOnce(&Spans) -> R) -> R {
        let mut s = SCRATCH.with(|p| p.borrow_mut().pop()).unwrap_or_default();
        self.spans_into(ray, &mut s);
        let r = f(&s.result);
        SCRATCH.with(|p| p.borrow_mut().push(s));
        r
    }

    /// The result's spans along the ray (empty when the ray misses the box),
    /// for tests and oracles; rendering reads them in place.
    pub fn spans(&self, ray: &Ray) -> Spans {
        self.with_spans(ray, Spans::clone)
    }

    /// Nearest surface boundary in `[t_min, t_max]`.
    fn first_boundary(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        self.with_spans(ray, |s| {
            s.list
                .iter()
                .flat_map(|sp| [sp.enter, sp.exit])
                .find(|b| b.is_surface() && b.t >= t_min && b.t <= t_max)
                .and_then(|b| s.outward_hit(&b))
        })
    }
}

/// Whether the segment `[t_min, t_max]` of `ray` lies wholly outside the
/// solid `s`: it starts outside and meets no boundary. (Only a definite
/// "outside" counts: a shape that cannot tell says nothing.)
fn stays_outside(s: &dyn Shape, ray: &Ray, t_min: f64, t_max: f64) -> bool {
    t_min.is_finite() && s.contains(ray.at(t_min)) == Some(false) && !s.occluded(ray, t_min, t_max)
}

impl Shape for Csg {
    fn kind(&self) -> &'static str {
        match self.op {
            Op::Union => "csg-union",
            Op::Intersection => "csg-intersection",
            Op::Difference => "csg-difference",
        }
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        self.first_boundary(ray, t_min, t_max)
    }

    /// Any-hit without span lists where the operands decide it. A shadow
    /// ray starts and ends outside the solid, so it meets a union exactly
    /// where it meets an operand, each able to stop at its first boundary.
    /// A segment that stays outside one operand of an intersection, or
    /// outside the first operand of a difference, stays outside the result:
    /// no boundary there. Otherwise (a boundary of one operand counts only
    /// inside or outside the other) the spans decide.
    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let outside = |s: &dyn Shape| stays_outside(s, ray, t_min, t_max);
        match self.op {
            Op::Union => {
                self.left.occluded(ray, t_min, t_max) || self.right.occluded(ray, t_min, t_max)
            }
            Op::Intersection if outside(&*self.left) || outside(&*self.right) => false,
            Op::Difference if outside(&*self.left) => false,
            _ => self.first_boundary(ray, t_min, t_max).is_some(),
        }
    }

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        self.with_spans(ray, |s| {
            s.each_crossing_in(t_min, t_max, |hit, entering| {
                out.push(Crossing { hit, entering })
            })
        });
        Ok(())
    }

    fn contains(&self, p: DVec3) -> Option<bool> {
        let a = self.left.contains(p)?;
        let b = self.right.contains(p)?;
        Some(match self.op {
            Op::Union => a || b,
            Op::Intersection => a && b,
            Op::Difference => a && !b,
        })
    }

    fn part_count(&self) -> u32 {
        self.left_parts + self.right.part_count()
    }

    fn part_material(&self, part: u32) -> Option<u32> {
        if part < self.left_parts {
            self.left.part_material(part)
        } else {
            self.right.part_material(part - self.left_parts)
        }
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.left.memory_bytes() + self.right.memory_bytes()
    }

    fn depth(&self) -> u32 {
        self.depth
    }
}
