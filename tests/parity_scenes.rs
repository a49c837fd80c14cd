//! For every shipped scene, both backends return the same hit, bit for bit
//! (primitive, `t`, normals, error bound), for every pixel, agree on every
//! shadow ray, and every hit lies inside its primitive's own bounds.
#![cfg(feature = "embree")]

use std::path::{Path, PathBuf};

use rootray::accel::{self, Backend};
use rootray::math::bounds::BOX_PAD;
use rootray::math::{DVec3, Ray};
use rootray::render::aov::primary_hit;
use rootray::scene::light::Light;
use rootray::scene::Scene;
use rootray::world::Hit;

fn shipped_scenes() -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "kdl") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Whether a scene uses third-party assets (`../assets/`, which
/// scripts/fetch-assets.sh fills; they are not in the repository).
fn needs_assets(p: &Path) -> bool {
    std::fs::read_to_string(p).is_ok_and(|t| t.contains("\"../assets/"))
}

/// Runs the fetch script (it does nothing once the assets are there); the
/// error says why they are missing.
fn fetch_assets() -> Result<(), String> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/fetch-assets.sh");
    let out = std::process::Command::new("bash")
        .arg(&script)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", script.display()))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{} failed ({}): {}",
            script.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ))
    }
}

/// Scenes written to fail (documented bad inputs) live under scenes/bad/,
/// and files other scenes `include` (materials, named values, no geometry
/// of their own) under scenes/include/: the scenes including them are
/// compared instead.
fn is_bad_example(p: &Path) -> bool {
    p.components()
        .any(|c| c.as_os_str() == "bad" || c.as_os_str() == "include")
}

fn assert_inside_bounds(scene: &Scene, ray: &Ray, hit: &Hit, what: &str) {
    let geom = scene.world.geometry(hit.prim);
    let object_ray = scene.world.object_ray(hit.prim.instance, ray);
    let p = object_ray.at(hit.t());
    let b = geom
        .prim_bounds(hit.prim.prim as usize)
        .padded(BOX_PAD, 0.0);
    assert!(
        b.contains(p),
        "{what}: hit point {p:?} outside its bounds {b:?}"
    );
}

fn compare(path: &Path) -> usize {
    let scene = rootray::scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    let embree = accel::build(scene.world.clone(), Backend::Embree).unwrap();
    let bvh = accel::build(scene.world.clone(), Backend::Bvh).unwrap();
    let (w, h) = (160u32, 120u32);
    let frame = scene.camera.frame(w, h).unwrap();
    let mut hits = 0;
    for y in 0..h {
        for x in 0..w {
            let what = format!("{}: pixel {x},{y}", path.display());
            let a = primary_hit(embree.as_ref(), &frame, x, y);
            let b = primary_hit(bvh.as_ref(), &frame, x, y);
            let (a, b) = match (a, b) {
                (None, None) => continue,
                (Some(a), Some(b)) => (a, b),
                (a, b) => panic!("{what}: embree {a:?} vs bvh {b:?}"),
            };
            hits += 1;
            // Bit for bit: the same primitive, `t` and surface hit.
            assert_eq!(
                (a.prim, a.t().to_bits(), a.surface),
                (b.prim, b.t().to_bits(), b.surface),
                "{what}"
            );
            let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
            assert_inside_bounds(&scene, &ray, &a, &what);
            assert_inside_bounds(&scene, &ray, &b, &what);
            // Shadow rays toward every light agree too.
            let sp = scene.world.interaction(&ray, &b);
            for light in &scene.lights {
                let (dir, t_max) = match light {
                    Light::Point { position, .. } => (*position - sp.p, 1.0),
                    Light::Directional { direction, .. } => (-*direction, f64::INFINITY),
                    // Toward the middle of the light and one corner stratum.
                    Light::Area(a) => {
                        let (middle, corner) = (a.point(sp.p, 0.5, 0.5), a.point(sp.p, 0.1, 0.9));
                        let d = corner - sp.p;
                        let shadow = Ray::new(sp.spawn_origin(d), d).rounded_to_f32();
                        assert_eq!(
                            embree.occluded(&shadow, 0.0, 1.0),
                            bvh.occluded(&shadow, 0.0, 1.0),
                            "{what}: area light shadow ray"
                        );
                        (middle - sp.p, 1.0)
                    }
                };
                if dir == DVec3::ZERO {
                    continue;
                }
                let shadow = Ray::new(sp.spawn_origin(dir), dir).rounded_to_f32();
                assert_eq!(
                    embree.occluded(&shadow, 0.0, t_max),
                    bvh.occluded(&shadow, 0.0, t_max),
                    "{what}: shadow ray"
                );
            }
        }
    }
    hits
}

#[test]
fn every_shipped_scene_gives_the_same_hits_on_both_backends() {
    let scenes: Vec<_> = shipped_scenes()
        .into_iter()
        .filter(|p| !is_bad_example(p))
        .collect();
    assert!(
        scenes.len() >= 4,
        "expected the shipped scenes, found {scenes:?}"
    );
    let mut assets = None;
    for path in scenes {
        if needs_assets(&path) {
            // Skipped, saying why, where the assets cannot be fetched
            // (no apt or npm); CI sets ROOTRAY_REQUIRE_ASSETS, so there a
            // missing asset fails the test instead.
            if let Err(why) = assets.get_or_insert_with(fetch_assets) {
                assert!(
                    std::env::var_os("ROOTRAY_REQUIRE_ASSETS").is_none(),
                    "{}: {why}",
                    path.display()
                );
                eprintln!("{}: SKIPPED, its assets are missing: {why}", path.display());
                continue;
            }
        }
        let hits = compare(&path);
        assert!(hits > 0, "{}: nothing visible", path.display());
        eprintln!("{}: {hits} hits, identical", path.display());
    }
}
