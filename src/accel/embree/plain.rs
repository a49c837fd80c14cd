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
    let b = new_triangle_buffers(device, positions.len(), indices.len())?;
    b.vertices.copy_from_slice(positions);
    b.triangles.copy_from_slice(indices);
    Ok(b.geometry)
}

/// A new triangle geometry and its buffers, to be filled.
pub(crate) struct TriangleBuffers<'g> {
    pub geometry: sys::RTCGeometry,
    pub vertices: &'g mut [[f32; 3]],
    pub triangles: &'g mut [[u32; 3]],
}

/// A native triangle geometry with Embree's own buffers for `vertices`
/// vertices and `triangles` index triples, for the caller to fill; not
/// yet committed.
///
/// # Safety
/// `device` must be alive; the caller commits and releases the geometry,
/// and uses the buffers only while the geometry lives.
pub(crate) unsafe fn new_triangle_buffers<'g>(
    device: &Device,
    vertices: usize,
    triangles: usize,
) -> Result<TriangleBuffers<'g>, AccelError> {
    let g = sys::rtcNewGeometry(device.raw(), sys::RTCGeometryType::TRIANGLE);
    let vb = sys::rtcSetNewGeometryBuffer(
        g,
        sys::RTCBufferType::VERTEX,
        0,
        sys::RTCFormat::FLOAT3,
        12,
        vertices,
    ) as *mut [f32; 3];
    let ib = sys::rtcSetNewGeometryBuffer(
        g,
        sys::RTCBufferType::INDEX,
        0,
        sys::RTCFormat::UINT3,
        12,
        triangles,
    ) as *mut [u32; 3];
    if vb.is_null() || ib.is_null() {
        sys::rtcReleaseGeometry(g);
        return Err(device.error_or("cannot allocate mesh buffers"));
    }
    Ok(TriangleBuffers {
        geometry: g,
        vertices: std::slice::from_raw_parts_mut(vb, vertices),
        triangles: std::slice::from_raw_parts_mut(ib, triangles),
    })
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
