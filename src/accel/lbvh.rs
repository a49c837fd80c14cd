//! A CWBVH written straight from boxes already in Morton order: the
//! clustered top level's builder ([`crate::accel::tlas`]).
//!
//! obvhs builds a CWBVH by PLOC, reinsertion and a cost-driven collapse of
//! the binary tree, which for instance boxes costs several times what
//! computing the boxes does (docs/benchmarks.md). Here the order is given,
//! so a node is cut where the Morton codes of its run first differ (a
//! linear BVH): a node's run is split, largest part first, into up to
//! eight parts ([`Writer::parts`]); a part of up to [`LEAF_MAX`] boxes is
//! a leaf, a larger one a child node. Each node is written once, in
//! obvhs's [`CwBvhNode`] layout, so obvhs's traversal walks it unchanged.
//!
//! The tree only decides which boxes a ray is tested against: its shape
//! changes the cost of a ray, never its answer.

use glam::{Vec3, Vec3A};
use obvhs::aabb::Aabb;
use obvhs::cwbvh::node::CwBvhNode;
use obvhs::cwbvh::CwBvh;

/// Most boxes in one leaf (the CWBVH's own limit is 3). A box here is an
/// instance, whose test (the ray into object space, the prototype's tree,
/// the shape) costs many node tests: leaves of three rendered a view over
/// a field of instances 60 % slower than leaves of one, for trees about a
/// quarter smaller (docs/benchmarks.md).
const LEAF_MAX: usize = 1;

/// Slots of a node.
const WIDTH: usize = 8;

/// A CWBVH over `boxes`, whose Morton codes are `keys` (sorted
/// ascending); a leaf's primitive index is the box's position in `boxes`.
pub(crate) fn build(boxes: &[Aabb], keys: &[u32]) -> CwBvh {
    debug_assert_eq!(boxes.len(), keys.len());
    debug_assert!(keys.is_sorted());
    let n = boxes.len();
    if n == 0 {
        return CwBvh::default();
    }
    let mut writer = Writer {
        boxes,
        keys,
        // About a node per seven boxes for a full tree of single leaves.
        nodes: Vec::with_capacity(n / 6 + 1),
        primitive_indices: Vec::with_capacity(n),
    };
    writer.nodes.push(CwBvhNode::default());
    let total = writer.node(0, 0, n);
    CwBvh {
        nodes: writer.nodes,
        primitive_indices: writer.primitive_indices,
        total_aabb: total,
        exact_node_aabbs: None,
        uses_spatial_splits: false,
    }
}

fn union(boxes: &[Aabb]) -> Aabb {
    boxes.iter().fold(Aabb::empty(), |a, b| a.union(b))
}

struct Writer<'a> {
    boxes: &'a [Aabb],
    keys: &'a [u32],
    nodes: Vec<CwBvhNode>,
    primitive_indices: Vec<u32>,
}

/// A run of boxes `[lo, hi)`.
#[derive(Clone, Copy)]
struct Part {
    lo: usize,
    hi: usize,
}

impl Part {
    fn len(&self) -> usize {
        self.hi - self.lo
    }
}

impl Writer<'_> {
    /// Where `[lo, hi)` (two boxes or more) is cut: at the first code with
    /// the highest bit in which the run's codes differ, or in the middle
    /// where they are all equal.
    fn split(&self, lo: usize, hi: usize) -> usize {
        let (first, last) = (self.keys[lo], self.keys[hi - 1]);
        if first == last {
            return lo + (hi - lo) / 2;
        }
        let bit = 1u32 << (31 - (first ^ last).leading_zeros());
        // Sorted codes sharing every bit above `bit`: clear ones, then set.
        lo + self.keys[lo..hi].partition_point(|&k| k & bit == 0)
    }

    /// `[lo, hi)` cut, widest part first, into up to eight parts: while a
    /// part is too large for one node of leaves, and then, if the whole
    /// run fits in this node as leaves, until every part is a leaf. (Cutting
    /// further would make child nodes of a few boxes each: a run of 30
    /// becomes two nodes of leaves, not eight nodes of four boxes.)
    fn parts(&self, lo: usize, hi: usize) -> ([Part; WIDTH], usize) {
        let mut parts = [Part { lo, hi }; WIDTH];
        if LEAF_MAX == 1 && hi - lo <= WIDTH {
            // A leaf per box: no cut to search for.
            for (k, part) in parts[..hi - lo].iter_mut().enumerate() {
                *part = Part {
                    lo: lo + k,
                    hi: lo + k + 1,
                };
            }
            return (parts, hi - lo);
        }
        let mut count = 1;
        let limit = if hi - lo <= WIDTH * LEAF_MAX {
            LEAF_MAX
        } else {
            WIDTH * LEAF_MAX
        };
        while count < WIDTH {
            let mut widest = 0;
            for i in 1..count {
                if parts[i].len() > parts[widest].len() {
                    widest = i;
                }
            }
            let p = parts[widest];
            if p.len() <= limit {
                break;
            }
            let mid = self.split(p.lo, p.hi);
            parts[widest] = Part { lo: p.lo, hi: mid };
            parts[count] = Part { lo: mid, hi: p.hi };
            count += 1;
        }
        (parts, count)
    }

    /// Writes node `index` over `[lo, hi)` and the nodes below it, and
    /// returns its box. Boxes are formed bottom-up, each box read once.
    fn node(&mut self, index: usize, lo: usize, hi: usize) -> Aabb {
        let (parts, count) = self.parts(lo, hi);
        let parts = &parts[..count];
        // The node's leaves' primitives sit together (in part order; each
        // leaf names its offset), its child nodes too (in slot order,
        // sorted below: the traversal finds one by counting the inner
        // slots before it).
        let prim_base = self.primitive_indices.len();
        let child_base = self.nodes.len();
        let mut bounds = [Aabb::empty(); WIDTH];
        let mut offset = [0u8; WIDTH];
        let mut inner = 0;
        for (k, part) in parts.iter().enumerate() {
            if part.len() <= LEAF_MAX {
                offset[k] = (self.primitive_indices.len() - prim_base) as u8;
                self.primitive_indices
                    .extend((part.lo..part.hi).map(|i| i as u32));
                bounds[k] = union(&self.boxes[part.lo..part.hi]);
            } else {
                inner += 1;
            }
        }
        self.nodes.resize(child_base + inner, CwBvhNode::default());
        let mut child = [usize::MAX; WIDTH];
        let mut next = child_base;
        for (k, part) in parts.iter().enumerate() {
            if part.len() > LEAF_MAX {
                child[k] = next;
                bounds[k] = self.node(next, part.lo, part.hi);
                next += 1;
            }
        }
        let node_bounds = bounds[..count]
            .iter()
            .fold(Aabb::empty(), |a, b| a.union(b));
        let slots = assign_slots(&node_bounds, &bounds[..count]);

        let mut node = CwBvhNode {
            p: Vec3::from(node_bounds.min),
            child_base_idx: child_base as u32,
            primitive_base_idx: prim_base as u32,
            ..CwBvhNode::default()
        };
        let (e, scale) = quantisation(&node_bounds);
        node.e = e;
        let mut placed = [CwBvhNode::default(); WIDTH];
        let mut placed_count = 0;
        for (slot, k) in slots.iter().enumerate() {
            let Some(k) = *k else { continue };
            let b = &bounds[k];
            let lo = ((b.min - node_bounds.min) * scale)
                .to_array()
                .map(plane_below);
            let hi = ((b.max - node_bounds.min) * scale)
                .to_array()
                .map(plane_above);
            node.child_min_x[slot] = lo[0];
            node.child_min_y[slot] = lo[1];
            node.child_min_z[slot] = lo[2];
            node.child_max_x[slot] = hi[0];
            node.child_max_y[slot] = hi[1];
            node.child_max_z[slot] = hi[2];
            let len = parts[k].len();
            if len <= LEAF_MAX {
                // The offset in the low 5 bits, the count in unary above.
                node.child_meta[slot] = offset[k] | (((1u8 << len) - 1) << 5);
            } else {
                node.imask |= 1 << slot;
                node.child_meta[slot] = 0b0010_0000 | (24 + slot as u8);
                placed[placed_count] = self.nodes[child[k]];
                placed_count += 1;
            }
        }
        // A child node's own children are addressed absolutely, so moving
        // it within the block changes nothing below it.
        self.nodes[child_base..child_base + inner].copy_from_slice(&placed[..inner]);
        self.nodes[index] = node;
        node_bounds
    }
}

/// `floor(q)` clamped to the 8-bit planes (`q >= 0` but for rounding;
/// `as` truncates toward zero and saturates).
#[inline]
fn plane_below(q: f32) -> u8 {
    q.max(0.0) as u8
}

/// `ceil(q)` clamped to the 8-bit planes.
#[inline]
fn plane_above(q: f32) -> u8 {
    let t = q.clamp(0.0, 255.0) as u8;
    t + u8::from((t as f32) < q && t < 255)
}

/// The per-axis power-of-two step `e` of a node's 8-bit child planes (as
/// its biased exponent, obvhs's encoding) and `1 / e`: the smallest step
/// with `255 e` covering the node's extent.
fn quantisation(bounds: &Aabb) -> ([u8; 3], Vec3A) {
    let extent = bounds.max - bounds.min;
    let mut e = [0u8; 3];
    let mut scale = Vec3A::ZERO;
    for axis in 0..3 {
        let x = extent[axis].max(1e-20);
        // The power of two at or below x / 255, doubled until it covers.
        let mut step = f32::from_bits((x / 255.0).to_bits() & 0x7f80_0000);
        while step * 255.0 < x {
            step *= 2.0;
        }
        e[axis] = (step.to_bits() >> 23) as u8;
        scale[axis] = 1.0 / step;
    }
    (e, scale)
}

/// The parts placed in the node's eight slots so that a ray visits them
/// roughly front to back: the traversal takes slot `s ^ octant` first for
/// a ray of `octant`, so slot `s` should hold the part lying furthest
/// against direction `s` (bit 2, 1, 0 set: negative x, y, z). Each part in
/// turn takes its preferred free slot, the one of smallest `d_s . v` for
/// its offset `v` from the node's centre.
fn assign_slots(node: &Aabb, parts: &[Aabb]) -> [Option<usize>; WIDTH] {
    let centre = node.center();
    let mut slots = [None; WIDTH];
    for (k, part) in parts.iter().enumerate() {
        let v = part.center() - centre;
        // d_s . v for each s, and the slot of the smallest: bit set where
        // v is positive.
        let cost = |s: usize| {
            (if s & 4 != 0 { -v.x } else { v.x })
                + (if s & 2 != 0 { -v.y } else { v.y })
                + (if s & 1 != 0 { -v.z } else { v.z })
        };
        let preferred =
            (usize::from(v.x > 0.0) << 2) | (usize::from(v.y > 0.0) << 1) | usize::from(v.z > 0.0);
        let mut best = preferred;
        if slots[preferred].is_some() {
            best = usize::MAX;
            for s in (0..WIDTH).filter(|&s| slots[s].is_none()) {
                if best == usize::MAX || cost(s) < cost(best) {
                    best = s;
                }
            }
        }
        slots[best] = Some(k);
    }
    slots
}

#[cfg(test)]
mod tests {
    use super::*;
    use obvhs::ray::{Ray, RayHit};

    /// Boxes on a jittered grid, in the order of their Morton codes.
    fn grid(n: usize) -> (Vec<Aabb>, Vec<u32>) {
        let side = (n as f64).sqrt().ceil() as usize;
        let mut keyed: Vec<(u32, Aabb)> = (0..n)
            .map(|i| {
                let (x, z) = ((i % side) as f32, (i / side) as f32);
                let j = ((i * 7919) % 13) as f32 * 0.03;
                let c = Vec3A::new(x + j, 0.1 * j, z - j);
                let key = morton2((x as u32) & 0x3ff, (z as u32) & 0x3ff);
                (key, Aabb::new(c - 0.4, c + 0.4))
            })
            .collect();
        keyed.sort_by_key(|k| k.0);
        (
            keyed.iter().map(|k| k.1).collect(),
            keyed.iter().map(|k| k.0).collect(),
        )
    }

    fn morton2(x: u32, z: u32) -> u32 {
        (0..10).fold(0, |m, b| {
            m | ((x >> b & 1) << (3 * b)) | ((z >> b & 1) << (3 * b + 2))
        })
    }

    /// Every box appears in exactly one leaf, and every ray finds, among
    /// the boxes it reaches, exactly those a brute-force test finds.
    #[test]
    fn the_tree_holds_each_box_once_and_finds_what_brute_force_finds() {
        for n in [1, 2, 3, 4, 9, 24, 25, 100, 1000, 5000] {
            let (boxes, keys) = grid(n);
            let bvh = build(&boxes, &keys);
            let mut seen = bvh.primitive_indices.clone();
            seen.sort_unstable();
            assert_eq!(seen, (0..n as u32).collect::<Vec<_>>(), "n {n}");
            let side = (n as f32).sqrt();
            for r in 0..200 {
                let a = r as f32 * 0.37;
                let origin = Vec3A::new(side * 0.5 + 3.0 * a.cos(), 2.0, side * 0.5 - a.sin());
                let dir = Vec3A::new(a.sin() * 2.0, -1.0, a.cos() * 1.5 + 0.1).normalize();
                let ray = Ray::new(origin, dir, 0.0, f32::INFINITY);
                let mut found = Vec::new();
                bvh.ray_traverse(ray, &mut RayHit::none(), |_, k| {
                    found.push(bvh.primitive_indices[k]);
                    f32::INFINITY
                });
                found.sort_unstable();
                let expect: Vec<u32> = (0..n as u32)
                    .filter(|&i| boxes[i as usize].intersect_ray(&ray) < f32::INFINITY)
                    .collect();
                // The quantised boxes only grow: every true box is reached.
                for i in &expect {
                    assert!(found.binary_search(i).is_ok(), "n {n} ray {r}: missed {i}");
                }
            }
        }
    }

    #[test]
    fn a_run_is_cut_at_its_highest_differing_bit() {
        let keys = [0b0001, 0b0011, 0b0100, 0b0110, 0b0111];
        let boxes = vec![Aabb::new(Vec3A::ZERO, Vec3A::ONE); keys.len()];
        let w = Writer {
            boxes: &boxes,
            keys: &keys,
            nodes: Vec::new(),
            primitive_indices: Vec::new(),
        };
        assert_eq!(w.split(0, 5), 2);
        assert_eq!(w.split(2, 5), 3);
        assert_eq!(w.split(0, 2), 1);
        let same = [5, 5, 5, 5];
        let w = Writer { keys: &same, ..w };
        assert_eq!(w.split(0, 4), 2);
    }
}
