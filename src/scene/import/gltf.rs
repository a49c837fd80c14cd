//! glTF 2.0 (`.gltf` with external or embedded buffers, and binary `.glb`).
//!
//! The default scene (else the first) is walked from its root nodes; each
//! node's transform is composed with its parents' and **baked into the
//! vertices** of a copy of every triangle primitive of its mesh. Baking keeps
//! a glTF file usable anywhere a mesh is (inside an `object` next to spheres,
//! under an instance transform) with no second level of instancing; a mesh
//! used by several nodes is copied once per node. Mirroring transforms flip
//! the winding back so geometric normals keep pointing outward.
//!
//! Only triangle primitives are read; others (points, lines, strips, fans) are
//! skipped, and a file with nothing else is refused. Images are never decoded
//! (`import_buffers`, not `import`): only the base color factor is used.
//! Every accessor is bounds-checked before the gltf reader touches it, since
//! the reader slices with unchecked arithmetic.

use std::collections::HashMap;
use std::path::Path;

use ::gltf::accessor::{DataType, Dimensions};
use ::gltf::mesh::Mode;
use ::gltf::{Accessor, Node};

use super::{ImportError, Imported, ImportedMaterial, ImportedMesh};
use crate::math::{DMat3, DMat4, DVec3};
use crate::scene::material::Material;
use crate::shapes::mesh::TriangleMesh;

/// Deepest node hierarchy accepted, and most node visits (a DAG that reuses
/// nodes could otherwise expand exponentially).
const MAX_DEPTH: usize = 256;
const MAX_VISITS: usize = 1 << 20;

fn parse_error(e: impl std::fmt::Display) -> ImportError {
    ImportError::Parse(format!("glTF: {e}"))
}

pub fn load(path: &Path) -> Result<Imported, ImportError> {
    let file = ::gltf::Gltf::open(path)
        .map_err(|e| version_error(path).unwrap_or_else(|| parse_error(e)))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let buffers = ::gltf::import_buffers(&file.document, Some(base), file.blob.clone())
        .map_err(|e| parse_error(format!("cannot load its buffers: {e}")))?;
    let doc = &file.document;
    let scene = doc
        .default_scene()
        .or_else(|| doc.scenes().next())
        .ok_or_else(|| parse_error("the file has no scene"))?;
    let mut walk = Walk {
        buffers: buffers.iter().map(|b| &b.0[..]).collect(),
        out: Imported::default(),
        materials: HashMap::new(),
        skipped: Vec::new(),
        stack: Vec::new(),
        visits: 0,
    };
    for node in scene.nodes() {
        walk.node(&node, DMat4::IDENTITY)?;
    }
    if walk.out.meshes.is_empty() {
        let note = if walk.skipped.is_empty() {
            String::new()
        } else {
            format!(" (skipped primitives of mode {})", walk.skipped.join(", "))
        };
        return Err(ImportError::NoTriangles(note));
    }
    Ok(walk.out)
}

/// Why a file the gltf reader refused is not glTF 2.0, when it is not: its
/// GLB header version or its `asset.version`, or the dictionaries glTF 1.0
/// has where 2.0 has arrays (the reader's own message is then about JSON
/// types).
fn version_error(path: &Path) -> Option<ImportError> {
    let bytes = super::read_capped(path).ok()?;
    let unsupported =
        |v: &str| parse_error(format!("unsupported glTF version {v} (only 2.0 is read)"));
    if let Some(header) = bytes.strip_prefix(b"glTF") {
        let version = u32::from_le_bytes(header.get(..4)?.try_into().ok()?);
        return (version != 2).then(|| unsupported(&version.to_string()));
    }
    let json: serde_json::Value = serde_json::from_slice(&bytes).ok()?;
    match json.pointer("/asset/version").and_then(|v| v.as_str()) {
        Some(v) if !v.starts_with("2.") => Some(unsupported(v)),
        Some(_) => None,
        None => ["accessors", "meshes", "nodes"]
            .iter()
            .any(|k| json.get(k).is_some_and(|v| v.is_object()))
            .then(|| unsupported("1.0")),
    }
}

struct Walk<'b> {
    buffers: Vec<&'b [u8]>,
    out: Imported,
    /// glTF material index → index in `out.materials`.
    materials: HashMap<usize, usize>,
    skipped: Vec<String>,
    /// Nodes on the path from the root, to detect cycles.
    stack: Vec<usize>,
    visits: usize,
}

impl Walk<'_> {
    fn node(&mut self, node: &Node, parent: DMat4) -> Result<(), ImportError> {
        let i = node.index();
        if self.stack.contains(&i) {
            return Err(parse_error(format!("node {i} is its own ancestor")));
        }
        if self.stack.len() >= MAX_DEPTH || self.visits >= MAX_VISITS {
            return Err(parse_error("node hierarchy is too deep or too large"));
        }
        self.visits += 1;
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let m = parent * local;
        if !m.is_finite() {
            return Err(parse_error(format!("node {i} has a non-finite transform")));
        }
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                if prim.mode() != Mode::Triangles {
                    self.skipped.push(format!("{:?}", prim.mode()));
                    continue;
                }
                let name = format!(
                    "{}#{}",
                    mesh.name()
                        .map_or_else(|| format!("mesh {}", mesh.index()), String::from),
                    prim.index()
                );
                let mut tri = self.primitive(&prim, &name)?;
                bake(&mut tri, &m).map_err(|e| parse_error(format!("node {i}: {e}")))?;
                let material = self.material(&prim.material());
                self.out.meshes.push(ImportedMesh {
                    mesh: tri,
                    material,
                });
            }
        }
        self.stack.push(i);
        for child in node.children() {
            self.node(&child, m)?;
        }
        self.stack.pop();
        Ok(())
    }

    fn primitive(&self, prim: &::gltf::Primitive, name: &str) -> Result<TriangleMesh, ImportError> {
        let err = |what: String| parse_error(format!("primitive `{name}`: {what}"));
        let pos = prim
            .get(&::gltf::Semantic::Positions)
            .ok_or_else(|| err("has no POSITION attribute".into()))?;
        self.check(&pos, &[DataType::F32], Dimensions::Vec3)
            .map_err(&err)?;
        let normals = prim.get(&::gltf::Semantic::Normals);
        if let Some(n) = &normals {
            self.check(n, &[DataType::F32], Dimensions::Vec3)
                .map_err(&err)?;
        }
        if let Some(ix) = prim.indices() {
            self.check(
                &ix,
                &[DataType::U8, DataType::U16, DataType::U32],
                Dimensions::Scalar,
            )
            .map_err(&err)?;
        }
        let reader = prim.reader(|b| self.buffers.get(b.index()).copied());
        let positions: Vec<[f32; 3]> = reader
            .read_positions()
            .ok_or_else(|| err("POSITION cannot be read".into()))?
            .collect();
        let normals = match normals {
            Some(_) => reader.read_normals().map(|n| n.collect::<Vec<_>>()),
            None => None,
        }
        .filter(|n| n.len() == positions.len());
        let flat: Vec<u32> = match reader.read_indices() {
            Some(ix) => ix.into_u32().collect(),
            None => (0..positions.len() as u32).collect(),
        };
        if !flat.len().is_multiple_of(3) {
            return Err(err(format!("{} indices do not form triangles", flat.len())));
        }
        Ok(TriangleMesh {
            name: name.to_string(),
            positions,
            indices: flat.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
            normals,
        })
    }

    /// The accessor's type, and that all the bytes it reads are in its
    /// buffer view and the view is in its buffer.
    fn check(&self, acc: &Accessor, types: &[DataType], dims: Dimensions) -> Result<(), String> {
        let i = acc.index();
        if !types.contains(&acc.data_type()) || acc.dimensions() != dims {
            return Err(format!(
                "accessor {i} is {:?} {:?}, expected {dims:?} of {types:?}",
                acc.dimensions(),
                acc.data_type()
            ));
        }
        if acc.sparse().is_some() {
            return Err(format!("accessor {i} is sparse (not supported)"));
        }
        let view = acc
            .view()
            .ok_or(format!("accessor {i} has no buffer view"))?;
        if acc.count() == 0 {
            return Err(format!("accessor {i} is empty"));
        }
        let elem = acc.size();
        let stride = view.stride().unwrap_or(elem);
        let end = (acc.count() - 1)
            .checked_mul(stride)
            .and_then(|n| n.checked_add(elem))
            .and_then(|n| n.checked_add(acc.offset()));
        let view_end = view.offset().checked_add(view.length());
        let buffer_len = self
            .buffers
            .get(view.buffer().index())
            .map_or(0, |b| b.len());
        match (end, view_end) {
            (Some(end), Some(view_end)) if end <= view.length() && view_end <= buffer_len => Ok(()),
            _ => Err(format!("accessor {i} reads past the end of its buffer")),
        }
    }

    fn material(&mut self, m: &::gltf::Material) -> Option<usize> {
        let gi = m.index()?;
        let out = &mut self.out.materials;
        Some(*self.materials.entry(gi).or_insert_with(|| {
            let [r, g, b, _] = m.pbr_metallic_roughness().base_color_factor();
            out.push(ImportedMaterial {
                name: m
                    .name()
                    .map_or_else(|| format!("material {gi}"), String::from),
                material: Material {
                    color: DVec3::new(r.into(), g.into(), b.into()),
                    ..Material::default()
                },
            });
            out.len() - 1
        }))
    }
}

/// Applies `m` to positions (and its inverse transpose to normals).
fn bake(mesh: &mut TriangleMesh, m: &DMat4) -> Result<(), &'static str> {
    if *m == DMat4::IDENTITY {
        return Ok(());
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
    Ok(())
}
