//! A CSG node: a boolean operation over two solids, itself a solid `Shape`.
//!
//! Per ray, each child's crossings inside the child's own box become a span
//! list ([`spans::from_crossings`]), the lists are combined, slivers removed,
//! and the nearest surviving boundary in `[t_min, t_max]` is the hit.
//! Bounds follow the operation (intersection: both boxes' overlap;
//! difference: the left box), so a ray that misses them costs one box test,
//! and an operand whose result cannot matter is not intersected at all.

use std::cell::RefCell;
use std::sync::Arc;

use crate::csg::spans::{self, Op, SpanList};
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::{Crossing, NotSolid, Shape, SurfaceHit};

pub type CsgOp = Op;

#[derive(Debug)]
pub struct Csg {
    op: Op,
    left: Arc<dyn Shape>,
    right: Arc<dyn Shape>,
    bounds: Aabb,
    left_parts: u32,
}

thread_local! {
    /// Reused crossing buffers: no allocation per ray once warm.
    static SCRATCH: RefCell<Vec<Vec<Crossing>>> = const { RefCell::new(Vec::new()) };
}

fn with_scratch<R>(f: impl FnOnce(&mut Vec<Crossing>) -> R) -> R {
    let mut buf = SCRATCH.with(|s| s.borrow_mut().pop()).unwrap_or_default();
    buf.clear();
    let r = f(&mut buf);
    SCRATCH.with(|s| s.borrow_mut().push(buf));
    r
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
        Self {
            op,
            left,
            right,
            bounds,
            left_parts,
        }
    }

    /// Whether a shape can be a CSG operand.
    pub fn check_solid(shape: &dyn Shape) -> Result<(), NotSolid> {
        let probe = Ray::new(DVec3::ZERO, DVec3::X);
        let mut out = Vec::new();
        shape.crossings(&probe, 0.0, 0.0, &mut out)
    }

    /// Spans of one operand along the whole line within its box, its parts
    /// renumbered into this node's part range.
    fn child_spans(&self, child: &dyn Shape, part_offset: u32, ray: &Ray) -> SpanList {
        let Some((lo, hi)) = child
            .bounds()
            .ray_range(ray, f64::NEG_INFINITY, f64::INFINITY)
        else {
            return SpanList::new();
        };
        with_scratch(|buf| {
            if child.crossings(ray, lo, hi, buf).is_err() {
                return SpanList::new();
            }
            if part_offset != 0 {
                for c in buf.iter_mut() {
                    c.hit.part += part_offset;
                }
            }
            spans::from_crossings(buf, lo, hi)
        })
    }

    /// The result's spans along the ray (empty when the ray misses the box).
    pub fn spans(&self, ray: &Ray) -> SpanList {
        if self.bounds.is_empty()
            || self
                .bounds
                .ray_range(ray, f64::NEG_INFINITY, f64::INFINITY)
                .is_none()
        {
            return SpanList::new();
        }
        let a = self.child_spans(self.left.as_ref(), 0, ray);
        // Skip the right operand where it cannot change the result.
        if a.is_empty() && self.op != Op::Union {
            return a;
        }
        let b = self.child_spans(self.right.as_ref(), self.left_parts, ray);
        let mut out = match (self.op, b.is_empty()) {
            (Op::Union | Op::Difference, true) => a,
            _ => spans::combine(self.op, &a, &b),
        };
        spans::remove_slivers(&mut out, ray.dir.length());
        out
    }

    /// Nearest surface boundary in `[t_min, t_max]`.
    fn first_boundary(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        self.spans(ray)
            .iter()
            .flat_map(|s| [s.enter, s.exit])
            .find(|b| b.hit.is_some() && b.t >= t_min && b.t <= t_max)
            .and_then(|b| b.outward_hit())
    }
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

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        for s in self.spans(ray) {
            for (b, entering) in [(s.enter, true), (s.exit, false)] {
                if let Some(hit) = b.outward_hit() {
                    if b.t >= t_min && b.t <= t_max {
                        out.push(Crossing { hit, entering });
                    }
                }
            }
        }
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
}
