//! Embree on its own: one scene of native triangle geometries (one per
//! placed mesh, in world space) with the chosen quality and flags, queried
//! by `rtcIntersect1` / `rtcOccluded1` with no filter functions.

use embree4_sys as sys;

use crate::accel::embree::plain::{new_triangles, ray_hit};
use crate::accel::embree::quality::{build_quality, scene_flags};
use crate::accel::embree::{embree_ray, Device};
use crate::accel::{AccelError, BuildOptions};
use crate::bench::bvh::raw::{RawTracer, WorldMesh};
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
                let g = match new_triangles(&device, &m.positions, &m.indices) {
                    Ok(g) => g,
                    Err(e) => {
                        sys::rtcReleaseScene(scene);
                        return Err(e);
                    }
                };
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

    /// The ray as the backend gives it to Embree.
    fn ray(q: &Query) -> sys::RTCRay {
        embree_ray(&q.ray, q.t_min, q.t_max)
    }
}

impl RawTracer for RawEmbree {
    fn intersect(&self, q: &Query) -> Option<PrimRef> {
        let mut rayhit = ray_hit(Self::ray(q));
        let mut args = sys::rtc_init_intersect_arguments();
        unsafe { sys::rtcIntersect1(self.scene, &mut rayhit, &mut args) };
        let g = rayhit.hit.geomID;
        (g != sys::RTC_INVALID_GEOMETRY_ID).then(|| {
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
