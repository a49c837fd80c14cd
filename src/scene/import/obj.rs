//! Wavefront OBJ through tobj: every model in the file becomes one mesh,
//! one index per vertex (positions and normals share it). Faces are read as
//! polygons and ear-clipped ([`crate::shapes::polygon`]): tobj's own
//! triangulation is a fan, wrong on a concave face. `.mtl` materials become
//! imported materials with `Kd` as the base color; a missing or broken `.mtl`
//! leaves the meshes without materials rather than failing, as every OBJ
//! viewer does. The file is one part, placed once.
//!
//! What tobj refuses and other readers (assimp, Blender) accept is mended
//! before tobj sees the text: a line that is not UTF-8 is read as Latin-1
//! (the encoding of older exporters' material names; OBJ and MTL lines
//! decoded alike, so the names still match), and an empty `usemtl` or
//! `newmtl` name (Blender writes one for an unnamed material) stands in for
//! a name no line can hold; a colour of one value (`Ks 0`, the MTL grey
//! shorthand, on which tobj panics) is written out as three.

use std::path::Path;

use super::{
    read_capped, triples_f32, ImportError, Imported, ImportedMaterial, ImportedMesh, ImportedPart,
};
use crate::math::{DMat4, DVec3};
use crate::scene::material::Material;
use crate::shapes::mesh::TriangleMesh;
use crate::shapes::polygon;

/// The name tobj is given for an empty material name: a control character,
/// which no exporter writes into a name.
const UNNAMED: &str = "\u{1}";

/// OBJ or MTL text as tobj accepts it (see the module comment).
fn mend(bytes: &[u8]) -> String {
    let mut text = String::with_capacity(bytes.len());
    for line in bytes.split(|&b| b == b'\n') {
        let line = match std::str::from_utf8(line) {
            Ok(s) => std::borrow::Cow::Borrowed(s),
            Err(_) => std::borrow::Cow::Owned(line.iter().map(|&b| char::from(b)).collect()),
        };
        let mut words = line.split_whitespace();
        match (words.next(), words.next(), words.next()) {
            (Some(key @ ("usemtl" | "newmtl")), None, _) => {
                text.push_str(key);
                text.push(' ');
                text.push_str(UNNAMED);
            }
            // The MTL spec's grey shorthand: `Ks r` means `Ks r r r`.
            (Some(key @ ("Ka" | "Kd" | "Ks" | "Ke")), Some(r), None) => {
                text.push_str(&format!("{key} {r} {r} {r}"));
            }
            _ => text.push_str(&line),
        }
        text.push('\n');
    }
    text
}

pub fn load(path: &Path) -> Result<Imported, ImportError> {
    let options = tobj::LoadOptions {
        triangulate: false,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let bytes = read_capped(path).map_err(|e| ImportError::Parse(format!("OBJ: {e}")))?;
    let base = path.parent().unwrap_or(Path::new(""));
    let (models, materials) = tobj::load_obj_buf(&mut mend(&bytes).as_bytes(), &options, |mtl| {
        let bytes = read_capped(&base.join(mtl)).map_err(|_| tobj::LoadError::OpenFileFailed)?;
        tobj::load_mtl_buf(&mut mend(&bytes).as_bytes())
    })
    .map_err(|e| ImportError::Parse(format!("OBJ: {e}")))?;
    let materials: Vec<ImportedMaterial> = materials
        .unwrap_or_default()
        .into_iter()
        .map(|m| ImportedMaterial {
            material: Material {
                color: m.diffuse.map_or(Material::default().color, |c| {
                    DVec3::from_array(c.map(f64::from))
                }),
                ..Material::default()
            },
            name: if m.name == UNNAMED {
                String::new()
            } else {
                m.name
            },
        })
        .collect();
    let mut meshes = Vec::new();
    for model in models {
        let m = model.mesh;
        if m.indices.is_empty() {
            continue; // points or lines only
        }
        if !m.positions.len().is_multiple_of(3) {
            return Err(ImportError::Parse(format!(
                "OBJ model `{}`: {} coordinates do not form points",
                model.name,
                m.positions.len()
            )));
        }
        let positions = triples_f32(&m.positions);
        let indices = triangles(&m.indices, &m.face_arities, &positions)
            .map_err(|e| ImportError::Parse(format!("OBJ model `{}`: {e}", model.name)))?;
        // Normals given for only some faces cannot be shared per vertex; the
        // mesh then shades flat.
        let normals = (m.normals.len() == m.positions.len()).then(|| triples_f32(&m.normals));
        let texcoords = (m.texcoords.len() / 2 == m.positions.len() / 3
            && m.texcoords.len().is_multiple_of(2)
            && !m.texcoords.is_empty())
        .then(|| m.texcoords.chunks_exact(2).map(|c| [c[0], c[1]]).collect());
        meshes.push(ImportedMesh {
            mesh: TriangleMesh {
                name: model.name,
                positions,
                indices,
                normals,
                texcoords,
            },
            material: m.material_id.filter(|&i| i < materials.len()),
        });
    }
    // The file is one part, placed once where it stands.
    let parts = vec![ImportedPart {
        name: path.display().to_string(),
        meshes: 0..meshes.len(),
        placements: vec![DMat4::IDENTITY],
        bulk: Vec::new(),
    }];
    Ok(Imported {
        meshes,
        materials,
        parts,
    })
}

/// The triangles of tobj's faces: `arities` lists each face's vertex count
/// (empty when every face is a triangle).
fn triangles(
    indices: &[u32],
    arities: &[u32],
    positions: &[[f32; 3]],
) -> Result<Vec<[u32; 3]>, String> {
    let point = |i: u32| -> Result<DVec3, String> {
        positions
            .get(i as usize)
            .map(|p| DVec3::from_array(p.map(f64::from)))
            .ok_or_else(|| format!("index {i} past {} vertices", positions.len()))
    };
    if arities.is_empty() {
        if !indices.len().is_multiple_of(3) {
            return Err(format!("{} indices do not form triangles", indices.len()));
        }
        return Ok(indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect());
    }
    let mut out = Vec::with_capacity(indices.len());
    let mut start = 0usize;
    for &arity in arities {
        let end = start + arity as usize;
        let face = indices
            .get(start..end)
            .ok_or_else(|| format!("faces list {end} indices, the file {}", indices.len()))?;
        start = end;
        if face.len() == 3 {
            out.push([face[0], face[1], face[2]]);
            continue;
        }
        let points = face
            .iter()
            .map(|&i| point(i))
            .collect::<Result<Vec<_>, _>>()?;
        let tris = polygon::triangulate(&points).map_err(|e| e.to_string())?;
        out.extend(tris.iter().map(|t| t.map(|k| face[k])));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load_text(dir: &Path, files: &[(&str, &[u8])]) -> Result<Imported, ImportError> {
        for (name, bytes) in files {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
        super::super::import(&dir.join(files[0].0))
    }

    /// A Latin-1 material name (assimp's `regr01.obj`) and an empty one
    /// (Blender's, assimp's `empty_mat.obj`) both load, materials attached.
    #[test]
    fn latin1_and_empty_material_names_load() {
        let dir = tempfile::tempdir().unwrap();
        let obj: &[u8] = b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl Terraind\xe6k\nf 1 2 3\nusemtl \nf 2 4 3\n";
        let mtl: &[u8] = b"newmtl Terraind\xe6k\nKd 0.5 0.25 0.125\nnewmtl \nKd 0.8\nKs 0\n";
        let imported = load_text(dir.path(), &[("a.obj", obj), ("m.mtl", mtl)]).unwrap();
        let names: Vec<&str> = imported.materials.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names, ["Terraind\u{e6}k", ""]);
        assert_eq!(imported.meshes.len(), 2);
        let colors: Vec<DVec3> = imported
            .meshes
            .iter()
            .map(|m| imported.materials[m.material.unwrap()].material.color)
            .collect();
        assert_eq!(
            colors,
            [DVec3::new(0.5, 0.25, 0.125), DVec3::splat(0.8f32 as f64)]
        );
    }

    #[test]
    fn an_mtllib_naming_a_device_reads_as_empty() {
        let dir = tempfile::tempdir().unwrap();
        let obj: &[u8] = b"mtllib /dev/zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let imported = load_text(dir.path(), &[("a.obj", obj)]).unwrap();
        assert!(imported.materials.is_empty());
        assert_eq!(imported.meshes[0].mesh.indices.len(), 1);
    }
}
