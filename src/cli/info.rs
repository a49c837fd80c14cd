//! `rootray info SCENE`: counts, bounds and a memory estimate.

use std::collections::BTreeMap;
use std::path::Path;

use super::CliError;
use rootray::world::{GeometryKind, Instance, Prototype};

pub fn run(path: &Path) -> Result<(), CliError> {
    let scene = rootray::scene::load(path)?;
    let world = &scene.world;
    let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
    let mut meshes = 0;
    let mut geometry_bytes = 0;
    for proto in &world.prototypes {
        for g in &proto.geometries {
            match &g.kind {
                GeometryKind::Mesh(m) => {
                    meshes += 1;
                    geometry_bytes += m.memory_bytes();
                }
                GeometryKind::Shape(s) => {
                    *kinds.entry(s.kind()).or_default() += 1;
                    geometry_bytes += s.memory_bytes();
                }
            }
        }
    }
    let (unique_tris, instanced_tris) = world.triangle_count();
    let instance_bytes = world.instances.len() * std::mem::size_of::<Instance>();
    let proto_bytes = world.prototypes.len() * std::mem::size_of::<Prototype>();
    let b = world.bounds();
    println!("scene      {}", path.display());
    println!(
        "objects    {} defined, {} instances",
        world.prototypes.len(),
        world.instances.len()
    );
    let prims: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
    println!(
        "primitives {}",
        if prims.is_empty() {
            "none".into()
        } else {
            prims.join(", ")
        }
    );
    println!("meshes     {meshes}: {unique_tris} unique triangles, {instanced_tris} instanced");
    println!("lights     {}", scene.lights.len());
    println!("materials  {}", scene.materials.len());
    if b.is_empty() {
        println!("bounds     empty");
    } else {
        println!(
            "bounds     [{:.4} {:.4} {:.4}] .. [{:.4} {:.4} {:.4}]",
            b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z
        );
    }
    let per_instance = if world.instances.is_empty() {
        0.0
    } else {
        instance_bytes as f64 / world.instances.len() as f64
    };
    println!(
        "memory     ~{} geometry + {} objects + {} instances ({per_instance:.0} B/instance), before acceleration structures",
        human(geometry_bytes),
        human(proto_bytes),
        human(instance_bytes)
    );
    Ok(())
}

fn human(bytes: usize) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.2} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.2} MB", b / 1e6)
    } else if b >= 1e3 {
        format!("{:.1} kB", b / 1e3)
    } else {
        format!("{bytes} B")
    }
}
