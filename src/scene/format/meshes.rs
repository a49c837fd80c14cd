//! Mesh files in a scene: what a `mesh` node contributes to the object that
//! holds it.
//!
//! An import ([`crate::scene::import`]) gives each part of the file (a glTF
//! mesh, a whole OBJ) once, with its placements. A part placed once is baked
//! into the holding object's own geometry: the transformed copy costs what
//! the untransformed mesh would, and the object needs no instance for it. A
//! part placed more than once becomes one prototype placed by instances
//! inside the holding object, so a glTF whose nodes reuse a mesh (2^18 times
//! for a node graph 18 levels deep) costs one instance record per use, not a
//! copy of the mesh.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use glam::{DAffine3, DMat4};

use crate::math::Transform;
use crate::scene::import::{self, Imported, ImportedMaterial};
use crate::shapes::mesh::{TriangleMesh, MAX_TRIANGLES};
use crate::world::Affine32;

/// A mesh with an index into the file's own materials.
pub type OwnMesh = (Arc<TriangleMesh>, Option<usize>);

/// A part of a mesh file placed more than once.
pub struct InstancedPart {
    pub name: String,
    pub meshes: Vec<OwnMesh>,
    /// Placements in f64, one instance each.
    pub one: Vec<Transform>,
    /// Placements as f32 records, one run.
    pub bulk: Vec<Affine32>,
}

impl InstancedPart {
    pub fn placement_count(&self) -> usize {
        self.one.len() + self.bulk.len()
    }
}

/// A mesh file as imported, kept across decodes (module docs).
pub struct MeshImport {
    /// Parts placed once, transformed into place, in the file's order.
    pub baked: Vec<OwnMesh>,
    pub instanced: Vec<Arc<InstancedPart>>,
    pub materials: Vec<ImportedMaterial>,
}

/// Mesh files imported once per scene file, by path.
pub type MeshCache = HashMap<PathBuf, Arc<MeshImport>>;

impl MeshImport {
    pub fn new(imported: Imported) -> Result<Self, String> {
        let meshes: Vec<OwnMesh> = imported
            .meshes
            .into_iter()
            .map(|m| (Arc::new(m.mesh), m.material))
            .collect();
        let mut baked = Vec::new();
        let mut instanced = Vec::new();
        for part in imported.parts {
            let own = &meshes[part.meshes.clone()];
            match (part.placements.as_slice(), part.bulk.is_empty()) {
                ([m], true) => {
                    for (mesh, material) in own {
                        baked.push((bake(mesh, m, &part.name)?, *material));
                    }
                }
                (placements, _) => instanced.push(Arc::new(InstancedPart {
                    name: part.name.clone(),
                    meshes: own.to_vec(),
                    one: placements
                        .iter()
                        .map(|m| {
                            Transform::from_affine(DAffine3::from_mat4(*m))
                                .ok_or_else(|| format!("part `{}`: singular transform", part.name))
                        })
                        .collect::<Result<_, _>>()?,
                    bulk: part.bulk,
                })),
            }
        }
        Ok(Self {
            baked,
            instanced,
            materials: imported.materials,
        })
    }

    /// Every placement of every part as a transformed copy, in one list:
    /// the file as one solid.
    pub fn copies(&self) -> Result<Vec<OwnMesh>, String> {
        let triangles = |meshes: &[OwnMesh]| -> u128 {
            meshes.iter().map(|(m, _)| m.indices.len() as u128).sum()
        };
        let total = triangles(&self.baked)
            + self
                .instanced
                .iter()
                .map(|p| triangles(&p.meshes) * p.placement_count() as u128)
                .sum::<u128>();
        if total > MAX_TRIANGLES as u128 {
            return Err(format!(
                "as one solid the file's placed copies have {total} triangles; at most {MAX_TRIANGLES}"
            ));
        }
        let mut out = self.baked.clone();
        for part in &self.instanced {
            let matrices = part
                .one
                .iter()
                .map(|t| DMat4::from(t.m))
                .chain(part.bulk.iter().map(|a| DMat4::from(a.affine())));
            for m in matrices {
                for (mesh, material) in &part.meshes {
                    out.push((bake(mesh, &m, &part.name)?, *material));
                }
            }
        }
        Ok(out)
    }
}

/// `mesh` under `m`, shared rather than copied when `m` is the identity.
fn bake(mesh: &Arc<TriangleMesh>, m: &DMat4, part: &str) -> Result<Arc<TriangleMesh>, String> {
    if *m == DMat4::IDENTITY {
        return Ok(mesh.clone());
    }
    import::baked(mesh, m)
        .map(Arc::new)
        .map_err(|e| format!("part `{part}`: {e}"))
}

/// A mesh file with this decode's material ids (a decode starts from an
/// empty material list, so ids from another decode would point past it).
pub struct MeshFile {
    pub import: Arc<MeshImport>,
    pub ids: Vec<u32>,
}

impl MeshFile {
    /// This decode's id of a file material.
    pub fn material(&self, own: Option<usize>) -> Option<u32> {
        own.and_then(|i| self.ids.get(i).copied())
    }
}
