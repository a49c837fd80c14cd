//! Triangles widened by a guard band for Embree's f32 test.
//!
//! Embree finds triangle candidates in f32 (the ray's origin and direction
//! rounded to f32, its own arithmetic); the filter functions decide in f64.
//! Where a ray passes within the f32 rounding of an edge, Embree can offer
//! nothing although the f64 test hits: past an open boundary edge (a leaf's
//! rim) or a silhouette, there is no neighbour whose candidacy could lead
//! the filter to the triangle (the vertex-ring rescue only runs from a
//! candidate). So Embree is given each triangle widened in its plane, every
//! edge moved out by a band `w`; a ray the f64 test hits within a triangle
//! then meets the widened one in f32 as long as the f32 ray lies within `w`
//! of the f64 ray there. The f64 test still decides every candidate, so a
//! wider band never changes a hit that Embree offered before: it can only
//! add candidates, the missing ones among them.
//!
//! The band is [`BAND`] of the mesh's size `R` (its largest coordinate
//! magnitude or its diagonal, whichever is larger): 2^7 f32 ulps of `R`, so
//! rounding the widened vertices to f32 cannot take it back. Embree's f32
//! view of a ray drifts from the f64 ray by, on our estimate (not a proof),
//! a few units of `2^-24` per unit of reach (`|o| + t |d|` plus `R`);
//! [`covers`] allows four times that and so takes the band as sufficient
//! for reaches up to `8 R`:
//! shadow rays, and cameras within a few mesh sizes. Beyond that the
//! filters' ring search still runs as before; the band then covers the
//! typical drift to about `32 R`.
//!
//! Widening needs each triangle's own three vertices (a shared vertex moves
//! differently for each triangle around it): 36 bytes per triangle in
//! Embree's vertex buffer instead of the shared vertices' 12 per vertex.

use embree4_sys as sys;
use glam::DVec3;

use super::device::Device;
use super::plain;
use crate::accel::AccelError;
use crate::math::{Aabb, Ray};

/// The band as a fraction of the mesh's size.
pub const BAND: f64 = 1.0 / 65_536.0;

/// A sharp corner's vertex moves `w / sin(θ/2)` to move both its edges by
/// `w`; beyond this many bands (corners under about 7°) it moves no
/// further, so a sliver does not grow a spike across the mesh (its tip
/// keeps a narrower band).
const MAX_STRETCH: f64 = 16.0;

/// An estimated bound on how far Embree's f32 view of a ray can lie from the f64 ray,
/// per unit of reach (`|o| + t |d|` and the mesh's size, in the mesh's
/// space): the rounding of origin and direction to f32, Embree's instance
/// transform and the f32 differences `v - o` of its test, each a few units
/// of `2^-24`, with a margin of 4.
const F32_DRIFT: f64 = 32.0 / 16_777_216.0;

/// Whether the band `w` of a mesh holds the f32 drift of `ray` (the mesh's
/// space) up to `t`, by the bound [`F32_DRIFT`]: then Embree offers every
/// triangle the f64 test hits there, and a search beyond its candidates
/// adds nothing.
pub fn covers(w: f64, ray: &Ray, t: f64) -> bool {
    let reach = ray.origin.abs().max_element() + 2.0 * t.abs() * ray.dir.length() + w / BAND;
    F32_DRIFT * reach <= w
}

/// The band width for a mesh with these bounds.
pub fn band_width(bounds: &Aabb) -> f64 {
    if bounds.is_empty() {
        return 0.0;
    }
    let size =
        (bounds.min.abs().max(bounds.max.abs()).max_element()).max(bounds.diagonal().length());
    if size.is_finite() {
        BAND * size
    } else {
        0.0
    }
}

/// Triangle `(a, b, c)` with each edge moved out by `w` in its plane; a
/// triangle without area (never hit by the f64 test) stays as it is.
pub fn widen(tri: [DVec3; 3], w: f64) -> [DVec3; 3] {
    let [a, b, c] = tri;
    let area2 = (b - a).cross(c - a).length();
    if !(area2 > 0.0 && area2.is_finite()) || w <= 0.0 {
        return tri;
    }
    let mut out = tri;
    for i in 0..3 {
        let p = tri[i];
        let (Some(u), Some(v)) = (
            (tri[(i + 1) % 3] - p).try_normalize(),
            (tri[(i + 2) % 3] - p).try_normalize(),
        ) else {
            return tri;
        };
        // The inward bisector, and sin(θ/2) from cos θ = u·v.
        let Some(inward) = (u + v).try_normalize() else {
            return tri;
        };
        let sin_half = (0.5 * (1.0 - u.dot(v))).max(0.0).sqrt();
        let reach = if sin_half * MAX_STRETCH > 1.0 {
            w / sin_half
        } else {
            w * MAX_STRETCH
        };
        out[i] = p - inward * reach;
    }
    out
}

/// A native triangle geometry of the mesh's triangles widened by `w` (see
/// the module notes), one vertex triple per triangle, not yet committed.
///
/// # Safety
/// `device` must be alive; the caller commits and releases the geometry.
pub(crate) unsafe fn new_widened_triangles(
    device: &Device,
    positions: &[[f32; 3]],
    indices: &[[u32; 3]],
    w: f64,
) -> Result<sys::RTCGeometry, AccelError> {
    let n = indices.len();
    if n.checked_mul(3).is_none_or(|v| v > u32::MAX as usize) {
        return Err(AccelError::Embree(format!(
            "a mesh of {n} triangles is too large for one widened Embree geometry"
        )));
    }
    let b = plain::new_triangle_buffers(device, 3 * n, n)?;
    let vertex = |i: u32| DVec3::from(positions[i as usize].map(f64::from));
    for (k, tri) in indices.iter().enumerate() {
        let wide = widen(tri.map(vertex), w);
        for (j, p) in wide.iter().enumerate() {
            b.vertices[3 * k + j] = p.as_vec3().to_array();
        }
        let first = 3 * k as u32;
        b.triangles[k] = [first, first + 1, first + 2];
    }
    Ok(b.geometry)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each widened edge lies `w` outside the original one, parallel to it,
    /// for corners above the stretch limit; the triangle stays in its plane.
    #[test]
    fn every_edge_moves_out_by_the_band() {
        let tri = [
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(2.0, 0.1, 1.0),
            DVec3::new(0.7, 1.5, 1.0),
        ];
        let w = 1e-3;
        let wide = widen(tri, w);
        let centroid = (tri[0] + tri[1] + tri[2]) / 3.0;
        for i in 0..3 {
            let (p, q) = (tri[i], tri[(i + 1) % 3]);
            let (p2, q2) = (wide[i], wide[(i + 1) % 3]);
            let e = (q - p).normalize();
            // The outward normal of the edge within the plane z = 1.
            let mut out = DVec3::new(e.y, -e.x, 0.0);
            if out.dot(centroid - p) > 0.0 {
                out = -out;
            }
            for x in [p2, q2] {
                assert!(((x - p).dot(out) - w).abs() < 1e-12, "edge {i}");
                assert!((x.z - 1.0).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn a_triangle_without_area_stays() {
        let line = [DVec3::ZERO, DVec3::X, DVec3::X * 2.0];
        assert_eq!(widen(line, 1e-3), line);
        let point = [DVec3::ONE; 3];
        assert_eq!(widen(point, 1e-3), point);
    }

    /// A sliver's sharp corner moves at most `MAX_STRETCH` bands.
    #[test]
    fn a_sliver_grows_no_spike() {
        let tri = [
            DVec3::ZERO,
            DVec3::new(1.0, 1e-6, 0.0),
            DVec3::new(1.0, -1e-6, 0.0),
        ];
        let w = 1e-3;
        let wide = widen(tri, w);
        assert!((wide[0] - tri[0]).length() <= MAX_STRETCH * w * (1.0 + 1e-12));
    }
}
