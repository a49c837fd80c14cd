//! glTF 2.0 (`.gltf` with external or embedded buffers, and binary `.glb`).
//!
//! The default scene (else the first) is walked from its root nodes; each
//! node's transform is composed with its parents' (in f64). Every glTF mesh
//! a node reaches is read once, as one [`ImportedPart`] (its triangle
//! primitives), and each node using it adds a placement: the composed
//! transform, or, for a node with `EXT_mesh_gpu_instancing`, one record per
//! instance (the node's transform after the instance's translation,
//! rotation and scale). A node graph that reuses nodes thus costs one
//! placement per path through it, not a copy of the mesh.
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
use ::gltf::{Accessor, Document, Node};

use super::{ImportError, Imported, ImportedMaterial, ImportedMesh, ImportedPart};
use glam::DAffine3;

use crate::math::{DMat4, DQuat, DVec3, Transform};
use crate::scene::format::MAX_INSTANCES;
use crate::scene::material::Material;
use crate::shapes::mesh::TriangleMesh;
use crate::world::Affine32;

/// Deepest node hierarchy accepted, and most node visits (a DAG that reuses
/// nodes could otherwise expand exponentially; each visit of a node with a
/// mesh is one placement).
const MAX_DEPTH: usize = 256;
pub const MAX_VISITS: usize = 1 << 20;

/// The extension for instances given as accessors of a node.
const GPU_INSTANCING: &str = "EXT_mesh_gpu_instancing";

fn parse_error(e: impl std::fmt::Display) -> ImportError {
    ImportError::Parse(format!("glTF: {e}"))
}

/// The document, validated, with [`GPU_INSTANCING`] accepted when the file
/// requires it (the gltf crate refuses required extensions it does not
/// know; this importer reads that one itself).
fn open(path: &Path) -> Result<::gltf::Gltf, ImportError> {
    let bytes = std::fs::read(path).map_err(parse_error)?;
    let raw = ::gltf::Gltf::from_slice_without_validation(&bytes).map_err(parse_error)?;
    let mut json = raw.document.into_json();
    json.extensions_required.retain(|e| e != GPU_INSTANCING);
    check_position_accessors(&json)?;
    let document = Document::from_json(json).map_err(parse_error)?;
    Ok(::gltf::Gltf {
        document,
        blob: raw.blob,
    })
}

/// Refuses a primitive whose `POSITION` names an accessor the file does not
/// have: the gltf reader's validation indexes the accessor list with it
/// before its own range check runs (gltf-json 1.4, `primitive_validate_hook`),
/// so such a file would panic there instead of getting an error.
fn check_position_accessors(json: &::gltf::json::Root) -> Result<(), ImportError> {
    use ::gltf::json::validation::Checked;
    use ::gltf::Semantic;
    let count = json.accessors.len();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let Some(index) = prim.attributes.get(&Checked::Valid(Semantic::Positions)) else {
                continue;
            };
            if index.value() >= count {
                return Err(parse_error(format!(
                    "meshes[{m}].primitives[{p}].attributes.POSITION names accessor {}, \
                     but the file has {count}",
                    index.value()
                )));
            }
        }
    }
    Ok(())
}

pub fn load(path: &Path) -> Result<Imported, ImportError> {
    let file = open(path).map_err(|e| version_error(path).unwrap_or(e))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let buffers = ::gltf::import_buffers(&file.document, Some(base), file.blob.clone())
        .map_err(|e| parse_error(format!("cannot load its buffers: {e}")))?;
    let doc = &file.document;
    let scene = doc
        .default_scene()
        .or_else(|| doc.scenes().next())
        .ok_or_else(|| parse_error("the file has no scene"))?;
    let mut walk = Walk {
        doc,
        buffers: buffers.iter().map(|b| &b.0[..]).collect(),
        out: Imported::default(),
        materials: HashMap::new(),
        parts: HashMap::new(),
        skipped: Vec::new(),
        stack: Vec::new(),
        visits: 0,
        bulk: 0,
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
    doc: &'b Document,
    buffers: Vec<&'b [u8]>,
    out: Imported,
    /// glTF material index → index in `out.materials`.
    materials: HashMap<usize, usize>,
    /// glTF mesh index → index in `out.parts` (`None`: no triangles).
    parts: HashMap<usize, Option<usize>>,
    skipped: Vec<String>,
    /// Nodes on the path from the root, to detect cycles.
    stack: Vec<usize>,
    visits: usize,
    /// Records read from GPU instancing so far.
    bulk: usize,
}

impl Walk<'_> {
    fn node(&mut self, node: &Node, parent: DMat4) -> Result<(), ImportError> {
        let i = node.index();
        if self.stack.contains(&i) {
            return Err(parse_error(format!("node {i} is its own ancestor")));
        }
        if self.stack.len() >= MAX_DEPTH || self.visits >= MAX_VISITS {
            return Err(parse_error(format!(
                "the node hierarchy is too deep or too large (more than {MAX_DEPTH} levels \
                 or {MAX_VISITS} node visits)"
            )));
        }
        self.visits += 1;
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let m = parent * local;
        if !m.is_finite() {
            return Err(parse_error(format!("node {i} has a non-finite transform")));
        }
        if let Some(mesh) = node.mesh() {
            if let Some(part) = self.part(&mesh)? {
                if m != DMat4::IDENTITY && Transform::from_affine(DAffine3::from_mat4(m)).is_none()
                {
                    return Err(parse_error(format!("node {i}: singular transform")));
                }
                match self.gpu_instances(node, &m)? {
                    Some(records) => self.out.parts[part].bulk.extend(records),
                    None => self.out.parts[part].placements.push(m),
                }
            }
        }
        self.stack.push(i);
        for child in node.children() {
            self.node(&child, m)?;
        }
        self.stack.pop();
        Ok(())
    }

    /// The part of a glTF mesh, its triangle primitives read on first use;
    /// `None` for a mesh without triangles.
    fn part(&mut self, mesh: &::gltf::Mesh) -> Result<Option<usize>, ImportError> {
        if let Some(&p) = self.parts.get(&mesh.index()) {
            return Ok(p);
        }
        let mesh_name = mesh
            .name()
            .map_or_else(|| format!("mesh {}", mesh.index()), String::from);
        let first = self.out.meshes.len();
        for prim in mesh.primitives() {
            if prim.mode() != Mode::Triangles {
                self.skipped.push(format!("{:?}", prim.mode()));
                continue;
            }
            let name = format!("{mesh_name}#{}", prim.index());
            let tri = self.primitive(&prim, &name)?;
            let material = self.material(&prim.material());
            self.out.meshes.push(ImportedMesh {
                mesh: tri,
                material,
            });
        }
        let part = (self.out.meshes.len() > first).then(|| {
            self.out.parts.push(ImportedPart {
                name: mesh_name,
                meshes: first..self.out.meshes.len(),
                placements: Vec::new(),
                bulk: Vec::new(),
            });
            self.out.parts.len() - 1
        });
        self.parts.insert(mesh.index(), part);
        Ok(part)
    }

    /// The records of a node's `EXT_mesh_gpu_instancing` (each instance's
    /// translation, rotation and scale, then the node's transform `m`), or
    /// `None` without the extension.
    fn gpu_instances(
        &mut self,
        node: &Node,
        m: &DMat4,
    ) -> Result<Option<Vec<Affine32>>, ImportError> {
        let Some(ext) = node.extension_value(GPU_INSTANCING) else {
            return Ok(None);
        };
        let i = node.index();
        let err = |what: String| parse_error(format!("node {i}: {GPU_INSTANCING}: {what}"));
        let attributes = ext
            .get("attributes")
            .and_then(|a| a.as_object())
            .ok_or_else(|| err("has no `attributes` object".into()))?;
        let mut count = None;
        let mut accessor = |name: &str| -> Result<Option<Accessor>, ImportError> {
            let Some(v) = attributes.get(name) else {
                return Ok(None);
            };
            let acc = v
                .as_u64()
                .and_then(|k| self.doc.accessors().nth(k as usize))
                .ok_or_else(|| err(format!("`{name}` is not an accessor index")))?;
            match count {
                Some(n) if n != acc.count() => {
                    return Err(err(format!(
                        "`{name}` has {} elements, another attribute {n}",
                        acc.count()
                    )))
                }
                _ => count = Some(acc.count()),
            }
            Ok(Some(acc))
        };
        let (t, r, s) = (
            accessor("TRANSLATION")?,
            accessor("ROTATION")?,
            accessor("SCALE")?,
        );
        let Some(n) = count else {
            return Err(err("names none of TRANSLATION, ROTATION, SCALE".into()));
        };
        if self.bulk as u128 + n as u128 > MAX_INSTANCES as u128 {
            return Err(err(format!(
                "{} instances and {n} more: at most {MAX_INSTANCES}",
                self.bulk
            )));
        }
        let vec3 = |w: &Self,
                    acc: Option<Accessor>,
                    name: &str,
                    default: DVec3|
         -> Result<Vec<DVec3>, ImportError> {
            match acc {
                None => Ok(vec![default; n]),
                Some(acc) => {
                    w.check(&acc, &[DataType::F32], Dimensions::Vec3)
                        .map_err(|e| err(format!("`{name}`: {e}")))?;
                    Ok(w.items::<[f32; 3]>(acc)
                        .map(|v| DVec3::from_array(v.map(f64::from)))
                        .collect())
                }
            }
        };
        let translations = vec3(self, t, "TRANSLATION", DVec3::ZERO)?;
        let scales = vec3(self, s, "SCALE", DVec3::ONE)?;
        let rotations: Vec<[f64; 4]> = match r {
            None => vec![[0.0, 0.0, 0.0, 1.0]; n],
            Some(acc) => {
                self.check(
                    &acc,
                    &[DataType::F32, DataType::I8, DataType::I16],
                    Dimensions::Vec4,
                )
                .map_err(|e| err(format!("`ROTATION`: {e}")))?;
                // Normalized integers as the glTF specification maps them.
                match acc.data_type() {
                    DataType::I8 => self
                        .items::<[i8; 4]>(acc)
                        .map(|q| q.map(|c| (f64::from(c) / 127.0).max(-1.0)))
                        .collect(),
                    DataType::I16 => self
                        .items::<[i16; 4]>(acc)
                        .map(|q| q.map(|c| (f64::from(c) / 32767.0).max(-1.0)))
                        .collect(),
                    _ => self
                        .items::<[f32; 4]>(acc)
                        .map(|q| q.map(f64::from))
                        .collect(),
                }
            }
        };
        let node_m = DAffine3::from_mat4(*m);
        let mut records = Vec::with_capacity(n);
        for k in 0..n {
            let q = DQuat::from_array(rotations[k]);
            let len = q.length();
            let bad = |what: &str| err(format!("instance {k}: {what}"));
            if !(len.is_finite() && len > 0.0) {
                return Err(bad("the rotation is not a non-zero finite quaternion"));
            }
            let local =
                DAffine3::from_scale_rotation_translation(scales[k], q / len, translations[k]);
            let record = Affine32::from_affine(&(node_m * local));
            if record.checked_transform().is_none() {
                return Err(bad("the transform is singular or not finite"));
            }
            records.push(record);
        }
        self.bulk += n;
        Ok(Some(records))
    }

    /// The elements of an accessor already [checked](Self::check).
    fn items<T: ::gltf::accessor::Item + 'static>(
        &self,
        acc: Accessor,
    ) -> impl Iterator<Item = T> + '_ {
        ::gltf::accessor::Iter::new(acc, |b: ::gltf::Buffer| {
            self.buffers.get(b.index()).copied()
        })
        .into_iter()
        .flatten()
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
        let texcoords = prim.get(&::gltf::Semantic::TexCoords(0));
        if let Some(t) = &texcoords {
            self.check(
                t,
                &[DataType::F32, DataType::U8, DataType::U16],
                Dimensions::Vec2,
            )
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
        // glTF's v runs down the image; ours (OBJ's) up.
        let texcoords = match texcoords {
            Some(_) => reader
                .read_tex_coords(0)
                .map(|t| t.into_f32().map(|[u, v]| [u, 1.0 - v]).collect::<Vec<_>>()),
            None => None,
        }
        .filter(|t| t.len() == positions.len());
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
            texcoords,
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
