//! A closed triangle mesh as a solid, so meshes can be CSG operands.
//!
//! At load time the mesh must be closed and consistently oriented: every
//! undirected edge is used by exactly two triangles, once in each direction
//! (otherwise [`MeshSolid::new`] refuses it, naming an offending edge). The
//! orientation is made outward by the sign of the enclosed volume. Per ray,
//! an obvhs BVH over the triangles yields *all* hits (the same f64 watertight
//! test as everywhere else); a hit is an entry where the ray runs against the
//! outward normal. Point membership counts crossings of a ray from the point.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::Duration;

use glam::Vec3A;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::Ray as BvhRay;
use obvhs::{Boundable, BvhBuildParams};

use crate::math::float::{next_down_f32, next_up_f32};
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::mesh::TriangleMesh;
use crate::shapes::{Crossing, NotSolid, Shape, SurfaceHit};

/// Why a mesh cannot be a solid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolidMeshError {
    #[error("mesh `{mesh}` is not closed: edge {a}-{b} is used by {count} triangle(s), a closed mesh uses every edge twice")]
    Open {
        mesh: String,
        a: u32,
        b: u32,
        count: usize,
    },
    #[error("mesh `{mesh}` is not consistently oriented: edge {a}-{b} runs the same way in two triangles")]
    Orientation { mesh: String, a: u32, b: u32 },
}

struct Tri(obvhs::aabb::Aabb);

impl Boundable for Tri {
    fn aabb(&self) -> obvhs::aabb::Aabb {
        self.0
    }
}

pub struct MeshSolid {
    mesh: Arc<TriangleMesh>,
    bvh: CwBvh,
    bounds: Aabb,
    /// -1 when the file's winding points inward.
    orientation: f64,
}

impl std::fmt::Debug for MeshSolid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeshSolid")
            .field("mesh", &self.mesh.name)
            .field("triangles", &self.mesh.triangle_count())
            .finish()
    }
}

impl MeshSolid {
    pub fn new(mesh: Arc<TriangleMesh>) -> Result<Self, SolidMeshError> {
        // Directed edge counts: closed and consistently oriented means each
        // directed edge once and its reverse once.
        let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
        for t in &mesh.indices {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *edges.entry((a, b)).or_default() += 1;
            }
        }
        for (&(a, b), &n) in &edges {
            if n > 1 {
                return Err(SolidMeshError::Orientation {
                    mesh: mesh.name.clone(),
                    a,
                    b,
                });
            }
            let back = edges.get(&(b, a)).copied().unwrap_or(0);
            if back != 1 {
                return Err(SolidMeshError::Open {
                    mesh: mesh.name.clone(),
                    a: a.min(b),
                    b: a.max(b),
                    count: 1 + back,
                });
            }
        }
        // Signed volume (divergence theorem) gives the winding's sense.
        let volume: f64 = (0..mesh.triangle_count())
            .map(|i| {
                let [a, b, c] = mesh.vertices(i);
                a.dot(b.cross(c))
            })
            .sum();
        let leaves: Vec<Tri> = (0..mesh.triangle_count())
            .map(|i| {
                let (lo, hi) = mesh.triangle_bounds(i).to_bvh_f32();
                Tri(obvhs::aabb::Aabb::new(Vec3A::from(lo), Vec3A::from(hi)))
            })
            .collect();
        let mut time = Duration::ZERO;
        let bvh =
            obvhs::cwbvh::builder::build_cwbvh(&leaves, BvhBuildParams::medium_build(), &mut time);
        let bounds = mesh.bounds();
        Ok(Self {
            mesh,
            bvh,
            bounds,
            orientation: if volume < 0.0 { -1.0 } else { 1.0 },
        })
    }

    /// Every triangle hit along the ray in `[t_min, t_max]`, unsorted.
    fn all_hits(&self, ray: &Ray, t_min: f64, t_max: f64, mut visit: impl FnMut(SurfaceHit)) {
        // Normalised direction: see `accel::bvh::to_bvh_ray`.
        let len = ray.dir.length();
        let bvh_ray = BvhRay::new(
            Vec3A::from(ray.origin.as_vec3()),
            Vec3A::from((ray.dir / len).as_vec3()),
            next_down_f32(t_min * len),
            next_up_f32(t_max * len).next_up(),
        );
        self.bvh.ray_traverse_anyhit(bvh_ray, |_, id| {
            let tri = self.bvh.primitive_indices[id] as usize;
            if let Some(mut h) = self.mesh.intersect_triangle(tri, ray, t_min, t_max) {
                h.normal *= self.orientation;
                h.shading_normal *= self.orientation;
                visit(h);
            }
        });
    }
}

impl Shape for MeshSolid {
    fn kind(&self) -> &'static str {
        "mesh-solid"
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let mut best: Option<SurfaceHit> = None;
        self.all_hits(ray, t_min, t_max, |h| {
            if best.is_none_or(|b| h.t < b.t) {
                best = Some(h);
            }
        });
        best
    }

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        let start = out.len();
        self.all_hits(ray, t_min, t_max, |hit| {
            out.push(Crossing {
                hit,
                entering: hit.normal.dot(ray.dir) < 0.0,
            });
        });
        out[start..].sort_by(|a, b| a.hit.t.total_cmp(&b.hit.t));
        // A ray through a shared edge or vertex hits each adjacent triangle
        // the watertight test assigns it to; equal-t duplicates of the same
        // sense are one crossing.
        let mut i = start + 1;
        while i < out.len() {
            if out[i].hit.t == out[i - 1].hit.t && out[i].entering == out[i - 1].entering {
                out.remove(i);
            } else {
                i += 1;
            }
        }
        Ok(())
    }

    fn contains(&self, p: DVec3) -> Option<bool> {
        // Parity along a fixed, irrational-ish direction (unlikely to run
        // along an edge).
        let ray = Ray::new(p, DVec3::new(0.5773, 0.5774, 0.5775));
        let mut n = 0u32;
        self.all_hits(&ray, 0.0, f64::INFINITY, |_| n += 1);
        Some(n % 2 == 1)
    }

    fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>() + self.mesh.memory_bytes() + self.bvh.nodes.len() * 80
    }
}
