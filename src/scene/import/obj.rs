//! Wavefront OBJ through tobj: every model in the file becomes one mesh,
//! faces triangulated, one index per vertex (positions and normals share it).
//! `.mtl` materials become imported materials with `Kd` as the base color; a
//! missing or broken `.mtl` leaves the meshes without materials rather than
//! failing, as every OBJ viewer does. The file is one part, placed once.

use std::path::Path;

use super::{triples_f32, ImportError, Imported, ImportedMaterial, ImportedMesh, ImportedPart};
use crate::math::{DMat4, DVec3};
use crate::scene::material::Material;
use crate::shapes::mesh::TriangleMesh;

pub fn load(path: &Path) -> Result<Imported, ImportError> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, materials) =
        tobj::load_obj(path, &options).map_err(|e| ImportError::Parse(format!("OBJ: {e}")))?;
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
            name: m.name,
        })
        .collect();
    let mut meshes = Vec::new();
    for model in models {
        let m = model.mesh;
        if m.indices.is_empty() {
            continue; // points or lines only
        }
        if !m.indices.len().is_multiple_of(3) || !m.positions.len().is_multiple_of(3) {
            return Err(ImportError::Parse(format!(
                "OBJ model `{}`: {} indices and {} coordinates do not form triangles",
                model.name,
                m.indices.len(),
                m.positions.len()
            )));
        }
        let positions = triples_f32(&m.positions);
        // Normals given for only some faces cannot be shared per vertex; the
        // mesh then shades flat.
        let normals = (m.normals.len() == m.positions.len()).then(|| triples_f32(&m.normals));
        meshes.push(ImportedMesh {
            mesh: TriangleMesh {
                name: model.name,
                positions,
                indices: m
                    .indices
                    .chunks_exact(3)
                    .map(|t| [t[0], t[1], t[2]])
                    .collect(),
                normals,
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
