//! The cost AOV (`--aov cost`): the `cost.Y` layer of an EXR, the heat-map
//! PNG, and the totals `--json` reports; zero where a ray enters no
//! primitive's box, more on a fractal than on a sphere, and the same counts
//! for any thread count and either backend.
#![cfg(feature = "cli")]

use std::path::Path;
use std::process::Output;

use rootray::render::layers::{Layers, Samples};

mod common;
use common::{rootray, shipped_scene};

fn ok(args: &[&str]) -> Output {
    let o = rootray(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn path(dir: &Path, name: &str) -> String {
    dir.join(name).display().to_string()
}

fn layers(file: &str) -> Layers {
    rootray::render::exr::decode(&std::fs::read(file).unwrap())
        .unwrap()
        .0
}

fn u32s<'a>(l: &'a Layers, name: &str) -> &'a [u32] {
    match l.channel(name) {
        Some(Samples::U32(v)) => v,
        other => panic!("{name}: {other:?}"),
    }
}

fn f32s<'a>(l: &'a Layers, name: &str) -> &'a [f32] {
    match l.channel(name) {
        Some(Samples::F32(v)) => v,
        other => panic!("{name}: {other:?}"),
    }
}

/// A sphere on the left and a quaternion Julia set on the right, far
/// enough apart that no pixel's ray crosses both boxes, on a black
/// background the image corners see.
const SPHERE_AND_JULIA: &str = r#"
settings width=64 height=32 spp=1
camera { position 0 0 8; look-at 0 0 0; fov 50 }
point-light { position 3 3 8 }
sphere radius=1 { center -2 0 0 }
transform {
    translate 2 0 0
    julia { c -0.2 0.8 0 0; iterations 12; slice 0 }
}
"#;

fn scene(dir: &Path) -> String {
    let p = dir.join("scene.kdl");
    std::fs::write(&p, SPHERE_AND_JULIA).unwrap();
    p.display().to_string()
}

#[test]
fn the_cost_layer_is_zero_off_every_box_and_higher_on_the_fractal() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(d.path());
    let out = path(d.path(), "c.exr");
    ok(&["render", &s, "-o", &out, "--aov", "cost,id,hit", "--quiet"]);
    let l = layers(&out);
    let names: Vec<&str> = l.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["cost.Y", "hit.Y", "id.geometry", "id.instance"]);
    let (cost, hit, geom) = (
        u32s(&l, "cost.Y"),
        f32s(&l, "hit.Y"),
        u32s(&l, "id.geometry"),
    );
    assert_eq!(cost.len(), 64 * 32);
    // The corners' rays enter no box: no work.
    for i in [0, 63, 64 * 31, 64 * 32 - 1] {
        assert_eq!(cost[i], 0, "corner pixel {i}");
    }
    // Every pixel that hits something tested at least its primitive.
    for (i, (&c, &h)) in cost.iter().zip(hit).enumerate() {
        assert!(h == 0.0 || c >= 1, "pixel {i} hits at no cost");
    }
    // Rays through a box that miss what is inside still cost.
    assert!(
        cost.iter().zip(hit).any(|(&c, &h)| h == 0.0 && c > 0),
        "no missing ray inside a box was counted"
    );
    // The sphere is the first geometry, the Julia set the second.
    let on = |geometry: u32| -> Vec<u32> {
        cost.iter()
            .zip(geom)
            .filter(|(_, &g)| g == geometry)
            .map(|(&c, _)| c)
            .collect()
    };
    let (sphere, julia) = (on(0), on(1));
    assert!(!sphere.is_empty() && !julia.is_empty());
    let sphere_max = *sphere.iter().max().unwrap();
    let julia_min = *julia.iter().min().unwrap();
    assert!(
        julia_min > sphere_max,
        "julia pixels cost {julia_min}.., sphere pixels ..{sphere_max}"
    );
}

#[test]
fn json_reports_the_layer_totals_and_the_png_is_a_normalised_heat_map() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(d.path());
    let exr = path(d.path(), "c.exr");
    let o = ok(&[
        "render", &s, "-o", &exr, "--aov", "cost", "--json", "--quiet",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let l = layers(&exr);
    let cost = u32s(&l, "cost.Y");
    let total: u64 = cost.iter().map(|&c| c as u64).sum();
    let max = *cost.iter().max().unwrap() as u64;
    assert_eq!(v["cost"]["total"].as_u64(), Some(total), "{v}");
    assert_eq!(v["cost"]["max_per_pixel"].as_u64(), Some(max), "{v}");
    assert!(total > max && max > 0);

    // Without the cost AOV the summary has no cost.
    let o = ok(&[
        "render",
        &s,
        "-o",
        &path(d.path(), "n.png"),
        "--json",
        "--quiet",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v.get("cost").is_none(), "{v}");

    let png = path(d.path(), "c.png");
    let o = ok(&["render", &s, "-o", &png, "--aov", "cost"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains(&format!("white = {max} units")),
        "the scale is printed: {e}"
    );
    let img = rootray::render::png::PngImage::decode(&std::fs::read(&png).unwrap()).unwrap();
    let px = |i: usize| &img.data[3 * i..3 * i + 3];
    let brightest = (0..64 * 32).max_by_key(|&i| cost[i]).unwrap();
    assert_eq!(px(brightest), [255, 255, 255], "the maximum is white");
    assert_eq!(px(0), [0, 0, 0], "zero cost is black");
    let mid = (0..64 * 32)
        .find(|&i| cost[i] > 0 && (cost[i] as u64) < max)
        .unwrap();
    assert!(px(mid) != [0, 0, 0] && px(mid) != [255, 255, 255]);

    // A heat map normalised over a crop would not match the whole image.
    let o = rootray(&[
        "render", &s, "-o", &png, "--aov", "cost", "--crop", "0", "0", "8", "8", "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

/// The cost layer of a shipped scene at 64x48.
fn cost_of(dir: &Path, name: &str, extra: &[&str]) -> Vec<u32> {
    let out = path(dir, &format!("{name}-{}.exr", extra.join("-")));
    let s = shipped_scene(name);
    let mut args = vec![
        "render", &s, "-o", &out, "--aov", "cost", "--width", "64", "--height", "48", "--quiet",
    ];
    args.extend_from_slice(extra);
    ok(&args);
    u32s(&layers(&out), "cost.Y").to_vec()
}

/// Fails with the number of pixels whose counts differ.
fn same(a: &[u32], b: &[u32], name: &str, what: &str) {
    let differ = a.iter().zip(b).filter(|(x, y)| x != y).count();
    assert!(
        a.len() == b.len() && differ == 0,
        "{name}: {what}: {differ} of {} pixels differ",
        a.len()
    );
}

#[test]
fn the_counts_do_not_depend_on_threads_or_backend() {
    let d = tempfile::tempdir().unwrap();
    // Overlapping boxes (CSG operands, instances, blob components) and
    // triangle meshes (Embree tests its triangles natively): the scenes
    // where a backend's own traversal would show.
    for name in ["csg.kdl", "instances.kdl", "blob-1000.kdl", "meshes.kdl"] {
        let one = cost_of(d.path(), name, &["--threads", "1", "--backend", "bvh"]);
        let two = cost_of(d.path(), name, &["--threads", "2", "--backend", "bvh"]);
        assert!(one.iter().any(|&c| c > 1), "{name}: no work counted");
        same(&one, &two, name, "threads 1 and 2");
        if rootray::accel::Backend::available().contains(&rootray::accel::Backend::Embree) {
            let embree = cost_of(d.path(), name, &["--threads", "2", "--backend", "embree"]);
            same(&one, &embree, name, "bvh and embree");
        }
    }
}

#[test]
fn a_default_exr_has_no_cost_layer() {
    let d = tempfile::tempdir().unwrap();
    let s = scene(d.path());
    let out = path(d.path(), "all.exr");
    ok(&["render", &s, "-o", &out, "--quiet"]);
    let l = layers(&out);
    assert!(l.channel("cost.Y").is_none());
    assert!(l.channel("depth.Z").is_some());
}
