//! The BVH backend's top level: a CWBVH over the instances' world boxes.
//!
//! Built in one piece, obvhs's builder (PLOC, then a BVH2 converted to a
//! CWBVH) holds many times the final tree while it works, and is slow for
//! millions of boxes (measured in docs/benchmarks.md). Large instance sets
//! are therefore built as clusters: the instances are put in Morton order
//! of their placed centres, each run of [`CLUSTER`] consecutive ones gets
//! its own CWBVH written directly from that order ([`lbvh`], in parallel,
//! each instance's box computed once, there), and an obvhs CWBVH spans
//! the clusters. The peak is then the Morton sort (16 bytes per instance
//! while it runs) and the finished trees. A ray pays one more level of
//! traversal, which is why small sets stay in one piece.
//!
//! Either way the tree only chooses which instances a ray is tested
//! against; the hit is decided by the shared closest-hit rule, so the split
//! cannot change an image.

use std::time::Duration;

use glam::Vec3A;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::{Ray as BvhRay, RayHit};
use obvhs::{Boundable, BvhBuildParams};
use rayon::prelude::*;

use crate::accel::lbvh;
use crate::math::{Aabb, DVec3};
use crate::world::World;

/// Instances per cluster.
const CLUSTER: usize = 1 << 14;

/// How many instances ahead of the one whose box is being computed the
/// next record is prefetched.
const PREFETCH_AHEAD: usize = 16;

/// From this many instances on, the top level is built as clusters.
pub(crate) const CLUSTERED_FROM: usize = 1 << 18;

pub(crate) struct Leaf {
    pub aabb: obvhs::aabb::Aabb,
}

impl Boundable for Leaf {
    fn aabb(&self) -> obvhs::aabb::Aabb {
        self.aabb
    }
}

pub(crate) fn to_bvh_aabb(b: &Aabb) -> obvhs::aabb::Aabb {
    let (lo, hi) = b.to_bvh_f32();
    obvhs::aabb::Aabb::new(Vec3A::from(lo), Vec3A::from(hi))
}

/// A CWBVH over `leaves`, its vectors trimmed: obvhs reserves a node per
/// primitive, about five times what the tree uses.
pub(crate) fn build_cwbvh(leaves: &[Leaf]) -> CwBvh {
    let mut time = Duration::ZERO;
    let mut bvh =
        obvhs::cwbvh::builder::build_cwbvh(leaves, BvhBuildParams::medium_build(), &mut time);
    bvh.nodes.shrink_to_fit();
    bvh.primitive_indices.shrink_to_fit();
    bvh
}

struct Cluster {
    bvh: CwBvh,
    /// Where its instances start in [`Tlas::order`].
    first: usize,
}

pub(crate) struct Tlas {
    top: CwBvh,
    /// Empty when the top's leaves are the instances themselves.
    clusters: Vec<Cluster>,
    /// Instances in Morton order (clustered only).
    order: Vec<u32>,
}

impl Tlas {
    /// `None` for a world without instances.
    pub fn build(world: &World) -> Option<Self> {
        let n = world.instances.len();
        if n == 0 {
            return None;
        }
        let proto = world.prototype_bounds();
        let world_box = |i: usize| world.instances.world_box(i, &proto);
        if n < CLUSTERED_FROM {
            let leaves: Vec<Leaf> = (0..n)
                .map(|i| Leaf {
                    aabb: to_bvh_aabb(&world_box(i)),
                })
                .collect();
            return Some(Self {
                top: build_cwbvh(&leaves),
                clusters: Vec::new(),
                order: Vec::new(),
            });
        }
        let keyed = morton_order(world, &proto);
        let clusters: Vec<Cluster> = keyed
            .par_chunks(CLUSTER)
            .enumerate()
            .map(|(c, chunk)| {
                // Each instance's box is computed here, once.
                let boxes: Vec<obvhs::aabb::Aabb> = chunk
                    .iter()
                    .enumerate()
                    .map(|(k, &(_, i))| {
                        // The records are visited in Morton order, far
                        // apart in memory: ask for one a few boxes ahead.
                        if let Some(&(_, ahead)) = chunk.get(k + PREFETCH_AHEAD) {
                            world.instances.prefetch(ahead as usize);
                        }
                        let s = world.instances.slot(i as usize);
                        to_bvh_aabb(
                            &proto[s.prototype() as usize].transformed_by_extent(&s.matrix()),
                        )
                    })
                    .collect();
                let keys: Vec<u32> = chunk.iter().map(|&(k, _)| k).collect();
                Cluster {
                    bvh: lbvh::build(&boxes, &keys),
                    first: c * CLUSTER,
                }
            })
            .collect();
        let top_leaves: Vec<Leaf> = clusters
            .iter()
            .map(|c| Leaf {
                aabb: c.bvh.total_aabb,
            })
            .collect();
        Some(Self {
            top: build_cwbvh(&top_leaves),
            clusters,
            order: keyed.into_iter().map(|(_, i)| i).collect(),
        })
    }

    /// Bytes of the trees and the Morton order.
    pub fn bytes(&self) -> usize {
        use crate::accel::tree::Tree;
        self.top.bytes()
            + self.clusters.iter().map(|c| c.bvh.bytes()).sum::<usize>()
            + std::mem::size_of_val(self.order.as_slice())
    }

    /// How many clusters there are (none when not clustered).
    #[cfg(feature = "embree")]
    pub fn cluster_count(&self) -> usize {
        self.clusters.len()
    }

    /// The box of cluster `c`'s instances (the union of their padded f32
    /// boxes).
    #[cfg(feature = "embree")]
    pub fn cluster_bounds(&self, c: usize) -> obvhs::aabb::Aabb {
        self.clusters[c].bvh.total_aabb
    }

    /// Calls `visit(instance)` for every instance whose box the ray reaches
    /// before the current cull bound; `visit` returns the new bound in the
    /// ray's t (infinity when it found nothing).
    #[inline]
    pub fn traverse(&self, ray: BvhRay, mut visit: impl FnMut(u32) -> f32) {
        let mut hit = RayHit::none();
        if self.clusters.is_empty() {
            self.top
                .ray_traverse(ray, &mut hit, |_, id| visit(self.top.primitive_indices[id]));
            return;
        }
        self.top.ray_traverse(ray, &mut hit, |current, id| {
            self.traverse_cluster(
                self.top.primitive_indices[id] as usize,
                *current,
                &mut visit,
            )
        });
    }

    /// [`Tlas::traverse`] within cluster `c` only; returns the smallest
    /// bound `visit` returned.
    #[inline]
    pub fn traverse_cluster(
        &self,
        c: usize,
        ray: BvhRay,
        mut visit: impl FnMut(u32) -> f32,
    ) -> f32 {
        let c = &self.clusters[c];
        let mut inner = RayHit::none();
        let mut best = f32::INFINITY;
        c.bvh.ray_traverse(ray, &mut inner, |_, k| {
            let t = visit(self.order[c.first + c.bvh.primitive_indices[k] as usize]);
            best = best.min(t);
            t
        });
        best
    }

    /// Whether `blocked(instance)` holds for an instance whose box the ray
    /// reaches; stops at the first.
    #[inline]
    pub fn any(&self, ray: BvhRay, mut blocked: impl FnMut(u32) -> bool) -> bool {
        if self.clusters.is_empty() {
            let stop = |b: bool| if b { 0.0 } else { f32::INFINITY };
            return !self
                .top
                .ray_traverse_miss(ray, |_, id| stop(blocked(self.top.primitive_indices[id])));
        }
        !self.top.ray_traverse_miss(ray, |current, id| {
            let c = self.top.primitive_indices[id] as usize;
            if self.any_in_cluster(c, *current, &mut blocked) {
                0.0
            } else {
                f32::INFINITY
            }
        })
    }

    /// [`Tlas::any`] within cluster `c` only.
    #[inline]
    pub fn any_in_cluster(
        &self,
        c: usize,
        ray: BvhRay,
        mut blocked: impl FnMut(u32) -> bool,
    ) -> bool {
        let c = &self.clusters[c];
        !c.bvh.ray_traverse_miss(ray, |_, k| {
            if blocked(self.order[c.first + c.bvh.primitive_indices[k] as usize]) {
                0.0
            } else {
                f32::INFINITY
            }
        })
    }
}

/// The instances with the Morton codes of their placed centres (the
/// prototype box's centre through the placement), sorted by code, ties by
/// index, so the order is a function of the scene alone. The centre stands
/// in for the centre of the world box, which is computed later, once per
/// instance, when its cluster is built.
fn morton_order(world: &World, proto: &[Aabb]) -> Vec<(u32, u32)> {
    let centres: Vec<DVec3> = proto
        .iter()
        .map(|b| {
            if b.is_empty() {
                DVec3::ZERO
            } else {
                0.5 * (b.min + b.max)
            }
        })
        .collect();
    let centre = |i: usize| {
        let s = world.instances.slot(i);
        s.matrix().transform_point3(centres[s.prototype() as usize])
    };
    let n = world.instances.len();
    let (lo, hi) = (0..n)
        .into_par_iter()
        .map(|i| {
            let c = centre(i);
            (c, c)
        })
        .reduce(
            || (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |a, b| (a.0.min(b.0), a.1.max(b.1)),
        );
    // One scale for all three axes: the cells are cubes, so a code bit
    // halves space along an axis only where the field extends along it.
    // (A scale per axis would spend as many bits on the height jitter of a
    // flat field as on its width, and the cuts along it would give the
    // trees wide, overlapping boxes.)
    let scale = 1023.0 / (hi - lo).max_element().max(f64::MIN_POSITIVE);
    let keyed: Vec<(u32, u32)> = (0..n)
        .into_par_iter()
        .map(|i| {
            let q = ((centre(i) - lo) * scale).clamp(DVec3::ZERO, DVec3::splat(1023.0));
            (morton3(q.x as u32, q.y as u32, q.z as u32), i as u32)
        })
        .collect();
    sort_by_code(keyed)
}

/// `keyed` (in index order) sorted by its 30-bit codes, stably, so ties
/// stay in index order: a least-significant-digit radix sort, three passes
/// of 10 bits, a few times cheaper than a comparison sort of the pairs.
fn sort_by_code(mut keyed: Vec<(u32, u32)>) -> Vec<(u32, u32)> {
    const BITS: u32 = 10;
    const BUCKETS: usize = 1 << BITS;
    let mut counts = vec![[0usize; BUCKETS]; 3];
    for &(k, _) in &keyed {
        debug_assert!(k < 1 << (3 * BITS));
        for (pass, c) in counts.iter_mut().enumerate() {
            c[(k >> (BITS * pass as u32)) as usize & (BUCKETS - 1)] += 1;
        }
    }
    let mut other = vec![(0u32, 0u32); keyed.len()];
    for (pass, c) in counts.iter().enumerate() {
        let shift = BITS * pass as u32;
        let mut start = [0usize; BUCKETS];
        let mut sum = 0;
        for (s, &n) in start.iter_mut().zip(c) {
            *s = sum;
            sum += n;
        }
        for &pair in &keyed {
            let b = (pair.0 >> shift) as usize & (BUCKETS - 1);
            other[start[b]] = pair;
            start[b] += 1;
        }
        std::mem::swap(&mut keyed, &mut other);
    }
    keyed
}

/// Interleaves three 10-bit coordinates into a 30-bit Morton code.
fn morton3(x: u32, y: u32, z: u32) -> u32 {
    fn spread(mut v: u32) -> u32 {
        v &= 0x3ff;
        v = (v | (v << 16)) & 0x0300_00ff;
        v = (v | (v << 8)) & 0x0300_f00f;
        v = (v | (v << 4)) & 0x030c_30c3;
        (v | (v << 2)) & 0x0924_9249
    }
    spread(x) | (spread(y) << 1) | (spread(z) << 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_radix_sort_orders_by_code_then_index() {
        let mut state = 12345u64;
        let keyed: Vec<(u32, u32)> = (0..5000)
            .map(|i| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                // Few distinct codes, spread over all three digits.
                let k = ((state >> 40) as u32 % 97) * 11_010_101 % (1 << 30);
                (k, i)
            })
            .collect();
        let mut expect = keyed.clone();
        expect.sort_unstable();
        assert_eq!(sort_by_code(keyed), expect);
    }
}
