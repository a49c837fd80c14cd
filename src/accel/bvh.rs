//! The pure-Rust backend: a two-level obvhs BVH. Each prototype gets a BLAS
//! (CWBVH by default or BVH2, [`Tree`])
//! over its primitives; a TLAS spans the instances' world boxes. The ray is
//! taken into object space per instance in f64 by [`World::object_ray`] (obvhs
//! does not transform rays), and obvhs only ever sees f32 copies for its slab
//! tests; the f64 hit and its best `t` are tracked beside it.

use std::sync::Arc;

use glam::Vec3A;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::{Ray as BvhRay, RayHit};
use obvhs::BvhBuildParams;

use crate::accel::tlas::{to_bvh_aabb, Leaf, Tlas};
use crate::accel::tree::Tree;
use crate::accel::{Accel, Backend};
use crate::math::float::next_up_f32;
use crate::math::{DVec3, Ray};
use crate::world::{ClosestHit, Hit, PrimRef, World};

struct Blas<T> {
    bvh: T,
    /// (geometry, prim) of each leaf, in build order.
    prims: Vec<(u32, u32)>,
}

pub struct BvhAccel<T: Tree = CwBvh> {
    world: Arc<World>,
    blas: Vec<Option<Blas<T>>>,
    tlas: Option<Tlas>,
}

/// How our t maps to the t of the f32 ray obvhs traverses with:
/// `t_bvh = t |dir| + shift`.
///
/// The direction is normalised: obvhs 0.4's CWBVH node test was measured to
/// miss a box containing the origin for a direction of length ~50 that it
/// finds once normalised (tests/bvh_traversal.rs keeps the case). The cause
/// is that its node test clamps a box's entry to `EPSILON` = 1e-4 (not to
/// the ray's `tmin`), so a box the ray leaves within 1e-4 of its origin is
/// never visited: a shadow ray starting 3e-5 inside a box missed its exit.
/// The origin is therefore moved back along the ray by `shift` (at least
/// 2e-4, and 8 f32 ulps of the origin so the move survives rounding); every
/// box the real segment meets is then left beyond `EPSILON`. Boxes in the
/// `shift` behind the origin may be visited too; the shapes' own t range
/// keeps their hits out.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BvhParam {
    len: f64,
    shift: f64,
}

/// obvhs's node-test floor on t (`cwbvh::node::EPSILON`).
const OBVHS_T_FLOOR: f64 = 1e-4;

/// `dir` in f32 for an obvhs ray, with every `-0.0` component made `+0.0`.
///
/// obvhs 0.4 takes a ray's octant from `d < 0.0` (false for `-0.0`) but its
/// `safe_inverse` from the sign bit (`-1 / EPSILON` for `-0.0`), so a
/// component of `-0.0` swaps that axis's near and far planes and the ray
/// misses every box: an axis-parallel ray such as `(-0, -1, -0)` saw
/// nothing on this backend. Adding `+0.0` turns `-0.0` into `+0.0` and
/// leaves every other value alone.
pub(crate) fn obvhs_direction(dir: DVec3) -> Vec3A {
    Vec3A::from(dir.as_vec3()) + Vec3A::ZERO
}

pub(crate) fn to_bvh_ray(ray: &Ray, t_min: f64, t_max: f64) -> (BvhRay, BvhParam) {
    let len = ray.dir.length();
    let unit = ray.dir / len;
    let shift = 2.0 * OBVHS_T_FLOOR + 8.0 * f32::EPSILON as f64 * ray.origin.abs().max_element();
    let p = BvhParam { len, shift };
    let bvh_ray = BvhRay::new(
        Vec3A::from((ray.origin - shift * unit).as_vec3()),
        obvhs_direction(unit),
        crate::math::float::next_down_f32(t_min * len + shift).max(0.0),
        cull_bound(t_max, p),
    );
    (bvh_ray, p)
}

/// obvhs's culling bound for our t: rounded up, plus one f32 ulp for the
/// rounding of the product.
pub(crate) fn cull_bound(t: f64, p: BvhParam) -> f32 {
    next_up_f32(t * p.len + p.shift).next_up()
}

impl<T: Tree> BvhAccel<T> {
    /// With obvhs's `medium` preset.
    pub fn build(world: Arc<World>) -> Self {
        Self::build_with(world, BvhBuildParams::medium_build())
    }

    pub fn build_with(world: Arc<World>, params: BvhBuildParams) -> Self {
        let blas = world
            .prototypes
            .iter()
            .map(|proto| {
                let mut prims = Vec::new();
                let mut leaves = Vec::new();
                for (g, geom) in proto.geometries.iter().enumerate() {
                    for p in 0..geom.prim_count() {
                        let b = geom.prim_bounds(p);
                        if b.is_empty() || !b.is_finite() {
                            continue;
                        }
                        prims.push((g as u32, p as u32));
                        leaves.push(Leaf {
                            aabb: to_bvh_aabb(&b),
                        });
                    }
                }
                (!leaves.is_empty()).then(|| Blas {
                    bvh: T::build(&leaves, params),
                    prims,
                })
            })
            .collect::<Vec<_>>();
        let tlas = Tlas::build(&world);
        Self { world, blas, tlas }
    }

    /// Bytes of the trees and the leaf tables (not of the world).
    pub fn memory_bytes(&self) -> usize {
        let blas: usize = self
            .blas
            .iter()
            .flatten()
            .map(|b| b.bvh.bytes() + std::mem::size_of_val(b.prims.as_slice()))
            .sum();
        blas + self.tlas.as_ref().map_or(0, Tlas::bytes)
    }

    /// Calls `visit(instance, geometry, prim)` for every primitive whose boxes
    /// the ray reaches before the current cull bound, which `visit` returns
    /// when it lowers it.
    fn traverse(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        mut visit: impl FnMut(PrimRef, &Ray) -> Option<f64>,
    ) {
        let Some(tlas) = &self.tlas else { return };
        let mut best = t_max;
        let (world_bvh_ray, world_param) = to_bvh_ray(ray, t_min, t_max);
        tlas.traverse(world_bvh_ray, |instance| {
            let slot = self.world.instances.slot(instance as usize);
            let Some(blas) = &self.blas[slot.prototype() as usize] else {
                return f32::INFINITY;
            };
            let object_ray = slot.object_ray(ray);
            let mut hit = RayHit::none();
            let mut found = false;
            let (object_bvh_ray, object_param) = to_bvh_ray(&object_ray, t_min, best);
            blas.bvh.ray_traverse(object_bvh_ray, &mut hit, |_, leaf| {
                let (geometry, prim) = blas.prims[blas.bvh.primitive_indices()[leaf] as usize];
                match visit(
                    PrimRef {
                        instance,
                        geometry,
                        prim,
                    },
                    &object_ray,
                ) {
                    Some(t) if t <= best => {
                        best = t;
                        found = true;
                        cull_bound(t, object_param)
                    }
                    _ => f32::INFINITY,
                }
            });
            if found {
                cull_bound(best, world_param)
            } else {
                f32::INFINITY
            }
        });
    }
}

impl<T: Tree> BvhAccel<T> {
    /// Calls `visit(prim, object ray)` for every primitive whose boxes the
    /// ray reaches in `[t_min, t_max]`, nothing culled: the candidates of
    /// an all-hits query, whatever the primitives report.
    pub fn for_each_candidate(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        mut visit: impl FnMut(PrimRef, &Ray),
    ) {
        self.traverse(ray, t_min, t_max, |prim, object_ray| {
            visit(prim, object_ray);
            None
        });
    }
}

impl<T: Tree> Accel for BvhAccel<T> {
    fn backend(&self) -> Backend {
        Backend::Bvh
    }

    fn memory_bytes(&self) -> Option<usize> {
        Some(BvhAccel::memory_bytes(self))
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let mut closest = ClosestHit::new(t_max);
        self.traverse(ray, t_min, t_max, |prim, object_ray| {
            let surface = self.world.geometry(prim).intersect_before(
                prim.prim as usize,
                object_ray,
                t_min,
                closest.t_max(),
                closest.cull_bound(),
            )?;
            closest
                .offer(Hit { prim, surface }, object_ray.dir.length())
                .then(|| closest.cull_bound())
        });
        closest.finish()
    }

    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let Some(tlas) = &self.tlas else { return false };
        // The traversal stops at the first instance that reports a hit.
        tlas.any(to_bvh_ray(ray, t_min, t_max).0, |instance| {
            let slot = self.world.instances.slot(instance as usize);
            let Some(blas) = &self.blas[slot.prototype() as usize] else {
                return false;
            };
            let object_ray = slot.object_ray(ray);
            let miss =
                blas.bvh
                    .ray_traverse_miss(to_bvh_ray(&object_ray, t_min, t_max).0, |_, leaf| {
                        let (geometry, prim) =
                            blas.prims[blas.bvh.primitive_indices()[leaf] as usize];
                        if self
                            .world
                            .geometry(PrimRef {
                                instance,
                                geometry,
                                prim,
                            })
                            .occluded(prim as usize, &object_ray, t_min, t_max)
                        {
                            0.0
                        } else {
                            f32::INFINITY
                        }
                    });
            !miss
        })
    }
}
