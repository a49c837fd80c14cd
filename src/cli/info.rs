//! `rootray info SCENE`: counts, bounds and a memory estimate.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use super::usage::{peak_memory_bytes, resident_memory_bytes};
use super::CliError;
use rootray::accel::Backend;
use rootray::world::{GeometryKind, Instance, Prototype, World};

pub fn run(path: &Path, backend: Backend, json: bool) -> Result<(), CliError> {
    let before_load = resident_memory_bytes();
    let start = Instant::now();
    let scene = rootray::scene::load(path)?;
    let load_seconds = start.elapsed().as_secs_f64();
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
    let instance_bytes = world.instances.memory_bytes();
    let proto_bytes = world.prototypes.len() * std::mem::size_of::<Prototype>();
    let b = world.bounds();
    let measured = measure_instances(world, backend, before_load)?;
    let n = world.instances.len() as f64;
    let per_instance = measured.as_ref().map(|m| {
        (
            (instance_bytes as f64 + m.held as f64) / n,
            (instance_bytes as f64 + m.peak as f64) / n,
        )
    });
    if json {
        super::json::print(&serde_json::json!({
            "scene": path.display().to_string(),
            "backend": backend.to_string(),
            "objects": world.prototypes.len(),
            "instances": world.instances.len(),
            "primitives": kinds,
            "meshes": meshes,
            "triangles": { "unique": unique_tris, "instanced": instanced_tris },
            "lights": scene.lights.len(),
            "materials": scene.materials.len(),
            "bounds": (!b.is_empty()).then(|| serde_json::json!({
                "min": [b.min.x, b.min.y, b.min.z],
                "max": [b.max.x, b.max.y, b.max.z],
            })),
            "memory_bytes": {
                "geometry": geometry_bytes,
                "objects": proto_bytes,
                "instance_records": instance_bytes,
            },
            "bytes_per_instance": per_instance.map(|(held, peak)| serde_json::json!({
                "held": held, "peak": peak,
            })),
            "seconds": { "load": load_seconds },
            "peak_memory_bytes": peak_memory_bytes(),
        }));
        return Ok(());
    }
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
    println!(
        "memory     ~{} geometry + {} objects + {} instance records, before acceleration structures",
        human(geometry_bytes),
        human(proto_bytes),
        human(instance_bytes)
    );
    if let Some((held, peak)) = per_instance {
        println!(
            "instances  {held:.0} B/instance held, {peak:.0} B/instance at peak ({backend} backend; measured: records plus the resident memory the instances' acceleration structure adds)",
        );
    }
    Ok(())
}

/// Resident memory the instances add to an acceleration structure.
struct InstanceMemory {
    held: u64,
    peak: u64,
}

/// Builds the world once with each placed prototype placed once, then in
/// full (the first kept alive, so nothing freed is reused): the growth of
/// the second build beyond the first's own size is what the instances cost.
/// `None` where the platform does not report memory, or the world has no
/// instances.
fn measure_instances(
    world: &Arc<World>,
    backend: Backend,
    before_load: Option<u64>,
) -> Result<Option<InstanceMemory>, CliError> {
    if world.instances.is_empty() || before_load.is_none() {
        return Ok(None);
    }
    let mut placed = vec![false; world.prototypes.len()];
    for p in world.instances.prototypes() {
        placed[p as usize] = true;
    }
    let once = Arc::new(World {
        prototypes: world.prototypes.clone(),
        instances: (0..world.prototypes.len() as u32)
            .filter(|&p| placed[p as usize])
            .map(|prototype| Instance {
                prototype,
                transform: Default::default(),
                material: None,
            })
            .collect::<Vec<_>>()
            .into(),
    });
    let (Some(loaded), Some(peak_before)) = (resident_memory_bytes(), peak_memory_bytes()) else {
        return Ok(None);
    };
    let prototypes_only = rootray::accel::build(once, backend)?;
    let Some(with_prototypes) = resident_memory_bytes() else {
        return Ok(None);
    };
    let full = rootray::accel::build(world.clone(), backend)?;
    let (Some(with_all), Some(peak)) = (resident_memory_bytes(), peak_memory_bytes()) else {
        return Ok(None);
    };
    drop((full, prototypes_only));
    let prototype_accel = with_prototypes.saturating_sub(loaded);
    let extra = |total: u64| total.saturating_sub(with_prototypes + prototype_accel);
    Ok(Some(InstanceMemory {
        held: extra(with_all),
        peak: extra(peak.max(peak_before)),
    }))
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
