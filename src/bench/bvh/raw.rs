//! Raw library traversal: the world's triangles, moved into world space,
//! handed straight to the library with its own f32 triangle test (Embree's
//! `rtcIntersect1` / `rtcOccluded1` on a plain triangle scene, obvhs's
//! traversal with its Möller–Trumbore test), no filter functions, no f64
//! confirmation, no instance step. Set beside the renderer's `Accel` on the
//! same rays, the rates give the renderer's overhead as a ratio.

use glam::Vec3A;
use obvhs::triangle::Triangle;

use crate::bench::bvh::rays::Query;
use crate::world::{GeometryKind, PrimRef, World};

/// The answers the raw traversals give: the triangle hit, or whether the
/// segment is blocked.
pub trait RawTracer: Send + Sync {
    fn intersect(&self, q: &Query) -> Option<PrimRef>;
    fn occluded(&self, q: &Query) -> bool;
    /// Bytes of the structure and its triangle copies.
    fn memory_bytes(&self) -> usize;
}

/// One mesh of the world in world space: the instance and geometry it
/// came from, its f32 vertices and triangles.
pub struct WorldMesh {
    pub instance: u32,
    pub geometry: u32,
    pub positions: Vec<[f32; 3]>,
    pub indices: Vec<[u32; 3]>,
}

/// Every placed mesh of the world in world space, or `None` when the world
/// has other geometry (user geometry has no raw library path).
pub fn world_meshes(world: &World) -> Option<Vec<WorldMesh>> {
    let mut out = Vec::new();
    for (ii, inst) in world.instances.iter().enumerate() {
        let proto = &world.prototypes[inst.prototype as usize];
        for (gi, g) in proto.geometries.iter().enumerate() {
            let GeometryKind::Mesh(mesh) = &g.kind else {
                return None;
            };
            let positions = mesh
                .positions
                .iter()
                .map(|p| {
                    let w = inst.transform.point(glam::DVec3::new(
                        p[0] as f64,
                        p[1] as f64,
                        p[2] as f64,
                    ));
                    [w.x as f32, w.y as f32, w.z as f32]
                })
                .collect();
            out.push(WorldMesh {
                instance: ii as u32,
                geometry: gi as u32,
                positions,
                indices: mesh.indices.clone(),
            });
        }
    }
    Some(out)
}

/// The meshes as obvhs triangles, with the primitive each one is.
pub fn triangles(meshes: &[WorldMesh]) -> (Vec<Triangle>, Vec<PrimRef>) {
    let mut tris = Vec::new();
    let mut refs = Vec::new();
    for m in meshes {
        for (k, t) in m.indices.iter().enumerate() {
            let v = |i: u32| Vec3A::from(m.positions[i as usize]);
            tris.push(Triangle {
                v0: v(t[0]),
                v1: v(t[1]),
                v2: v(t[2]),
            });
            refs.push(PrimRef {
                instance: m.instance,
                geometry: m.geometry,
                prim: k as u32,
            });
        }
    }
    (tris, refs)
}

/// The f32 segment of a query, clamped to what f32 can hold.
pub fn f32_range(q: &Query) -> (f32, f32) {
    (q.t_min as f32, q.t_max.min(f32::MAX as f64) as f32)
}
