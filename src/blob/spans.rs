//! Per-ray active sets: a BVH over the components' support boxes finds the
//! components whose support the ray crosses, each gives its entry and exit
//! `t` (exact for points and ellipsoids), and the sorted entries and exits
//! cut the ray into spans with a constant active set. A ray then costs
//! `O(log n + k log k)` for `k` active components, not `O(n)`.
//!
//! Components whose kernel is polynomial only near the skeleton (the
//! three-piece soft object inside `r = b/3`) add two more events there, so
//! a span knows whether every active component is polynomial on it.

use crate::blob::field::Component;
use crate::math::{Aabb, DVec3, Ray};

#[derive(Clone, Copy, Debug)]
struct BvhNode {
    bounds: Aabb,
    /// Leaf: `count > 0`, components `first..first + count` of `order`;
    /// inner: children `first` and `first + 1`.
    first: u32,
    count: u32,
}

/// A binary BVH over component support boxes (median split on the widest
/// centroid axis, up to 4 components per leaf).
#[derive(Clone, Debug, Default)]
pub struct ComponentBvh {
    nodes: Vec<BvhNode>,
    order: Vec<u32>,
}

const LEAF: usize = 4;

impl ComponentBvh {
    pub fn build(boxes: &[Aabb]) -> Self {
        let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * boxes.len() / LEAF + 1);
        if !boxes.is_empty() {
            nodes.push(BvhNode {
                bounds: Aabb::EMPTY,
                first: 0,
                count: 0,
            });
            Self::split(boxes, &mut order, 0, boxes.len(), 0, &mut nodes);
        }
        ComponentBvh { nodes, order }
    }

    fn split(
        boxes: &[Aabb],
        order: &mut [u32],
        lo: usize,
        hi: usize,
        at: usize,
        nodes: &mut Vec<BvhNode>,
    ) {
        let bounds = order[lo..hi]
            .iter()
            .fold(Aabb::EMPTY, |b, &i| b.union(boxes[i as usize]));
        if hi - lo <= LEAF {
            nodes[at] = BvhNode {
                bounds,
                first: lo as u32,
                count: (hi - lo) as u32,
            };
            return;
        }
        let cb = order[lo..hi].iter().fold(Aabb::EMPTY, |b, &i| {
            b.with_point(boxes[i as usize].center())
        });
        let ext = cb.diagonal();
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        let mid = (lo + hi) / 2;
        order[lo..hi].select_nth_unstable_by(mid - lo, |&a, &b| {
            boxes[a as usize].center()[axis].total_cmp(&boxes[b as usize].center()[axis])
        });
        let first = nodes.len();
        nodes.push(BvhNode {
            bounds: Aabb::EMPTY,
            first: 0,
            count: 0,
        });
        nodes.push(BvhNode {
            bounds: Aabb::EMPTY,
            first: 0,
            count: 0,
        });
        nodes[at] = BvhNode {
            bounds,
            first: first as u32,
            count: 0,
        };
        Self::split(boxes, order, lo, mid, first, nodes);
        Self::split(boxes, order, mid, hi, first + 1, nodes);
    }

    /// Calls `f` for every component whose box the ray meets in
    /// `[t0, t1]`.
    pub fn visit(&self, ray: &Ray, t0: f64, t1: f64, mut f: impl FnMut(u32)) {
        if self.nodes.is_empty() {
            return;
        }
        let inv_dir = DVec3::ONE / ray.dir;
        let mut stack: smallvec::SmallVec<[u32; 64]> = smallvec::SmallVec::new();
        stack.push(0);
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i as usize];
            if n.bounds.ray_range_inv(ray, inv_dir, t0, t1).is_none() {
                continue;
            }
            if n.count > 0 {
                for &c in &self.order[n.first as usize..(n.first + n.count) as usize] {
                    f(c);
                }
            } else {
                stack.push(n.first + 1);
                stack.push(n.first);
            }
        }
    }

    /// Components whose box contains `p`.
    pub fn visit_point(&self, p: crate::math::DVec3, mut f: impl FnMut(u32)) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack: smallvec::SmallVec<[u32; 64]> = smallvec::SmallVec::new();
        stack.push(0);
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i as usize];
            if !n.bounds.contains(p) {
                continue;
            }
            if n.count > 0 {
                for &c in &self.order[n.first as usize..(n.first + n.count) as usize] {
                    f(c);
                }
            } else {
                stack.push(n.first + 1);
                stack.push(n.first);
            }
        }
    }

    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<BvhNode>() + self.order.len() * 4
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum EventKind {
    /// Leaving the polynomial core (ordered first at equal t).
    CoreExit,
    Exit,
    Enter,
    CoreEnter,
}

#[derive(Clone, Copy, Debug)]
pub struct Event {
    pub t: f64,
    pub kind: EventKind,
    pub comp: u32,
}

/// Per-ray scratch, reused across rays (thread-local in the shape).
#[derive(Default, Debug)]
pub struct Scratch {
    pub events: Vec<Event>,
    pub active: ActiveSet,
    /// The active set sorted (sums in a fixed order).
    pub sorted: Vec<u32>,
}

/// The components whose support the ray is in on the current span, and for
/// each whether its field is a polynomial along the ray there (its kernel's
/// polynomial core), kept up to date event by event.
#[derive(Default, Debug)]
pub struct ActiveSet {
    pub comps: Vec<u32>,
    poly: Vec<bool>,
    /// How many active components are not polynomial on the span.
    non_poly: usize,
}

impl ActiveSet {
    pub fn clear(&mut self) {
        self.comps.clear();
        self.poly.clear();
        self.non_poly = 0;
    }

    /// Whether every active component is polynomial on the span.
    pub fn all_polynomial(&self) -> bool {
        self.non_poly == 0
    }

    /// Applies one event; `polynomial` says whether an entering component's
    /// field is polynomial on entry.
    pub fn apply(&mut self, e: &Event, polynomial: bool) {
        let slot = || self.comps.iter().position(|&a| a == e.comp);
        match e.kind {
            EventKind::Enter => {
                self.comps.push(e.comp);
                self.poly.push(polynomial);
                self.non_poly += !polynomial as usize;
            }
            EventKind::Exit => {
                if let Some(k) = slot() {
                    self.non_poly -= !self.poly[k] as usize;
                    self.comps.swap_remove(k);
                    self.poly.swap_remove(k);
                }
            }
            EventKind::CoreEnter | EventKind::CoreExit => {
                if let Some(k) = slot() {
                    let p = e.kind == EventKind::CoreEnter;
                    if self.poly[k] != p {
                        self.poly[k] = p;
                        if p {
                            self.non_poly -= 1;
                        } else {
                            self.non_poly += 1;
                        }
                    }
                }
            }
        }
    }
}

/// Collects the events of the components the ray meets in `[t_min, t_max]`.
/// Entries before `t_min` are clipped to it; exits are kept as they are
/// (independent of `t_max`, so the spans before `t_max` do not depend on
/// it). Returns whether any support contains the ray at `t_min`.
pub fn collect(
    comps: &[Component],
    bvh: &ComponentBvh,
    quadratic_ok: &[bool],
    ray: &Ray,
    t_min: f64,
    t_max: f64,
    out: &mut Vec<Event>,
) -> bool {
    out.clear();
    let mut clipped = false;
    bvh.visit(ray, t_min, t_max, |i| {
        let c = &comps[i as usize];
        let r = c.radius();
        let Some((e, x)) = c.support_interval(ray) else {
            return;
        };
        if x < t_min || e > t_max {
            return;
        }
        if e <= t_min {
            clipped = true;
        }
        out.push(Event {
            t: e.max(t_min),
            kind: EventKind::Enter,
            comp: i,
        });
        out.push(Event {
            t: x,
            kind: EventKind::Exit,
            comp: i,
        });
        let core = c.kernel.polynomial_below();
        if core > 0.0 && core < 1.0 && quadratic_ok[i as usize] {
            if let Some((ce, cx)) = c.skeleton.support_interval(ray, r * core.sqrt()) {
                if cx > t_min {
                    out.push(Event {
                        t: ce.max(t_min),
                        kind: EventKind::CoreEnter,
                        comp: i,
                    });
                    out.push(Event {
                        t: cx,
                        kind: EventKind::CoreExit,
                        comp: i,
                    });
                }
            }
        }
    });
    out.sort_unstable_by(|a, b| {
        a.t.total_cmp(&b.t)
            .then(a.kind.cmp(&b.kind))
            .then(a.comp.cmp(&b.comp))
    });
    clipped
}
