//! Mesh importers: OBJ ([`obj`], via tobj) and glTF 2.0 / GLB ([`gltf`]);
//! instance transforms from a file ([`transforms`]).
//!
//! An import yields validated [`TriangleMesh`]es, each with an optional
//! index into the file's own materials (OBJ `Kd`, glTF base color), grouped
//! into [`ImportedPart`]s with their placements: a glTF mesh used by several
//! nodes is read once and placed at each node's transform, so the scene can
//! instance it rather than copy it. The scene decoder registers the
//! materials and turns an [`ImportError`] into a `SceneError` at the `mesh`
//! node that named the file.
//!
//! Importers are defensive twice: they check what they read (index ranges,
//! accessor bounds, finiteness via [`TriangleMesh::validate`]) and the whole
//! import runs under `catch_unwind`, so a panic deep in a third-party parser
//! on a broken file still becomes an error, not a crash.

pub mod gltf;
pub mod obj;
pub mod transforms;

use std::io::Read;
use std::ops::Range;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use crate::math::{DMat3, DMat4, DVec3};
use crate::scene::material::Material;
use crate::shapes::mesh::{MeshError, TriangleMesh};
use crate::world::Affine32;

/// A material defined by a mesh file.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedMaterial {
    pub name: String,
    pub material: Material,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ImportedMesh {
    pub mesh: TriangleMesh,
    /// Index into [`Imported::materials`].
    pub material: Option<usize>,
}

/// Meshes placed together (a glTF mesh's triangle primitives; all of an
/// OBJ file), with every placement of them in the file.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedPart {
    pub name: String,
    /// Indices into [`Imported::meshes`].
    pub meshes: Range<usize>,
    /// Placements written one by one (glTF nodes), each its composed node
    /// transform in f64, affine and invertible.
    pub placements: Vec<DMat4>,
    /// Placements given in bulk (glTF `EXT_mesh_gpu_instancing`), as the
    /// f32 records a run of instances stores, each invertible.
    pub bulk: Vec<Affine32>,
}

impl ImportedPart {
    /// How many times the part is placed.
    pub fn placement_count(&self) -> usize {
        self.placements.len() + self.bulk.len()
    }
}

/// Everything one file contributes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Imported {
    /// Each mesh once, untransformed.
    pub meshes: Vec<ImportedMesh>,
    pub materials: Vec<ImportedMaterial>,
    pub parts: Vec<ImportedPart>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ImportError {
    #[error("unsupported mesh format `{0}` (expected .obj, .gltf or .glb)")]
    Format(String),
    #[error("{0}")]
    Parse(String),
    #[error("no triangles in the file{0}")]
    NoTriangles(String),
    #[error("mesh `{name}`: {error}")]
    Mesh { name: String, error: MeshError },
    #[error("the importer crashed on this file: {0}")]
    Panic(String),
}

/// Imports a mesh file by its extension and validates every mesh.
pub fn import(path: &Path) -> Result<Imported, ImportError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let load: fn(&Path) -> Result<Imported, ImportError> = match ext.as_str() {
        "obj" => obj::load,
        "gltf" | "glb" => gltf::load,
        _ => return Err(ImportError::Format(ext)),
    };
    let mut imported = catch_unwind(AssertUnwindSafe(|| load(path))).map_err(|p| {
        let msg = p
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        ImportError::Panic(msg)
    })??;
    // Meshes that lose every triangle to validation are refused, not dropped:
    // a silently missing part would be worse than an error.
    for m in &mut imported.meshes {
        m.mesh.validate().map_err(|error| ImportError::Mesh {
            name: m.mesh.name.clone(),
            error,
        })?;
    }
    if imported.meshes.is_empty() {
        return Err(ImportError::NoTriangles(String::new()));
    }
    Ok(imported)
}

/// `mesh` under the affine map `m`: positions mapped (in f64, rounded to
/// f32), normals by the inverse transpose, and the winding flipped where `m`
/// mirrors, so geometric normals keep pointing outward.
pub fn baked(mesh: &TriangleMesh, m: &DMat4) -> Result<TriangleMesh, &'static str> {
    let mut mesh = mesh.clone();
    if *m == DMat4::IDENTITY {
        return Ok(mesh);
    }
    let linear = DMat3::from_mat4(*m);
    let det = linear.determinant();
    if det.abs() < 1e-300 {
        return Err("singular transform");
    }
    let normal_m = linear.inverse().transpose();
    for p in &mut mesh.positions {
        let q = m.transform_point3(DVec3::from_array(p.map(f64::from)));
        *p = q.to_array().map(|c| c as f32);
    }
    if let Some(ns) = &mut mesh.normals {
        for n in ns {
            let q = (normal_m * DVec3::from_array(n.map(f64::from))).normalize_or_zero();
            *n = q.to_array().map(|c| c as f32);
        }
    }
    if det < 0.0 {
        for t in &mut mesh.indices {
            t.swap(1, 2);
        }
    }
    Ok(mesh)
}

/// `[f32; 3]` chunks of a flat array (the trailing partial chunk is dropped;
/// callers check lengths first).
pub(crate) fn triples_f32(flat: &[f32]) -> Vec<[f32; 3]> {
    flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

/// A file's bytes, never more than the size it reports (a device such as
/// `/dev/zero` named by an OBJ's `mtllib` reads as empty, not without end).
pub(crate) fn read_capped(path: &Path) -> std::io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let len = file.metadata()?.len();
    let mut bytes = Vec::new();
    file.take(len).read_to_end(&mut bytes)?;
    Ok(bytes)
}
