//! Plain Embree pieces shared by the backend and the raw-library benchmark
//! (`bench::bvh::raw_embree`): a triangle geometry over copies of f32
//! buffers, and a ray-hit with no hit yet.

use embree4_sys as sys;

use super::Device;
use crate::accel::AccelError;

/// A native triangle geometry holding copies of `positions` and `indices`,
/// not yet committed.
///
/// # Safety
/// `device` must be alive; the caller commits and releases the geometry.
pub(crate) unsafe fn new_triangles(
    device: &Device,
    positions: &[[f32; 3]],
    indices: &[[u32; 3]],
) -> Result<sys::RTCGeometry, AccelError> {
    let g = sys::rtcNewGeometry(device.raw(), sys::RTCGeometryType::TRIANGLE);
    let vb = sys::rtcSetNewGeometryBuffer(
        g,
        sys::RTCBufferType::VERTEX,
        0,
        sys::RTCFormat::FLOAT3,
        12,
        positions.len(),
    ) as *mut [f32; 3];
    let ib = sys::rtcSetNewGeometryBuffer(
        g,
        sys::RTCBufferType::INDEX,
        0,
        sys::RTCFormat::UINT3,
        12,
        indices.len(),
    ) as *mut [u32; 3];
    if vb.is_null() || ib.is_null() {
        sys::rtcReleaseGeometry(g);
        return Err(device.error_or("cannot allocate mesh buffers"));
    }
    std::ptr::copy_nonoverlapping(positions.as_ptr(), vb, positions.len());
    std::ptr::copy_nonoverlapping(indices.as_ptr(), ib, indices.len());
    Ok(g)
}

/// `ray` with an empty hit record, for `rtcIntersect1`.
pub(crate) fn ray_hit(ray: sys::RTCRay) -> sys::RTCRayHit {
    let none = sys::RTC_INVALID_GEOMETRY_ID;
    sys::RTCRayHit {
        ray,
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
    }
}
