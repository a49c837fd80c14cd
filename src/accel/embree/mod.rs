//! The Embree 4 backend.
//!
//! - Each prototype is an Embree scene: meshes as native `TRIANGLE` geometry,
//!   every other shape as `USER` geometry whose callbacks ([`callbacks`]) call
//!   the shared Rust shape code through [`World::intersect_primitive`].
//! - Instances are elements of Embree instance arrays of the prototypes'
//!   scenes in the top scene ([`instances`]). This Embree build has one
//!   instance level (`RTC_MAX_INSTANCE_LEVEL_COUNT = 1`), which is what the
//!   flattened [`World`] needs.
//! - From [`CLUSTERED_FROM`] instances on, the top scene is instead one
//!   user geometry over the BVH backend's clustered top level, which asks
//!   the prototypes' scenes itself ([`clusters`]): Embree's build over
//!   millions of instances would take twice the memory.
//!
//! Numerical parity with the BVH backend: the user-geometry callbacks ignore
//! the f32 object-space ray that Embree computed and re-derive it from the
//! f64 world ray kept in the query context, and triangle candidates that
//! Embree finds in f32 are confirmed (or rejected) by filter functions running
//! the same f64 watertight test that the BVH backend uses (Embree's copies
//! of the triangles are widened by a guard band, [`guard_band`], so that
//! its f32 test misses none the f64 test hits); the f64
//! closest-hit selection ([`ClosestHit`]) lives in the context. Embree's f32
//! `tfar` is only ever set to `next_up_f32` of its cull bound (triangle
//! candidates are recorded and rejected, the filter setting `tfar` itself),
//! so it never culls a hit that could still win.

mod callbacks;
mod clusters;
mod device;
mod guard_band;
mod instances;
mod packet;
pub(crate) mod plain;
pub(crate) mod quality;

use std::ffi::c_void;
use std::sync::Arc;

use embree4_sys as sys;

use crate::accel::tlas::{Tlas, CLUSTERED_FROM};
use crate::accel::{Accel, AccelError, Backend, BuildOptions};
use crate::math::float::{next_down_f32, next_up_f32};
use crate::math::Ray;
use crate::shapes::mesh::{TriangleMesh, VertexRing};
use crate::world::{ClosestHit, Geometry, GeometryKind, Hit, World};

use clusters::ClusterGeometry;
use instances::ArrayInstances;

pub use device::Device;

/// From this many instances on, the top scene is built `COMPACT`: that cut
/// the peak memory of millions of instances by a quarter, at no measurable
/// cost in render time (docs/benchmarks.md).
const COMPACT_TOP_INSTANCES: usize = 1 << 20;

/// What a user geometry's `geometryUserPtr` points at.
pub(crate) struct UserGeometry {
    pub world: *const World,
    /// The geometry itself, resolved once at build time.
    pub shape: *const Geometry,
    pub prototype: u32,
    pub geometry: u32,
    /// Triangles around each vertex of a mesh geometry, built when a triangle
    /// filter first needs them.
    pub ring: std::sync::OnceLock<VertexRing>,
    /// The instance, for a geometry attached directly to the top scene
    /// ([`INSTANCED`] for one inside an instanced prototype scene, whose
    /// instance Embree reports as an array and an element of it).
    pub instance: u32,
    /// The top scene's instance arrays, by `geomID`.
    pub arrays: *const Vec<ArrayInstances>,
    /// A mesh's guard band ([`guard_band`]): how far Embree's copy of each
    /// triangle reaches beyond it; 0 for other geometry.
    pub band: f64,
}

/// [`UserGeometry::instance`] of a geometry reached through an Embree
/// instance.
pub(crate) const INSTANCED: u32 = u32::MAX;

impl UserGeometry {
    /// The world ray in the object space of `instance` (the world ray itself
    /// for a geometry attached directly, whose instance has no transform).
    #[inline]
    pub fn object_ray(&self, world: &World, instance: u32, world_ray: &Ray) -> Ray {
        if self.instance == INSTANCED {
            world.object_ray(instance, world_ray)
        } else {
            *world_ray
        }
    }

    /// The instance of a hit, given the array (`instID`) and element
    /// (`instPrimID`) Embree reports.
    ///
    /// # Safety
    /// `self.arrays` must point at the accelerator's live array list.
    #[inline]
    pub unsafe fn instance(&self, array: u32, element: u32) -> u32 {
        if self.instance == INSTANCED {
            (&*self.arrays)[array as usize].instance(element)
        } else {
            self.instance
        }
    }
}

/// One ray's share of a query: what the callbacks need to work in f64.
pub(crate) struct LaneQuery {
    pub world_ray: Ray,
    pub t_min: f64,
    pub t_max: f64,
    /// The closest-hit selection, shared with the BVH backend's rule.
    pub closest: ClosestHit,
    /// The instance whose prototype scene a query nested in the clustered
    /// top level runs in ([`clusters`]); [`INSTANCED`] for a query whose
    /// instance Embree reports.
    pub instance: u32,
}

impl LaneQuery {
    #[inline(always)]
    fn new(ray: &Ray, t_min: f64, t_max: f64) -> Self {
        Self {
            world_ray: *ray,
            t_min,
            t_max,
            closest: ClosestHit::new(t_max),
            instance: INSTANCED,
        }
    }

    /// The instance of a candidate in `user`, given the array (`instID`)
    /// and element (`instPrimID`) Embree reports.
    ///
    /// # Safety
    /// As [`UserGeometry::instance`].
    #[inline]
    pub unsafe fn instance_of(&self, user: &UserGeometry, array: u32, element: u32) -> u32 {
        if self.instance != INSTANCED {
            self.instance
        } else {
            user.instance(array, element)
        }
    }
}

/// The query context: Embree's context first (Embree passes a pointer to it to
/// the callbacks), then the state of each ray of the query, named by the
/// Embree ray's `id` (0 for a single ray; a packet's lane otherwise, see
/// [`packet`]).
#[repr(C)]
pub(crate) struct QueryContext {
    pub base: sys::RTCRayQueryContext,
    lanes: *mut LaneQuery,
}

impl QueryContext {
    fn new(lanes: *mut LaneQuery) -> Self {
        Self {
            base: sys::rtc_init_ray_query_context(),
            lanes,
        }
    }

    /// The state of the ray in lane `lane` of the `n`-wide structure of
    /// arrays `rays` (an `RTCRayN`) that Embree handed a callback.
    ///
    /// # Safety
    /// `rays` must be that packet, and its `id`s those the query set.
    // The lanes are not the context's own data but the query's, which the
    // context only points at: a callback holds one lane at a time.
    #[allow(clippy::mut_from_ref)]
    #[inline]
    pub unsafe fn lane(&self, rays: *const f32, n: usize, lane: usize) -> &mut LaneQuery {
        let id = *(rays as *const u32).add(sys::rayn::ID * n + lane);
        &mut *self.lanes.add(id as usize)
    }
}

pub struct EmbreeAccel {
    /// Kept alive here: the callbacks hold raw pointers into it.
    _world: Arc<World>,
    device: Device,
    top: sys::RTCScene,
    prototypes: Vec<sys::RTCScene>,
    /// Owned here so the pointers given to Embree stay valid; boxed so they
    /// do not move while the vector grows.
    #[allow(clippy::vec_box)]
    _user_data: Vec<Box<UserGeometry>>,
    /// What [`UserGeometry::arrays`] points at; boxed so it does not move.
    #[allow(clippy::box_collection)]
    _arrays: Box<Vec<ArrayInstances>>,
    /// The clustered top level and what its geometry's pointer names, for
    /// a huge instance set ([`clusters`]).
    clustered: Option<(Box<Tlas>, Box<ClusterGeometry>)>,
    /// Whether [`Accel::intersect_packet`] traces packets
    /// ([`BuildOptions::packets`]).
    packets: bool,
    /// [`Accel::traces_shadow_packets`].
    shadow_packets: bool,
}

// Embree scenes are safe to query from many threads once committed; the raw
// pointers are only written during `build`.
unsafe impl Send for EmbreeAccel {}
unsafe impl Sync for EmbreeAccel {}

impl EmbreeAccel {
    /// Prototypes placed once and without a transform (the primitives
    /// written at the top level of a scene) are attached directly to the
    /// top scene: a ray then meets them without an instance step.
    pub fn build(world: Arc<World>) -> Result<Self, AccelError> {
        Self::build_with(world, &BuildOptions::default())
    }

    pub fn build_with(world: Arc<World>, options: &BuildOptions) -> Result<Self, AccelError> {
        let device = Device::new()?;
        let mut user_data = Vec::new();
        // A huge instance set is placed by the clustered top level, every
        // prototype in a scene of its own; smaller ones by Embree's
        // instances.
        let tlas = (world.instances.len() >= CLUSTERED_FROM)
            .then(|| Tlas::build(&world).map(Box::new))
            .flatten();
        let (inline, arrays) = if tlas.is_some() {
            (vec![None; world.prototypes.len()], Box::default())
        } else {
            let inline = instances::inline_instances(&world);
            let arrays = Box::new(instances::plan(&world, &inline));
            (inline, arrays)
        };
        let flags = quality::scene_flags(options);
        let top_quality = quality::build_quality(options.embree_top_quality(!arrays.is_empty()));
        let mut prototypes = Vec::with_capacity(world.prototypes.len());
        // SAFETY: every handle below comes from `device` and is released by
        // `Drop` (scenes) or by Embree with its scene (geometries); the
        // user-data boxes outlive the scenes, being owned by `Self`.
        unsafe {
            let top = sys::rtcNewScene(device.raw());
            if world.instances.len() >= COMPACT_TOP_INSTANCES {
                sys::rtcSetSceneFlags(top, flags | sys::RTCSceneFlags::COMPACT);
            } else {
                sys::rtcSetSceneFlags(top, flags);
            }
            sys::rtcSetSceneBuildQuality(top, top_quality);
            // Instance arrays take the first geomIDs, directly attached
            // geometries the IDs after them.
            let mut next_direct_id = arrays.len() as u32;
            for (pi, proto) in world.prototypes.iter().enumerate() {
                let (scene, instance) = match inline[pi] {
                    Some(ii) => (top, ii),
                    None => (sys::rtcNewScene(device.raw()), INSTANCED),
                };
                if instance == INSTANCED {
                    sys::rtcSetSceneFlags(scene, flags);
                    sys::rtcSetSceneBuildQuality(
                        scene,
                        quality::build_quality(options.embree_quality),
                    );
                }
                for (gi, geom) in proto.geometries.iter().enumerate() {
                    let data = Box::new(UserGeometry {
                        world: Arc::as_ptr(&world),
                        shape: geom,
                        prototype: pi as u32,
                        geometry: gi as u32,
                        ring: std::sync::OnceLock::new(),
                        instance,
                        arrays: &*arrays,
                        band: match &geom.kind {
                            GeometryKind::Mesh(mesh) => guard_band::band_width(&mesh.bounds()),
                            GeometryKind::Shape(_) => 0.0,
                        },
                    });
                    let g = match &geom.kind {
                        GeometryKind::Mesh(mesh) => new_mesh(&device, mesh, &data)?,
                        GeometryKind::Shape(_) => new_shape(&device, &data),
                    };
                    user_data.push(data);
                    sys::rtcCommitGeometry(g);
                    let id = if instance == INSTANCED {
                        gi as u32
                    } else {
                        next_direct_id += 1;
                        next_direct_id - 1
                    };
                    sys::rtcAttachGeometryByID(scene, g, id);
                    sys::rtcReleaseGeometry(g);
                }
                if instance == INSTANCED {
                    sys::rtcCommitScene(scene);
                    prototypes.push(scene);
                } else {
                    prototypes.push(std::ptr::null_mut());
                }
            }
            let clustered = match tlas {
                Some(tlas) => {
                    let data = Box::new(ClusterGeometry {
                        world: Arc::as_ptr(&world),
                        tlas: &*tlas,
                        prototypes: prototypes.as_ptr(),
                        prototype_count: prototypes.len(),
                    });
                    clusters::attach(&device, &data, top);
                    Some((tlas, data))
                }
                None => {
                    instances::attach(&device, &world, &prototypes, &arrays, top);
                    None
                }
            };
            // Measured: packets lose a little where every candidate is a
            // triangle (docs/benchmarks.md "Ray packets").
            let packets = options.packets
                && world.prototypes.iter().any(|p| {
                    p.geometries
                        .iter()
                        .any(|g| !matches!(g.kind, GeometryKind::Mesh(_)))
                });
            let shadow_packets = packets
                && world.prototypes.iter().any(|p| {
                    p.geometries
                        .iter()
                        .any(|g| matches!(&g.kind, GeometryKind::Shape(s) if s.traces_groups()))
                });
            sys::rtcCommitScene(top);
            if let Some(e) = device.take_error() {
                return Err(AccelError::Embree(e));
            }
            Ok(Self {
                _world: world,
                device,
                top,
                prototypes,
                _user_data: user_data,
                _arrays: arrays,
                clustered,
                packets,
                shadow_packets,
            })
        }
    }

    pub fn version(&self) -> isize {
        self.device.version()
    }
}

/// A native triangle geometry holding a copy of the mesh, whose f32
/// candidates the filter functions confirm in f64 (module docs).
///
/// # Safety
/// `data` must outlive the geometry (the caller keeps it in `Self`).
unsafe fn new_mesh(
    device: &Device,
    mesh: &TriangleMesh,
    data: &UserGeometry,
) -> Result<sys::RTCGeometry, AccelError> {
    let g = guard_band::new_widened_triangles(device, &mesh.positions, &mesh.indices, data.band)?;
    sys::rtcSetGeometryUserData(g, data as *const UserGeometry as *mut c_void);
    sys::rtcSetGeometryIntersectFilterFunction(g, Some(callbacks::triangle_intersect_filter));
    sys::rtcSetGeometryOccludedFilterFunction(g, Some(callbacks::triangle_occluded_filter));
    Ok(g)
}

/// A user geometry of one primitive whose callbacks run the shared Rust
/// shape code.
///
/// # Safety
/// `data` must outlive the geometry (the caller keeps it in `Self`).
unsafe fn new_shape(device: &Device, data: &UserGeometry) -> sys::RTCGeometry {
    let g = sys::rtcNewGeometry(device.raw(), sys::RTCGeometryType::USER);
    sys::rtcSetGeometryUserPrimitiveCount(g, 1);
    sys::rtcSetGeometryUserData(g, data as *const UserGeometry as *mut c_void);
    sys::rtcSetGeometryBoundsFunction(g, Some(callbacks::bounds), std::ptr::null_mut());
    sys::rtcSetGeometryIntersectFunction(g, Some(callbacks::intersect));
    sys::rtcSetGeometryOccludedFunction(g, Some(callbacks::occluded));
    g
}

pub(crate) fn embree_ray(ray: &Ray, t_min: f64, t_max: f64) -> sys::RTCRay {
    sys::RTCRay {
        org_x: ray.origin.x as f32,
        org_y: ray.origin.y as f32,
        org_z: ray.origin.z as f32,
        tnear: next_down_f32(t_min).max(0.0),
        dir_x: ray.dir.x as f32,
        dir_y: ray.dir.y as f32,
        dir_z: ray.dir.z as f32,
        time: 0.0,
        tfar: next_up_f32(t_max),
        mask: u32::MAX,
        id: 0,
        flags: 0,
    }
}

impl Accel for EmbreeAccel {
    fn backend(&self) -> Backend {
        Backend::Embree
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let mut lane = LaneQuery::new(ray, t_min, t_max);
        let mut ctx = QueryContext::new(&mut lane);
        let mut rayhit = plain::ray_hit(embree_ray(ray, t_min, t_max));
        let mut args = sys::rtc_init_intersect_arguments();
        args.context = &mut ctx.base;
        unsafe { sys::rtcIntersect1(self.top, &mut rayhit, &mut args) };
        // Every accepted candidate, triangle (filter) or user geometry
        // (callback), went through the shared f64 code into `lane.closest`.
        lane.closest.finish()
    }

    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let mut lane = LaneQuery::new(ray, t_min, t_max);
        let mut ctx = QueryContext::new(&mut lane);
        let mut r = embree_ray(ray, t_min, t_max);
        let mut args = sys::rtc_init_occluded_arguments();
        args.context = &mut ctx.base;
        unsafe { sys::rtcOccluded1(self.top, &mut r, &mut args) };
        r.tfar == f32::NEG_INFINITY
    }

    fn traces_packets(&self) -> bool {
        self.packets
    }

    fn traces_shadow_packets(&self) -> bool {
        self.shadow_packets
    }

    /// Packets of [`packet::PACKET_WIDTH`] rays ([`packet`]) where
    /// [`BuildOptions::packets`] asks for them.
    fn intersect_packet(&self, rays: &[Ray], t_min: f64, t_max: f64, out: &mut [Option<Hit>]) {
        if !self.packets {
            return crate::accel::intersect_each(self, rays, t_min, t_max, out);
        }
        assert_eq!(rays.len(), out.len(), "one result per ray");
        let n = packet::PACKET_WIDTH;
        for (rays, out) in rays.chunks(n).zip(out.chunks_mut(n)) {
            self.intersect_lanes::<{ packet::PACKET_WIDTH }>(rays, t_min, t_max, out);
        }
    }

    /// Packets as [`Accel::intersect_packet`]'s.
    fn occluded_packet(&self, rays: &[Ray], t_min: f64, t_max: &[f64], out: &mut [bool]) {
        if !self.packets {
            return crate::accel::occluded_each(self, rays, t_min, t_max, out);
        }
        assert!(
            rays.len() == t_max.len() && rays.len() == out.len(),
            "one end and result per ray"
        );
        let n = packet::PACKET_WIDTH;
        for ((rays, ends), out) in rays.chunks(n).zip(t_max.chunks(n)).zip(out.chunks_mut(n)) {
            self.occluded_lanes::<{ packet::PACKET_WIDTH }>(rays, t_min, ends, out);
        }
    }

    /// What Embree allocated ([`Device::allocated_bytes`]): its BVHs and its
    /// copies of the triangle buffers; and the clustered top level's trees.
    fn memory_bytes(&self) -> Option<usize> {
        let tlas = self.clustered.as_ref().map_or(0, |(t, _)| t.bytes());
        Some(self.device.allocated_bytes() + tlas)
    }
}

impl Drop for EmbreeAccel {
    fn drop(&mut self) {
        unsafe {
            sys::rtcReleaseScene(self.top);
            for s in self.prototypes.iter().filter(|s| !s.is_null()) {
                sys::rtcReleaseScene(*s);
            }
        }
    }
}
