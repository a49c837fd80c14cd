//! The component BVH: a binary BVH over the components' support boxes,
//! which finds the components whose support a ray may cross (and those
//! whose support may hold a point) in `O(log n)` instead of `O(n)`.
//!
//! Built by the surface area heuristic (a sweep over the centroids sorted
//! on each axis; a support test costs about two box tests), with leaves of
//! up to [`MAX_LEAF`] components. An inner node holds the boxes of its two
//! children, so a ray tests both where it stands and descends only into
//! those it meets: no box is pushed to be rejected later. The ray-box test
//! is a prefilter (the support intervals decide), so it is widened once
//! at the end, by more than the per-axis widening of [`Aabb::ray_range`]:
//! it accepts every box that accepts.

use crate::blob::lanes::F2;
use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};

const MAX_LEAF: usize = 4;
/// Depth from which the build splits at the median, so that the traversal
/// stack has a fixed bound: the median adds at most 32 more levels.
const SAH_DEPTH: usize = 24;
const STACK: usize = SAH_DEPTH + 34;
/// Cost of a support test in box tests (the heuristic's leaf cost).
const SUPPORT_COST: f64 = 2.0;

/// A child: a leaf (`count > 0`: components `first..first + count` of
/// `order`) or the inner node `first`.
#[derive(Clone, Copy, Debug)]
struct Child {
    bounds: Aabb,
    first: u32,
    count: u32,
}

/// An inner node: its two children, their boxes stored axis by axis so
/// that both are tested in the same instructions.
#[derive(Clone, Copy, Debug)]
struct Node {
    min: [[f64; 2]; 3],
    max: [[f64; 2]; 3],
    first: [u32; 2],
    count: [u32; 2],
}

impl Node {
    fn new(kids: [Child; 2]) -> Node {
        let axis = |b: fn(&Aabb) -> DVec3| {
            let (p, q) = (b(&kids[0].bounds), b(&kids[1].bounds));
            [[p.x, q.x], [p.y, q.y], [p.z, q.z]]
        };
        Node {
            min: axis(|b| b.min),
            max: axis(|b| b.max),
            first: kids.map(|k| k.first),
            count: kids.map(|k| k.count),
        }
    }

    fn bounds(&self, k: usize) -> Aabb {
        let v = |a: &[[f64; 2]; 3]| DVec3::new(a[0][k], a[1][k], a[2][k]);
        Aabb::new(v(&self.min), v(&self.max))
    }
}

/// The tree: node 0 is the top (a blob of one component has a top whose
/// second child is a box no ray or point meets), none for no components.
#[derive(Clone, Debug, Default)]
pub struct ComponentBvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

fn half_area(b: &Aabb) -> f64 {
    let d = b.diagonal().max(DVec3::ZERO);
    d.x * d.y + d.y * d.z + d.z * d.x
}

impl ComponentBvh {
    pub fn build(boxes: &[Aabb]) -> Self {
        let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
        let mut nodes = Vec::with_capacity(boxes.len() / 2 + 1);
        if boxes.len() == 1 {
            let leaf = |bounds| Child {
                bounds,
                first: 0,
                count: 1,
            };
            let never = Aabb {
                min: DVec3::INFINITY,
                max: DVec3::INFINITY,
            };
            nodes.push(Node::new([leaf(boxes[0]), leaf(never)]));
        } else if boxes.len() > 1 {
            Self::split(boxes, &mut order, 0, 0, &mut nodes);
        }
        ComponentBvh { nodes, order }
    }

    /// The subtree over `order` (at offset `at` of the whole order), at
    /// depth `depth`.
    fn split(
        boxes: &[Aabb],
        order: &mut [u32],
        at: usize,
        depth: usize,
        nodes: &mut Vec<Node>,
    ) -> Child {
        let n = order.len();
        let bounds = order
            .iter()
            .fold(Aabb::EMPTY, |b, &i| b.union(boxes[i as usize]));
        let leaf = Child {
            bounds,
            first: at as u32,
            count: n as u32,
        };
        let center = |i: u32, axis: usize| boxes[i as usize].center()[axis];
        let mid = if depth >= SAH_DEPTH {
            if n <= MAX_LEAF {
                return leaf;
            }
            let cb = order.iter().fold(Aabb::EMPTY, |b, &i| {
                b.with_point(boxes[i as usize].center())
            });
            let axis = cb.diagonal().max_position();
            order.select_nth_unstable_by(n / 2, |&a, &b| {
                center(a, axis).total_cmp(&center(b, axis))
            });
            n / 2
        } else {
            // Cost of each split `k` (the first `k` on one side) on each
            // axis, in box tests per ray that reaches this node.
            let area = half_area(&bounds);
            let mut best = (f64::INFINITY, 0, 0);
            let mut right = vec![0.0; n];
            for axis in 0..3 {
                order.sort_unstable_by(|&a, &b| center(a, axis).total_cmp(&center(b, axis)));
                let mut acc = Aabb::EMPTY;
                for k in (1..n).rev() {
                    acc = acc.union(boxes[order[k] as usize]);
                    right[k] = half_area(&acc) * (n - k) as f64;
                }
                let mut acc = Aabb::EMPTY;
                for k in 1..n {
                    acc = acc.union(boxes[order[k - 1] as usize]);
                    let cost = 2.0 + SUPPORT_COST * (half_area(&acc) * k as f64 + right[k]) / area;
                    if cost < best.0 {
                        best = (cost, axis, k);
                    }
                }
            }
            // (The top is always split: node 0.)
            let leaf_cost = SUPPORT_COST * n as f64;
            if n <= MAX_LEAF && depth > 0 && (leaf_cost <= best.0 || !best.0.is_finite()) {
                return leaf;
            }
            let (cost, axis, k) = best;
            if !cost.is_finite() {
                // Degenerate boxes: fall back to the median of the first axis.
                order.sort_unstable_by(|&a, &b| center(a, 0).total_cmp(&center(b, 0)));
                n / 2
            } else {
                if axis != 2 {
                    order.sort_unstable_by(|&a, &b| center(a, axis).total_cmp(&center(b, axis)));
                }
                k
            }
        };
        let me = nodes.len();
        nodes.push(Node::new([leaf; 2]));
        let (lo, hi) = order.split_at_mut(mid);
        let a = Self::split(boxes, lo, at, depth + 1, nodes);
        let b = Self::split(boxes, hi, at + mid, depth + 1, nodes);
        nodes[me] = Node::new([a, b]);
        Child {
            bounds,
            first: me as u32,
            count: 0,
        }
    }

    /// Calls `f` with the components of every leaf reached through boxes
    /// that `hit2` accepts (it tests both children of a node).
    #[inline]
    fn traverse(&self, hit2: impl Fn(&Node) -> [bool; 2], mut f: impl FnMut(&[u32])) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = [std::mem::MaybeUninit::<u32>::uninit(); STACK];
        let mut top = 0;
        let mut node = 0;
        loop {
            let n = &self.nodes[node as usize];
            let mut next = None;
            let mut leaves = [(0, 0); 2];
            let mut found = 0;
            for (k, h) in hit2(n).into_iter().enumerate() {
                if !h {
                    continue;
                }
                if n.count[k] > 0 {
                    leaves[found] = (n.first[k] as usize, n.count[k] as usize);
                    found += 1;
                } else if let Some(other) = next.replace(n.first[k]) {
                    stack[top].write(other);
                    top += 1;
                }
            }
            // One call site for `f`, so that it inlines.
            for &(first, count) in &leaves[..found] {
                f(&self.order[first..first + count]);
            }
            node = match next {
                Some(n) => n,
                None if top > 0 => {
                    top -= 1;
                    // SAFETY: entries below `top` were written.
                    unsafe { stack[top].assume_init() }
                }
                None => return,
            };
        }
    }

    /// Calls `f` for every component whose box the ray may meet in
    /// `[t0, t1]`.
    pub fn visit(&self, ray: &Ray, t0: f64, t1: f64, mut f: impl FnMut(u32)) {
        self.visit_leaves(ray, t0, t1, |leaf| leaf.iter().for_each(|&i| f(i)));
    }

    /// [`ComponentBvh::visit`] a leaf at a time (at most [`MAX_LEAF`]
    /// components).
    #[inline]
    pub fn visit_leaves(&self, ray: &Ray, t0: f64, t1: f64, f: impl FnMut(&[u32])) {
        let inv = DVec3::ONE / ray.dir;
        let widen = 4.0 * gamma(3);
        if !inv.is_finite() {
            // A direction along a coordinate plane: a NaN (0 * inf, the
            // origin on a slab of a parallel ray) keeps the bound it would
            // replace.
            let (o, inv) = (ray.origin.to_array(), inv.to_array());
            let hit = |b: &Aabb| {
                let (bmin, bmax) = (b.min.to_array(), b.max.to_array());
                let (mut lo, mut hi) = (t0, t1);
                for axis in 0..3 {
                    let ta = (bmin[axis] - o[axis]) * inv[axis];
                    let tb = (bmax[axis] - o[axis]) * inv[axis];
                    let (tn, tf) = if ta > tb { (tb, ta) } else { (ta, tb) };
                    lo = if tn > lo { tn } else { lo };
                    hi = if tf < hi { tf } else { hi };
                }
                lo - widen * lo.abs() <= hi + widen * hi.abs()
            };
            return self.traverse(|n| [0, 1].map(|k| hit(&n.bounds(k))), f);
        }
        // Finite slabs, no NaN: both children in the lanes of `F2`.
        let (o, inv) = (
            ray.origin.to_array().map(F2::splat),
            inv.to_array().map(F2::splat),
        );
        let slabs = |n: &Node| {
            let (mut lo, mut hi) = (F2::splat(t0), F2::splat(t1));
            for axis in 0..3 {
                let ta = F2::new(n.min[axis]).sub_mul(o[axis], inv[axis]);
                let tb = F2::new(n.max[axis]).sub_mul(o[axis], inv[axis]);
                lo = lo.max(ta.min(tb));
                hi = hi.min(ta.max(tb));
            }
            F2::widened_le(lo, hi, widen)
        };
        self.traverse(slabs, f);
    }

    /// Components whose box contains `p`.
    pub fn visit_point(&self, p: DVec3, mut f: impl FnMut(u32)) {
        self.traverse(
            |n| [0, 1].map(|k| n.bounds(k).contains(p)),
            |leaf| leaf.iter().for_each(|&i| f(i)),
        );
    }

    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>() + self.order.len() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every box a ray meets (by `Aabb::ray_range`) and every box holding a
    /// point is visited, on random boxes of many sizes.
    #[test]
    fn visits_every_box_met() {
        let mut rng = crate::bench::suites::Rng::new(3);
        for n in [1, 2, 5, 17, 300] {
            let boxes: Vec<Aabb> = (0..n)
                .map(|_| {
                    let c = DVec3::new(
                        rng.range(-5.0, 5.0),
                        rng.range(-5.0, 5.0),
                        rng.range(-5.0, 5.0),
                    );
                    let h = DVec3::new(
                        rng.range(0.0, 1.0),
                        rng.range(0.0, 1.0),
                        rng.range(0.0, 1.0),
                    );
                    Aabb::new(c - h, c + h)
                })
                .collect();
            let bvh = ComponentBvh::build(&boxes);
            for _ in 0..200 {
                let o = DVec3::new(
                    rng.range(-8.0, 8.0),
                    rng.range(-8.0, 8.0),
                    rng.range(-8.0, 8.0),
                );
                let mut d = DVec3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                );
                if rng.range(0.0, 1.0) < 0.2 {
                    d.y = 0.0;
                }
                let ray = Ray::new(o, d);
                let mut seen = vec![false; n];
                bvh.visit(&ray, 0.0, f64::INFINITY, |i| seen[i as usize] = true);
                for (i, b) in boxes.iter().enumerate() {
                    if b.ray_range(&ray, 0.0, f64::INFINITY).is_some() {
                        assert!(seen[i], "n = {n}: box {i} missed");
                    }
                }
                let mut held = vec![false; n];
                bvh.visit_point(o, |i| held[i as usize] = true);
                for (i, b) in boxes.iter().enumerate() {
                    assert!(held[i] || !b.contains(o), "n = {n}: box {i}");
                }
            }
        }
    }
}
