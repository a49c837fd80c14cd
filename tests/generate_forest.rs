//! The forest generator: the same parameters give the same bytes, every
//! mesh it writes imports with the triangles it built, the scene loads with
//! the unique and instanced triangle counts the generator reports (so every
//! `scatter` placed all its instances), flat and nested tiled scenes count
//! the same, and the scene renders to the same bytes on both backends.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rootray::accel::{self, Backend};
use rootray::generate::forest::scene::plant_name;
use rootray::generate::forest::{generate, Forest, ForestParams, GenerateError};
use rootray::render::aov::Aov;
use rootray::render::{render, RenderRequest};

mod common;

/// `--plants 3 --instances 50` on a small terrain.
fn small() -> ForestParams {
    let mut p = ForestParams::default_forest();
    p.plants = 3;
    p.instances = 50;
    p.terrain.resolution = 64;
    p.terrain.extent = 40.0;
    p
}

/// Every file the generator wrote (scenes and meshes), by relative path.
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    ["kdl", "obj"]
        .iter()
        .flat_map(|ext| common::files_with_extension(dir, ext))
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p.strip_prefix(dir).unwrap().to_path_buf(), bytes)
        })
        .collect()
}

fn write(p: &ForestParams) -> (tempfile::TempDir, Forest) {
    let dir = tempfile::tempdir().unwrap();
    let f = generate(p, dir.path()).unwrap();
    (dir, f)
}

#[test]
fn same_parameters_same_bytes_and_another_seed_differs() {
    let (a, _) = write(&small());
    let (b, _) = write(&small());
    let (fa, fb) = (files(a.path()), files(b.path()));
    // A scene and wood and leaves for each of the three plants.
    assert_eq!(fa.len(), 7, "{:?}", fa.keys().collect::<Vec<_>>());
    assert_eq!(fa, fb);
    let mut other = small();
    other.seed = 2;
    let (c, _) = write(&other);
    let fc = files(c.path());
    let mesh = PathBuf::from("meshes/plant-00-wood.obj");
    assert_ne!(fa[&mesh], fc[&mesh]);
}

#[test]
fn every_mesh_imports_with_the_triangles_built() {
    let (dir, f) = write(&small());
    for (i, plant) in f.plants.iter().enumerate() {
        for (part, built) in [("wood", &plant.wood), ("leaves", &plant.leaves)] {
            let path = dir
                .path()
                .join(format!("meshes/{}-{part}.obj", plant_name(i)));
            let imported = rootray::scene::import::import(&path).unwrap_or_else(|e| panic!("{e}"));
            let tris: usize = imported
                .meshes
                .iter()
                .map(|m| m.mesh.triangle_count())
                .sum();
            assert_eq!(tris, built.triangles.len(), "{}", path.display());
            assert!(tris > 0, "{}", path.display());
        }
        // Wood is shaded smooth, leaves flat.
        assert_eq!(plant.wood.normals.len(), plant.wood.positions.len());
    }
}

#[test]
fn the_scene_counts_what_the_generator_built() {
    let (dir, f) = write(&small());
    let scene =
        rootray::scene::load(&dir.path().join("forest.kdl")).unwrap_or_else(|e| panic!("{e}"));
    let per_plant: Vec<u64> = f.plants.iter().map(|p| p.triangles()).collect();
    assert_eq!(f.unique_triangles, per_plant.iter().sum::<u64>());
    assert_eq!(f.counts.iter().sum::<u64>(), 50);
    assert!(f.counts.iter().all(|&c| c >= 1));
    let (unique, instanced) = scene.world.triangle_count();
    assert_eq!(unique as u64, f.unique_triangles);
    assert_eq!(instanced as u64, f.instanced_triangles);
    // The plants' instances and the terrain's.
    assert_eq!(scene.world.instances.len(), 50 + 1);
    // Small plants are placed more often than big ones.
    let (big, small) = (0..3).fold((0, 0), |(b, s), i| {
        let k = if per_plant[i] > per_plant[b] { i } else { b };
        let m = if per_plant[i] < per_plant[s] { i } else { s };
        (k, m)
    });
    assert!(
        f.counts[small] > f.counts[big],
        "{:?} {:?}",
        per_plant,
        f.counts
    );
}

#[test]
fn a_target_sets_the_totals() {
    let mut p = small();
    p.unique_triangles = Some(60_000);
    p.instanced_triangles = Some(600_000);
    let (_dir, f) = write(&p);
    let near = |a: u64, b: u64| (a as f64 / b as f64 - 1.0).abs() < 0.03;
    assert!(near(f.unique_triangles, 60_000), "{}", f.unique_triangles);
    assert!(
        near(f.instanced_triangles, 600_000),
        "{}",
        f.instanced_triangles
    );
}

#[test]
fn flat_and_nested_tiles_count_the_same() {
    let mut p = small();
    p.instances = 20;
    p.tiles = 2;
    let (dir, f) = write(&p);
    assert_eq!(f.instances, 80);
    let flat = rootray::scene::load(&dir.path().join("forest-flat.kdl")).unwrap();
    let nested = rootray::scene::load(&dir.path().join("forest-nested.kdl")).unwrap();
    let want = (f.unique_triangles as usize, f.instanced_triangles as usize);
    assert_eq!(flat.world.triangle_count(), want);
    assert_eq!(nested.world.triangle_count(), want);
    // Flat: every plant placement and the four tiles' terrain; nested: the
    // four patches.
    assert_eq!(flat.world.instances.len(), 80 + 4);
    assert_eq!(nested.world.instances.len(), 4);
}

#[test]
fn bad_parameters_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for change in [
        (|p: &mut ForestParams| p.plants = 0) as fn(&mut ForestParams),
        |p| p.instances = 2,
        |p| p.tiles = 3,
        |p| p.terrain.resolution = 100,
        |p| p.terrain.extent = -1.0,
        |p| p.terrain.height = f64::NAN,
        |p| p.unique_triangles = Some(1 << 40),
    ] {
        let mut p = small();
        change(&mut p);
        assert!(matches!(
            generate(&p, dir.path()),
            Err(GenerateError::BadParams(_))
        ));
    }
}

#[test]
fn renders_the_same_bytes_on_both_backends() {
    let (dir, _) = write(&small());
    let scene = rootray::scene::load(&dir.path().join("forest.kdl")).unwrap();
    let req = RenderRequest {
        width: 48,
        height: 27,
        spp: 1,
        aov: Aov::Color,
        threads: 2,
    };
    let image = |backend| {
        let accel = accel::build(scene.world.clone(), backend).unwrap();
        render(&scene, accel.as_ref(), &req).unwrap().0.to_rgb8()
    };
    let bvh = image(Backend::Bvh);
    // Not an empty picture: the forest covers part of it.
    let distinct: std::collections::BTreeSet<&[u8]> = bvh.chunks(3).collect();
    assert!(distinct.len() > 20, "{}", distinct.len());
    #[cfg(feature = "embree")]
    assert!(
        image(Backend::Embree) == bvh,
        "embree and bvh images differ"
    );
}
