//! Mesh importers: OBJ ([`obj`], via tobj) and glTF 2.0 / GLB ([`gltf`]).
//!
//! An import yields validated [`TriangleMesh`]es, each with an optional
//! index into the file's own materials (OBJ `Kd`, glTF base color). The scene
//! decoder registers those materials and turns an [`ImportError`] into a
//! `SceneError` at the `mesh` node that named the file.
//!
//! Importers are defensive twice: they check what they read (index ranges,
//! accessor bounds, finiteness via [`TriangleMesh::validate`]) and the whole
//! import runs under `catch_unwind`, so a panic deep in a third-party parser
//! on a broken file still becomes an error, not a crash.

pub mod gltf;
pub mod obj;

use std::io::Read;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use crate::scene::material::Material;
use crate::shapes::mesh::{MeshError, TriangleMesh};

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

/// Everything one file contributes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Imported {
    pub meshes: Vec<ImportedMesh>,
    pub materials: Vec<ImportedMaterial>,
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
