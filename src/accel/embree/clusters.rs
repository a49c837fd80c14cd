//! The top scene of a huge instance set: the BVH backend's clustered top
//! level ([`Tlas`]) behind one Embree user geometry, a primitive per
//! cluster.
//!
//! Embree's own build over instance arrays peaks at about 100 B per
//! instance beyond our record and sets the build rate (docs/benchmarks.md).
//! Here Embree's top BVH sees only the clusters (a few hundred boxes); a
//! cluster's callback walks that cluster's tree with the world ray and,
//! for each instance it reaches, asks Embree about the instance's
//! prototype scene with the ray in object space (a nested
//! `rtcIntersect1`/`rtcOccluded1`, which Embree's CPU device allows from a
//! callback). The nested query's context names the instance
//! ([`LaneQuery::instance`]), since no Embree instance does, and carries
//! the one closest-hit selection in and out, so every candidate meets the
//! same f64 rule as on the BVH backend, whose tree this is.

use std::ffi::c_void;

use embree4_sys as sys;
use sys::{hitn, rayn};

use super::{embree_ray, plain, Device, LaneQuery, QueryContext};
use crate::accel::bvh::{cull_bound, to_bvh_ray};
use crate::accel::tlas::Tlas;
use crate::math::float::next_up_f32;
use crate::math::Ray;
use crate::world::{ClosestHit, World};

/// What the cluster geometry's `geometryUserPtr` points at.
pub(crate) struct ClusterGeometry {
    pub world: *const World,
    pub tlas: *const Tlas,
    /// Each prototype's committed scene, by prototype.
    pub prototypes: *const sys::RTCScene,
    pub prototype_count: usize,
}

impl ClusterGeometry {
    /// # Safety
    /// The pointers must be the accelerator's live world, tree and scenes.
    unsafe fn parts(&self) -> (&World, &Tlas, &[sys::RTCScene]) {
        (
            &*self.world,
            &*self.tlas,
            std::slice::from_raw_parts(self.prototypes, self.prototype_count),
        )
    }
}

/// Attaches the cluster geometry to `top` as geometry 0.
///
/// # Safety
/// `data` and everything it points at must outlive `top`.
pub(super) unsafe fn attach(device: &Device, data: &ClusterGeometry, top: sys::RTCScene) {
    let g = sys::rtcNewGeometry(device.raw(), sys::RTCGeometryType::USER);
    sys::rtcSetGeometryUserPrimitiveCount(g, (*data.tlas).cluster_count() as u32);
    sys::rtcSetGeometryUserData(g, data as *const ClusterGeometry as *mut c_void);
    sys::rtcSetGeometryBoundsFunction(g, Some(bounds), std::ptr::null_mut());
    sys::rtcSetGeometryIntersectFunction(g, Some(intersect));
    sys::rtcSetGeometryOccludedFunction(g, Some(occluded));
    sys::rtcCommitGeometry(g);
    sys::rtcAttachGeometryByID(top, g, 0);
    sys::rtcReleaseGeometry(g);
}

unsafe extern "C" fn bounds(args: *const sys::RTCBoundsFunctionArguments) {
    let args = &*args;
    let data = &*(args.geometryUserPtr as *const ClusterGeometry);
    let b = (*data.tlas).cluster_bounds(args.primID as usize);
    let out = &mut *args.bounds_o;
    out.lower_x = b.min.x;
    out.lower_y = b.min.y;
    out.lower_z = b.min.z;
    out.upper_x = b.max.x;
    out.upper_y = b.max.y;
    out.upper_z = b.max.z;
}

/// The ray of a query of `instance`'s prototype scene inside the query
/// `outer`.
fn nested_lane(outer: &LaneQuery, instance: u32, closest: ClosestHit) -> LaneQuery {
    LaneQuery {
        world_ray: outer.world_ray,
        t_min: outer.t_min,
        t_max: outer.t_max,
        closest,
        instance,
    }
}

/// Offers `instance`'s candidates to `q.closest`; returns whether one
/// was kept.
///
/// # Safety
/// `scene` must be a committed prototype scene whose callbacks read a
/// [`QueryContext`].
unsafe fn intersect_instance(
    scene: sys::RTCScene,
    q: &mut LaneQuery,
    instance: u32,
    object_ray: &Ray,
) -> bool {
    let closest = std::mem::replace(&mut q.closest, ClosestHit::new(q.t_max));
    let mut inner = nested_lane(q, instance, closest);
    let mut rayhit = plain::ray_hit(embree_ray(object_ray, q.t_min, inner.closest.cull_bound()));
    let mut ctx = QueryContext::new(&mut inner);
    let mut args = sys::rtc_init_intersect_arguments();
    args.context = &mut ctx.base;
    sys::rtcIntersect1(scene, &mut rayhit, &mut args);
    q.closest = inner.closest;
    // Embree keeps a hit's ids only when a callback or filter accepted it.
    rayhit.hit.geomID != sys::RTC_INVALID_GEOMETRY_ID
}

/// Whether `instance`'s prototype blocks the lane `q`'s segment.
///
/// # Safety
/// As [`intersect_instance`].
unsafe fn occludes_instance(
    scene: sys::RTCScene,
    q: &LaneQuery,
    instance: u32,
    object_ray: &Ray,
) -> bool {
    let mut inner = nested_lane(q, instance, ClosestHit::new(q.t_max));
    let mut ray = embree_ray(object_ray, q.t_min, q.t_max);
    let mut ctx = QueryContext::new(&mut inner);
    let mut args = sys::rtc_init_occluded_arguments();
    args.context = &mut ctx.base;
    sys::rtcOccluded1(scene, &mut ray, &mut args);
    ray.tfar == f32::NEG_INFINITY
}

unsafe extern "C" fn intersect(args: *const sys::RTCIntersectFunctionNArguments) {
    let args = &*args;
    let n = args.N as usize;
    let data = &*(args.geometryUserPtr as *const ClusterGeometry);
    let (world, tlas, scenes) = data.parts();
    let ctx = &*(args.context as *const QueryContext);
    let fields = args.rayhit as *mut f32;
    for lane in 0..n {
        if *args.valid.add(lane) != -1 {
            continue;
        }
        let q = ctx.lane(fields, n, lane);
        let world_ray = q.world_ray;
        let (bvh_ray, param) = to_bvh_ray(&world_ray, q.t_min, q.closest.cull_bound());
        let mut kept = false;
        tlas.traverse_cluster(args.primID as usize, bvh_ray, |instance| {
            let slot = world.instances.slot(instance as usize);
            let scene = scenes[slot.prototype() as usize];
            if scene.is_null() {
                return f32::INFINITY;
            }
            if intersect_instance(scene, q, instance, &slot.object_ray(&world_ray)) {
                kept = true;
                cull_bound(q.closest.cull_bound(), param)
            } else {
                f32::INFINITY
            }
        });
        if !kept {
            continue;
        }
        // As for any user geometry: Embree culls at the selection's bound
        // and records a hit whose ids nothing reads (the context decides).
        *fields.add(rayn::TFAR * n + lane) = next_up_f32(q.closest.cull_bound());
        let ids = fields.add(rayn::HIT_OFFSET * n) as *mut u32;
        *ids.add(hitn::PRIM_ID * n + lane) = args.primID;
        *ids.add(hitn::GEOM_ID * n + lane) = args.geomID;
        *ids.add(hitn::INST_ID * n + lane) = ctx.base.instID[0];
        *ids.add(hitn::INST_PRIM_ID * n + lane) = ctx.base.instPrimID[0];
    }
}

unsafe extern "C" fn occluded(args: *const sys::RTCOccludedFunctionNArguments) {
    let args = &*args;
    let n = args.N as usize;
    let data = &*(args.geometryUserPtr as *const ClusterGeometry);
    let (world, tlas, scenes) = data.parts();
    let ctx = &*(args.context as *const QueryContext);
    let fields = args.ray as *mut f32;
    for lane in 0..n {
        if *args.valid.add(lane) != -1 {
            continue;
        }
        let q = ctx.lane(fields, n, lane);
        let world_ray = q.world_ray;
        let bvh_ray = to_bvh_ray(&world_ray, q.t_min, q.t_max).0;
        let blocked = tlas.any_in_cluster(args.primID as usize, bvh_ray, |instance| {
            let slot = world.instances.slot(instance as usize);
            let scene = scenes[slot.prototype() as usize];
            if scene.is_null() {
                return false;
            }
            occludes_instance(scene, q, instance, &slot.object_ray(&world_ray))
        });
        if blocked {
            *fields.add(rayn::TFAR * n + lane) = f32::NEG_INFINITY;
        }
    }
}
