//! The BVH backend's top level: a CWBVH over the instances' world boxes.
//!
//! Built in one piece, obvhs's builder (PLOC, then a BVH2 converted to a
//! CWBVH) holds many times the final tree while it works (measured in
//! docs/benchmarks.md). Large instance sets are therefore built as clusters:
//! the instances are put in Morton order of their box centres, each run of
//! [`CLUSTER`] consecutive ones gets its own small CWBVH (built in
//! parallel, each builder's scratch freed before the next is needed), and
//! a top CWBVH spans the clusters. The peak is then the Morton sort (8
//! bytes per instance) and the finished trees. A ray pays one more level of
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

use crate::math::{Aabb, DVec3};
use crate::world::World;

/// Instances per cluster.
const CLUSTER: usize = 1 << 14;

/// From this many instances on, the top level is built as clusters.
const CLUSTERED_FROM: usize = 1 << 18;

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
        let order = morton_order(n, &world_box);
        let clusters: Vec<(Cluster, Aabb)> = order
            .par_chunks(CLUSTER)
            .enumerate()
            .map(|(c, chunk)| {
                let boxes: Vec<Aabb> = chunk.iter().map(|&i| world_box(i as usize)).collect();
                let leaves: Vec<Leaf> = boxes
                    .iter()
                    .map(|b| Leaf {
                        aabb: to_bvh_aabb(b),
                    })
                    .collect();
                let bounds = boxes.iter().fold(Aabb::EMPTY, |a, b| a.union(*b));
                (
                    Cluster {
                        bvh: build_cwbvh(&leaves),
                        first: c * CLUSTER,
                    },
                    bounds,
                )
            })
            .collect();
        let top_leaves: Vec<Leaf> = clusters
            .iter()
            .map(|(_, b)| Leaf {
                aabb: to_bvh_aabb(b),
            })
            .collect();
        Some(Self {
            top: build_cwbvh(&top_leaves),
            clusters: clusters.into_iter().map(|(c, _)| c).collect(),
            order,
        })
    }

    /// Bytes of the trees and the Morton order.
    pub fn bytes(&self) -> usize {
        use crate::accel::tree::Tree;
        self.top.bytes()
            + self.clusters.iter().map(|c| c.bvh.bytes()).sum::<usize>()
            + std::mem::size_of_val(self.order.as_slice())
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
            let c = &self.clusters[self.top.primitive_indices[id] as usize];
            let mut inner = RayHit::none();
            let mut best = f32::INFINITY;
            c.bvh.ray_traverse(*current, &mut inner, |_, k| {
                let t = visit(self.order[c.first + c.bvh.primitive_indices[k] as usize]);
                best = best.min(t);
                t
            });
            best
        });
    }

    /// Whether `blocked(instance)` holds for an instance whose box the ray
    /// reaches; stops at the first.
    #[inline]
    pub fn any(&self, ray: BvhRay, mut blocked: impl FnMut(u32) -> bool) -> bool {
        let stop = |b: bool| if b { 0.0 } else { f32::INFINITY };
        let miss = if self.clusters.is_empty() {
            self.top
                .ray_traverse_miss(ray, |_, id| stop(blocked(self.top.primitive_indices[id])))
        } else {
            self.top.ray_traverse_miss(ray, |current, id| {
                let c = &self.clusters[self.top.primitive_indices[id] as usize];
                let clear = c.bvh.ray_traverse_miss(*current, |_, k| {
                    stop(blocked(
                        self.order[c.first + c.bvh.primitive_indices[k] as usize],
                    ))
                });
                stop(!clear)
            })
        };
        !miss
    }
}

/// The instances sorted by the Morton code of their box centres (ties by
/// index, so the order is a function of the scene alone).
fn morton_order(n: usize, world_box: &(impl Fn(usize) -> Aabb + Sync)) -> Vec<u32> {
    let centres = |i: usize| {
        let b = world_box(i);
        if b.is_empty() {
            DVec3::ZERO
        } else {
            0.5 * (b.min + b.max)
        }
    };
    let (lo, hi) = (0..n)
        .into_par_iter()
        .map(|i| {
            let c = centres(i);
            (c, c)
        })
        .reduce(
            || (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |a, b| (a.0.min(b.0), a.1.max(b.1)),
        );
    let scale = (hi - lo).max(DVec3::splat(f64::MIN_POSITIVE)).recip() * 1023.0;
    let mut keyed: Vec<(u32, u32)> = (0..n)
        .into_par_iter()
        .map(|i| {
            let q = ((centres(i) - lo) * scale).clamp(DVec3::ZERO, DVec3::splat(1023.0));
            (morton3(q.x as u32, q.y as u32, q.z as u32), i as u32)
        })
        .collect();
    keyed.par_sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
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
