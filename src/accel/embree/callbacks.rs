//! User-geometry callbacks: bounds, intersect and occluded, each a thin shim
//! over the shared Rust shape code.
//!
//! Embree hands the callbacks a structure-of-arrays ray packet of width N
//! (field k of lane i at `[k * N + i]`, see `embree4_sys::rayn`/`hitn`); a lane
//! is active when `valid[i] == -1`. Each lane's world ray and f64 best hit live
//! in our [`QueryContext`], which starts with Embree's context, under the ray's
//! `id` ([`QueryContext::lane`]). The instance is the context's: Embree takes
//! a whole packet into one instance at a time.

use embree4_sys as sys;
use sys::{hitn, rayn};

use super::{guard_band, LaneQuery, QueryContext, UserGeometry};
use crate::math::float::next_up_f32;
use crate::math::Ray;
use crate::shapes::mesh::{TriangleMesh, VertexRing};
use crate::shapes::{GroupRay, Shape, SurfaceHit, GROUP_MAX};
use crate::world::{Geometry, GeometryKind, Hit, PrimRef};

pub(super) unsafe extern "C" fn bounds(args: *const sys::RTCBoundsFunctionArguments) {
    let args = &*args;
    let user = &*(args.geometryUserPtr as *const UserGeometry);
    let world = &*user.world;
    let geom = &world.prototypes[user.prototype as usize].geometries[user.geometry as usize];
    let (lo, hi) = geom.bounds().to_bvh_f32();
    let out = &mut *args.bounds_o;
    out.lower_x = lo[0];
    out.lower_y = lo[1];
    out.lower_z = lo[2];
    out.upper_x = hi[0];
    out.upper_y = hi[1];
    out.upper_z = hi[2];
}

pub(super) unsafe extern "C" fn intersect(args: *const sys::RTCIntersectFunctionNArguments) {
    let args = &*args;
    let n = args.N as usize;
    let user = &*(args.geometryUserPtr as *const UserGeometry);
    let world = &*user.world;
    let ctx = &*(args.context as *const QueryContext);
    let geometry = &*user.shape;
    let fields = args.rayhit as *mut f32;
    if let GeometryKind::Shape(shape) = &geometry.kind {
        if n > 1 && shape.traces_groups() {
            return intersect_group(args, shape.as_ref());
        }
    }
    for lane in 0..n {
        if *args.valid.add(lane) != -1 {
            continue;
        }
        let q = ctx.lane(fields, n, lane);
        let instance = q.instance_of(user, ctx.base.instID[0], ctx.base.instPrimID[0]);
        let ray = user.object_ray(world, instance, &q.world_ray);
        if let Some(surface) =
            geometry.intersect_before(0, &ray, q.t_min, q.closest.t_max(), q.closest.cull_bound())
        {
            record_hit(args, q, lane, instance, surface, ray.dir.length());
        }
    }
}

/// The active lanes of a packet (`valid`, `n` wide; ray fields at
/// `fields`) as a group of object-space rays, each with its lane and
/// instance; `range` gives a lane's `(t_max, keep)`.
///
/// # Safety
/// `valid` and `fields` are Embree's for this call, `n` its width (at most
/// 16, Embree's widest packet), and `ctx` the query's context.
unsafe fn gather_group(
    valid: *const i32,
    n: usize,
    fields: *mut f32,
    user: &UserGeometry,
    ctx: &QueryContext,
    range: impl Fn(&LaneQuery) -> (f64, f64),
) -> ([GroupRay; GROUP_MAX], [(usize, u32); GROUP_MAX], usize) {
    debug_assert!(n <= GROUP_MAX, "Embree packets are at most 16 wide");
    let world = &*user.world;
    let mut rays = [GroupRay::IDLE; GROUP_MAX];
    let mut lanes = [(0usize, 0u32); GROUP_MAX];
    let mut m = 0;
    for lane in 0..n.min(GROUP_MAX) {
        if *valid.add(lane) != -1 {
            continue;
        }
        let q = ctx.lane(fields, n, lane);
        let instance = q.instance_of(user, ctx.base.instID[0], ctx.base.instPrimID[0]);
        let (t_max, keep) = range(q);
        rays[m] = GroupRay {
            ray: user.object_ray(world, instance, &q.world_ray),
            t_min: q.t_min,
            t_max,
            keep,
        };
        lanes[m] = (lane, instance);
        m += 1;
    }
    (rays, lanes, m)
}

/// The active lanes of a packet through [`Shape::intersect_group`]: each
/// lane gets the hit it gets alone, for shapes that trace rays side by
/// side.
///
/// # Safety
/// `args` are Embree's for this callback.
unsafe fn intersect_group(args: &sys::RTCIntersectFunctionNArguments, shape: &dyn Shape) {
    let n = args.N as usize;
    let user = &*(args.geometryUserPtr as *const UserGeometry);
    let ctx = &*(args.context as *const QueryContext);
    let fields = args.rayhit as *mut f32;
    let (rays, lanes, m) = gather_group(args.valid, n, fields, user, ctx, |q| {
        (q.closest.t_max(), q.closest.cull_bound())
    });
    let mut hits = [None; GROUP_MAX];
    shape.intersect_group(&rays[..m], &mut hits[..m]);
    for ((&(lane, instance), hit), r) in lanes.iter().zip(&hits).zip(&rays).take(m) {
        if let Some(surface) = *hit {
            let q = ctx.lane(fields, n, lane);
            record_hit(args, q, lane, instance, surface, r.ray.dir.length());
        }
    }
}

/// Offers a lane's object-space hit to its closest-hit state and, if it
/// wins, writes it into Embree's hit fields and shortens the lane's `tfar`.
///
/// # Safety
/// `args` are Embree's for this callback and `lane` one of its lanes.
#[inline(always)]
unsafe fn record_hit(
    args: &sys::RTCIntersectFunctionNArguments,
    q: &mut LaneQuery,
    lane: usize,
    instance: u32,
    surface: SurfaceHit,
    dir_len: f64,
) {
    let user = &*(args.geometryUserPtr as *const UserGeometry);
    let prim = PrimRef {
        instance,
        geometry: user.geometry,
        prim: args.primID,
    };
    if !q.closest.offer(Hit { prim, surface }, dir_len) {
        return;
    }
    let ctx = &*(args.context as *const QueryContext);
    let n = args.N as usize;
    let fields = args.rayhit as *mut f32;
    let h = fields.add(rayn::HIT_OFFSET * n);
    *fields.add(rayn::TFAR * n + lane) = next_up_f32(q.closest.cull_bound());
    let ng = surface.normal;
    *h.add(hitn::NG_X * n + lane) = ng.x as f32;
    *h.add(hitn::NG_Y * n + lane) = ng.y as f32;
    *h.add(hitn::NG_Z * n + lane) = ng.z as f32;
    let ids = h as *mut u32;
    *ids.add(hitn::PRIM_ID * n + lane) = args.primID;
    *ids.add(hitn::GEOM_ID * n + lane) = args.geomID;
    *ids.add(hitn::INST_ID * n + lane) = ctx.base.instID[0];
    *ids.add(hitn::INST_PRIM_ID * n + lane) = ctx.base.instPrimID[0];
}

pub(super) unsafe extern "C" fn occluded(args: *const sys::RTCOccludedFunctionNArguments) {
    let args = &*args;
    let n = args.N as usize;
    let user = &*(args.geometryUserPtr as *const UserGeometry);
    let world = &*user.world;
    let ctx = &*(args.context as *const QueryContext);
    let geometry = &*user.shape;
    let fields = args.ray as *mut f32;
    if let GeometryKind::Shape(shape) = &geometry.kind {
        if n > 1 && shape.traces_groups() {
            return occluded_group(args, shape.as_ref());
        }
    }
    for lane in 0..n {
        if *args.valid.add(lane) != -1 {
            continue;
        }
        let q = ctx.lane(fields, n, lane);
        let instance = q.instance_of(user, ctx.base.instID[0], ctx.base.instPrimID[0]);
        let ray = user.object_ray(world, instance, &q.world_ray);
        if geometry.occluded(0, &ray, q.t_min, q.t_max) {
            *fields.add(rayn::TFAR * n + lane) = f32::NEG_INFINITY;
        }
    }
}

/// The active lanes of a shadow packet through [`Shape::occluded_group`].
///
/// # Safety
/// `args` are Embree's for this callback.
unsafe fn occluded_group(args: &sys::RTCOccludedFunctionNArguments, shape: &dyn Shape) {
    let n = args.N as usize;
    let user = &*(args.geometryUserPtr as *const UserGeometry);
    let ctx = &*(args.context as *const QueryContext);
    let fields = args.ray as *mut f32;
    let (rays, lanes, m) = gather_group(args.valid, n, fields, user, ctx, |q| (q.t_max, q.t_max));
    let mut blocked = [false; GROUP_MAX];
    shape.occluded_group(&rays[..m], &mut blocked[..m]);
    for (&(lane, _), &b) in lanes.iter().zip(&blocked).take(m) {
        if b {
            *fields.add(rayn::TFAR * n + lane) = f32::NEG_INFINITY;
        }
    }
}

/// The geometry a user pointer names.
///
/// # Safety
/// `user.shape` points into the world the accelerator keeps alive.
unsafe fn user_geometry(user: &UserGeometry) -> &Geometry {
    &*user.shape
}

/// The primitive a triangle candidate names, in our addressing.
unsafe fn filter_prim(
    args: &sys::RTCFilterFunctionNArguments,
    user: &UserGeometry,
    q: &LaneQuery,
    lane: usize,
) -> PrimRef {
    let n = args.N as usize;
    let ids = args.hit as *const u32;
    PrimRef {
        instance: q.instance_of(
            user,
            *ids.add(hitn::INST_ID * n + lane),
            *ids.add(hitn::INST_PRIM_ID * n + lane),
        ),
        geometry: user.geometry,
        prim: *ids.add(hitn::PRIM_ID * n + lane),
    }
}

/// Triangle candidates of a closest-hit query: Embree found them in f32; the
/// shared f64 watertight test decides, and the selection is kept in the
/// context, exactly as the BVH backend does.
pub(super) unsafe extern "C" fn triangle_intersect_filter(
    args: *const sys::RTCFilterFunctionNArguments,
) {
    let args = &*args;
    let user = &*(args.geometryUserPtr as *const UserGeometry);
    let world = &*user.world;
    let ctx = &*(args.context as *const QueryContext);
    let n = args.N as usize;
    for lane in 0..n {
        let valid = args.valid.add(lane);
        if *valid == 0 {
            continue;
        }
        let q = ctx.lane(args.ray as *const f32, n, lane);
        let prim = filter_prim(args, user, q, lane);
        let ray = user.object_ray(world, prim.instance, &q.world_ray);
        let limit = q.closest.t_max();
        let geometry = user_geometry(user);
        let kept = match geometry.intersect(prim.prim as usize, &ray, q.t_min, limit) {
            Some(surface) => q.closest.offer(Hit { prim, surface }, ray.dir.length()),
            None if band_covers(args, user, &ray, lane) => false,
            None => rescue_neighbours(user, geometry, prim, &ray, q),
        };
        if kept {
            // While the filter runs, the ray's `tfar` is the candidate's f32
            // `t`, which Embree keeps on acceptance: it becomes the cull
            // bound instead, so a candidate tied within the window is still
            // offered. (A rejected candidate's `tfar` is restored.)
            *(args.ray as *mut f32).add(rayn::TFAR * n + lane) =
                next_up_f32(q.closest.cull_bound());
        } else {
            *valid = 0;
        }
    }
}

/// Whether the mesh's guard band holds the f32 drift of the lane's ray up
/// to the ray's `tfar`, which while a filter runs is the candidate's f32 `t`
/// (or, in an occlusion query, no less than it): then every triangle the
/// f64 test hits there is offered by Embree itself, and the ring search is
/// skipped.
///
/// # Safety
/// `args` must be the filter call's arguments, `lane < args.N`.
unsafe fn band_covers(
    args: &sys::RTCFilterFunctionNArguments,
    user: &UserGeometry,
    ray: &Ray,
    lane: usize,
) -> bool {
    let t = *(args.ray as *const f32).add(rayn::TFAR * args.N as usize + lane);
    guard_band::covers(user.band, ray, f64::from(t))
}

/// Embree's f32 test and the f64 test may disagree about which side of a
/// shared edge or vertex a ray passes; Embree offers only its side, so when
/// the f64 test rejects that triangle, the triangles around its vertices
/// are tested in f64 here: the ray cannot escape between them, and the hit
/// is the one the BVH backend, testing every triangle whose box it meets,
/// finds. Returns whether one was kept.
unsafe fn rescue_neighbours(
    user: &UserGeometry,
    geometry: &Geometry,
    prim: PrimRef,
    ray: &Ray,
    q: &mut LaneQuery,
) -> bool {
    let Some((mesh, ring)) = vertex_ring(user, geometry) else {
        return false;
    };
    let mut kept = false;
    for tri in ring.around(mesh, prim.prim as usize) {
        if tri == prim.prim as usize {
            continue;
        }
        let limit = q.closest.t_max();
        if let Some(surface) = mesh.intersect_triangle(tri, ray, q.t_min, limit) {
            let hit = Hit {
                prim: PrimRef {
                    prim: tri as u32,
                    ..prim
                },
                surface,
            };
            kept |= q.closest.offer(hit, ray.dir.length());
        }
    }
    kept
}

/// A mesh geometry's triangles around each vertex, built on first use.
unsafe fn vertex_ring<'g>(
    user: &'g UserGeometry,
    geometry: &'g Geometry,
) -> Option<(&'g TriangleMesh, &'g VertexRing)> {
    let GeometryKind::Mesh(mesh) = &geometry.kind else {
        return None;
    };
    Some((mesh, user.ring.get_or_init(|| VertexRing::new(mesh))))
}

/// Triangle candidates of an occlusion query, confirmed by the f64 test;
/// where it rejects one, the triangles around its vertices decide (see
/// [`rescue_neighbours`]).
pub(super) unsafe extern "C" fn triangle_occluded_filter(
    args: *const sys::RTCFilterFunctionNArguments,
) {
    let args = &*args;
    let user = &*(args.geometryUserPtr as *const UserGeometry);
    let world = &*user.world;
    let ctx = &*(args.context as *const QueryContext);
    let geometry = user_geometry(user);
    let n = args.N as usize;
    for lane in 0..n {
        let valid = args.valid.add(lane);
        if *valid == 0 {
            continue;
        }
        let q = ctx.lane(args.ray as *const f32, n, lane);
        let prim = filter_prim(args, user, q, lane);
        let ray = user.object_ray(world, prim.instance, &q.world_ray);
        let (t_min, t_max) = (q.t_min, q.t_max);
        let blocked = geometry.occluded(prim.prim as usize, &ray, t_min, t_max)
            || !band_covers(args, user, &ray, lane)
                && vertex_ring(user, geometry).is_some_and(|(mesh, ring)| {
                    ring.around(mesh, prim.prim as usize)
                        .any(|tri| mesh.intersect_triangle(tri, &ray, t_min, t_max).is_some())
                });
        if !blocked {
            *valid = 0;
        }
    }
}
