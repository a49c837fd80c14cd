//! Indexed triangle meshes. Vertices are stored in f32 because that is what
//! Embree's native triangle geometry reads; both backends convert the same f32
//! values to f64, so they intersect exactly the same triangles.
//!
//! The per-triangle test is the watertight one of Woop, Benthin & Wald (JCGT
//! 2013) in f64, as in pbrt-v4: the ray is sheared to +z, edge functions are
//! evaluated on the transformed vertices, and a ray through a shared edge hits
//! one of the two triangles, never neither.

use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::SurfaceHit;

#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    pub name: String,
    pub positions: Vec<[f32; 3]>,
    pub indices: Vec<[u32; 3]>,
    /// Per-vertex normals for smooth shading, if the file had them.
    pub normals: Option<Vec<[f32; 3]>>,
    /// Per-vertex texture coordinates (`v` up, as OBJ writes them), if the
    /// file had them: read only by image pigments, after the hit.
    pub texcoords: Option<Vec<[f32; 2]>>,
}

/// Why a mesh was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error("mesh has no triangles")]
    Empty,
    #[error("vertex {0} is not finite")]
    NonFinite(usize),
    #[error("triangle {tri} uses vertex {index} but there are only {count}")]
    IndexOutOfRange {
        tri: usize,
        index: u32,
        count: usize,
    },
    #[error("{0} normals for {1} vertices")]
    NormalCount(usize, usize),
    #[error("{0} texture coordinates for {1} vertices")]
    TexcoordCount(usize, usize),
    #[error("mesh is too large: {0} triangles (limit {1})")]
    TooLarge(usize, usize),
}

/// Embree indexes with 32-bit ids; beyond this use instancing.
pub const MAX_TRIANGLES: usize = 1 << 30;

/// An f32 vertex (as stored) in f64, exactly.
#[inline]
pub fn v3(p: [f32; 3]) -> DVec3 {
    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
}

impl TriangleMesh {
    /// Checks indices, finiteness and sizes; drops degenerate (zero-area)
    /// triangles, which no intersector can hit, and returns how many it dropped.
    pub fn validate(&mut self) -> Result<usize, MeshError> {
        if self.indices.len() > MAX_TRIANGLES {
            return Err(MeshError::TooLarge(self.indices.len(), MAX_TRIANGLES));
        }
        if let Some(i) = self
            .positions
            .iter()
            .position(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(MeshError::NonFinite(i));
        }
        let count = self.positions.len();
        for (tri, idx) in self.indices.iter().enumerate() {
            if let Some(&index) = idx.iter().find(|&&i| i as usize >= count) {
                return Err(MeshError::IndexOutOfRange { tri, index, count });
            }
        }
        if let Some(n) = &self.normals {
            if n.len() != count {
                return Err(MeshError::NormalCount(n.len(), count));
            }
        }
        if let Some(t) = &self.texcoords {
            if t.len() != count {
                return Err(MeshError::TexcoordCount(t.len(), count));
            }
            if let Some(i) = t.iter().position(|c| !c.iter().all(|v| v.is_finite())) {
                return Err(MeshError::NonFinite(i));
            }
        }
        let before = self.indices.len();
        let positions = &self.positions;
        self.indices.retain(|t| {
            let (a, b, c) = (
                v3(positions[t[0] as usize]),
                v3(positions[t[1] as usize]),
                v3(positions[t[2] as usize]),
            );
            (b - a).cross(c - a).length_squared() > 0.0
        });
        if self.indices.is_empty() {
            return Err(MeshError::Empty);
        }
        Ok(before - self.indices.len())
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    pub fn vertices(&self, tri: usize) -> [DVec3; 3] {
        let t = self.indices[tri];
        [
            v3(self.positions[t[0] as usize]),
            v3(self.positions[t[1] as usize]),
            v3(self.positions[t[2] as usize]),
        ]
    }

    pub fn triangle_bounds(&self, tri: usize) -> Aabb {
        Aabb::from_points(self.vertices(tri))
    }

    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(self.positions.iter().map(|&p| v3(p)))
    }

    pub fn memory_bytes(&self) -> usize {
        self.positions.len() * 12
            + self.indices.len() * 12
            + self.normals.as_ref().map_or(0, |n| n.len() * 12)
            + self.texcoords.as_ref().map_or(0, |t| t.len() * 8)
    }

    /// The texture coordinates at the point `p` of triangle `tri`,
    /// interpolated by its barycentric coordinates (of `p` projected onto
    /// the triangle's plane, solved from the normal equations of
    /// `p - p0 = b1 e1 + b2 e2`); `None` without texture coordinates.
    pub fn uv(&self, tri: usize, p: DVec3) -> Option<[f64; 2]> {
        let t = self.texcoords.as_ref()?;
        let [p0, p1, p2] = self.vertices(tri);
        let (e1, e2, d) = (p1 - p0, p2 - p0, p - p0);
        let (a, b, c) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let (r1, r2) = (d.dot(e1), d.dot(e2));
        let det = a * c - b * b;
        if det <= 0.0 {
            return None;
        }
        let b1 = (c * r1 - b * r2) / det;
        let b2 = (a * r2 - b * r1) / det;
        let b0 = 1.0 - b1 - b2;
        let idx = self.indices[tri];
        let [t0, t1, t2] = idx.map(|i| t[i as usize].map(f64::from));
        Some([
            b0 * t0[0] + b1 * t1[0] + b2 * t2[0],
            b0 * t0[1] + b1 * t1[1] + b2 * t2[1],
        ])
    }

    /// Watertight ray-triangle test in f64 (see module docs).
    pub fn intersect_triangle(
        &self,
        tri: usize,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
    ) -> Option<SurfaceHit> {
        let p = self.vertices(tri);
        let hit = watertight_triangle(p, ray, t_min, t_max)?;
        let normals = self.normals.as_ref().map(|ns| {
            let idx = self.indices[tri];
            idx.map(|i| v3(ns[i as usize]))
        });
        Some(hit.surface_hit(p, normals))
    }
}

/// Where a ray crosses one triangle: the parameter, the barycentric
/// coordinates of the crossing, and nothing else, so that every caller
/// (a mesh, a terrain cell) finishes the hit the same way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleCrossing {
    pub t: f64,
    pub barycentric: [f64; 3],
}

impl TriangleCrossing {
    /// The hit of triangle `p` at this crossing: geometric normal
    /// `(p1 - p0) x (p2 - p0)`, shading normal interpolated from the vertex
    /// normals (kept on the geometric side), error bound from the
    /// barycentric point.
    #[inline]
    pub fn surface_hit(&self, p: [DVec3; 3], normals: Option<[DVec3; 3]>) -> SurfaceHit {
        let [p0, p1, p2] = p;
        let [b0, b1, b2] = self.barycentric;
        let n = (p1 - p0).cross(p2 - p0);
        let shading = match normals {
            Some([n0, n1, n2]) => {
                let s = (b0 * n0 + b1 * n1 + b2 * n2).try_normalize().unwrap_or(n);
                if s.dot(n) < 0.0 {
                    -s
                } else {
                    s
                }
            }
            None => n,
        };
        let p_abs = (b0 * p0).abs() + (b1 * p1).abs() + (b2 * p2).abs();
        SurfaceHit {
            t: self.t,
            normal: n,
            shading_normal: shading,
            error: gamma(7) * p_abs.max_element(),
            part: 0,
        }
    }
}

/// The watertight ray-triangle test in f64 (see module docs) of the
/// triangle `[p0, p1, p2]`, for `t_min <= t <= t_max`.
#[inline]
pub fn watertight_triangle(
    [p0, p1, p2]: [DVec3; 3],
    ray: &Ray,
    t_min: f64,
    t_max: f64,
) -> Option<TriangleCrossing> {
    let d = ray.dir;
    // Permute so that the largest |d| component is z.
    let kz = d.abs().max_position();
    let kx = if kz == 2 { 0 } else { kz + 1 };
    let ky = if kx == 2 { 0 } else { kx + 1 };
    let perm = |v: DVec3| DVec3::new(v[kx], v[ky], v[kz]);
    let dp = perm(d);
    let mut a = perm(p0 - ray.origin);
    let mut b = perm(p1 - ray.origin);
    let mut c = perm(p2 - ray.origin);
    let (sx, sy, sz) = (-dp.x / dp.z, -dp.y / dp.z, 1.0 / dp.z);
    a.x += sx * a.z;
    a.y += sy * a.z;
    b.x += sx * b.z;
    b.y += sy * b.z;
    c.x += sx * c.z;
    c.y += sy * c.z;
    let e0 = b.x * c.y - b.y * c.x;
    let e1 = c.x * a.y - c.y * a.x;
    let e2 = a.x * b.y - a.y * b.x;
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return None;
    }
    a.z *= sz;
    b.z *= sz;
    c.z *= sz;
    let t_scaled = e0 * a.z + e1 * b.z + e2 * c.z;
    // Range test before the division, with the sign of det.
    if det < 0.0 && (t_scaled > t_min * det || t_scaled < t_max * det) {
        return None;
    }
    if det > 0.0 && (t_scaled < t_min * det || t_scaled > t_max * det) {
        return None;
    }
    let inv_det = 1.0 / det;
    let t = t_scaled * inv_det;
    // pbrt-v4's conservative bound that t > 0 with the rounding of every
    // step; below it the hit may be behind the origin.
    let max_z = DVec3::new(a.z, b.z, c.z).abs().max_element();
    let delta_z = gamma(3) * max_z;
    let max_x = DVec3::new(a.x, b.x, c.x).abs().max_element();
    let max_y = DVec3::new(a.y, b.y, c.y).abs().max_element();
    let delta_x = gamma(5) * (max_x + max_z);
    let delta_y = gamma(5) * (max_y + max_z);
    let delta_e = 2.0 * (gamma(2) * max_x * max_y + delta_y * max_x + delta_x * max_y);
    let max_e = DVec3::new(e0, e1, e2).abs().max_element();
    let delta_t =
        3.0 * (gamma(3) * max_e * max_z + delta_e * max_z + delta_z * max_e) * inv_det.abs();
    if t <= delta_t && t_min >= 0.0 {
        return None;
    }
    Some(TriangleCrossing {
        t,
        barycentric: [e0 * inv_det, e1 * inv_det, e2 * inv_det],
    })
}

/// For each vertex of a mesh, the triangles that use it (compressed rows):
/// the candidates a ray may really hit when an f32 test offered a
/// neighbouring triangle of that vertex's fan that the f64 test rejects.
#[derive(Clone, Debug, Default)]
pub struct VertexRing {
    /// Row `v` is `triangles[start[v]..start[v + 1]]`.
    start: Vec<u32>,
    triangles: Vec<u32>,
}

impl VertexRing {
    pub fn new(mesh: &TriangleMesh) -> Self {
        let mut start = vec![0u32; mesh.positions.len() + 1];
        for t in &mesh.indices {
            for &v in t {
                start[v as usize + 1] += 1;
            }
        }
        for v in 1..start.len() {
            start[v] += start[v - 1];
        }
        let mut fill = start.clone();
        let mut triangles = vec![0u32; mesh.indices.len() * 3];
        for (ti, t) in mesh.indices.iter().enumerate() {
            for &v in t {
                triangles[fill[v as usize] as usize] = ti as u32;
                fill[v as usize] += 1;
            }
        }
        Self { start, triangles }
    }

    /// The triangles sharing a vertex with `tri` (itself included, and a
    /// triangle once per shared vertex).
    pub fn around(&self, mesh: &TriangleMesh, tri: usize) -> impl Iterator<Item = usize> + '_ {
        let [a, b, c] = mesh.indices[tri];
        [a, b, c].into_iter().flat_map(move |v| {
            let (s, e) = (self.start[v as usize], self.start[v as usize + 1]);
            self.triangles[s as usize..e as usize]
                .iter()
                .map(|&t| t as usize)
        })
    }

    pub fn memory_bytes(&self) -> usize {
        (self.start.len() + self.triangles.len()) * 4
    }
}
