//! Embree on its own: one scene of native triangle geometries (one per
//! placed mesh, in world space) with the chosen quality and flags, queried
//! by `rtcIntersect1` / `rtcOccluded1` with no filter functions.

use embree4_sys as sys;

use crate::accel::embree::quality::{build_quality, scene_flags};
use crate::accel::embree::Device;
use crate::accel::{AccelError, BuildOptions};
use crate::bench::bvh::raw::{f32_range, RawTracer, WorldMesh};
use crate::bench::bvh::rays::Query;
use crate::world::PrimRef;

pub struct RawEmbree {
    device: Device,
    scene: sys::RTCScene,
    /// (instance, geometry) of each Embree geometry ID.
    ids: Vec<(u32, u32)>,
}

// A committed Embree scene may be queried from many threads.
unsafe impl Send for RawEmbree {}
unsafe impl Sync for RawEmbree {}

impl RawEmbree {
    pub fn build(meshes: &[WorldMesh], options: &BuildOptions) -> Result<Self, AccelError> {
        let device = Device::new()?;
        let mut ids = Vec::with_capacity(meshes.len());
        // SAFETY: the handles come from `device`; the scene is released by
        // `Drop`, the geometries with it; the buffers are Embree's own.
        unsafe {
            let scene = sys::rtcNewScene(device.raw());
            sys::rtcSetSceneFlags(scene, scene_flags(options));
            sys::rtcSetSceneBuildQuality(scene, build_quality(options.embree_quality));
            for m in meshes {
                let g = sys::rtcNewGeometry(device.raw(), sys::RTCGeometryType::TRIANGLE);
                let vb = sys::rtcSetNewGeometryBuffer(
                    g,
                    sys::RTCBufferType::VERTEX,
                    0,
                    sys::RTCFormat::FLOAT3,
                    12,
                    m.positions.len(),
                ) as *mut [f32; 3];
                let ib = sys::rtcSetNewGeometryBuffer(
                    g,
                    sys::RTCBufferType::INDEX,
                    0,
                    sys::RTCFormat::UINT3,
                    12,
                    m.indices.len(),
                ) as *mut [u32; 3];
                if vb.is_null() || ib.is_null() {
                    sys::rtcReleaseGeometry(g);
                    sys::rtcReleaseScene(scene);
                    return Err(device.error_or("cannot allocate mesh buffers"));
                }
                std::ptr::copy_nonoverlapping(m.positions.as_ptr(), vb, m.positions.len());
                std::ptr::copy_nonoverlapping(m.indices.as_ptr(), ib, m.indices.len());
                sys::rtcCommitGeometry(g);
                sys::rtcAttachGeometryByID(scene, g, ids.len() as u32);
                sys::rtcReleaseGeometry(g);
                ids.push((m.instance, m.geometry));
            }
            sys::rtcCommitScene(scene);
            if let Some(e) = device.take_error() {
                sys::rtcReleaseScene(scene);
                return Err(AccelError::Embree(e));
            }
            Ok(Self { device, scene, ids })
        }
    }

    fn ray(q: &Query) -> sys::RTCRay {
        let (tnear, tfar) = f32_range(q);
        sys::RTCRay {
            org_x: q.ray.origin.x as f32,
            org_y: q.ray.origin.y as f32,
            org_z: q.ray.origin.z as f32,
            tnear,
            dir_x: q.ray.dir.x as f32,
            dir_y: q.ray.dir.y as f32,
            dir_z: q.ray.dir.z as f32,
            time: 0.0,
            tfar,
            mask: u32::MAX,
            id: 0,
            flags: 0,
        }
    }
}

impl RawTracer for RawEmbree {
    fn intersect(&self, q: &Query) -> Option<PrimRef> {
        let none = sys::RTC_INVALID_GEOMETRY_ID;
        let mut rayhit = sys::RTCRayHit {
            ray: Self::ray(q),
            hit: sys::RTCHit {
                Ng_x: 0.0,
                Ng_y: 0.0,
                Ng_z: 0.0,
                u: 0.0,
                v: 0.0,
                primID: none,
                geomID: none,
                instID: [none],
                instPrimID: [none],
            },
        };
        let mut args = sys::rtc_init_intersect_arguments();
        unsafe { sys::rtcIntersect1(self.scene, &mut rayhit, &mut args) };
        let g = rayhit.hit.geomID;
        (g != none).then(|| {
            let (instance, geometry) = self.ids[g as usize];
            PrimRef {
                instance,
                geometry,
                prim: rayhit.hit.primID,
            }
        })
    }

    fn occluded(&self, q: &Query) -> bool {
        let mut r = Self::ray(q);
        let mut args = sys::rtc_init_occluded_arguments();
        unsafe { sys::rtcOccluded1(self.scene, &mut r, &mut args) };
        r.tfar == f32::NEG_INFINITY
    }

    fn memory_bytes(&self) -> usize {
        self.device.allocated_bytes()
    }
}

impl Drop for RawEmbree {
    fn drop(&mut self) {
        unsafe { sys::rtcReleaseScene(self.scene) };
    }
}
