//! The targets: one per input class of issue 19.

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use rootray::accel::Backend;
use rootray::poly::{SolveMode, Solver};
use rootray::render::aov::Aov;
use rootray::render::RenderRequest;
use rootray::scene::import::ImportError;

// The `roots` command's reader lives in the CLI, which the library does
// not export; the fuzzer compiles the same file.
#[allow(dead_code)]
#[path = "../../src/cli/roots_input.rs"]
mod roots_input;

/// The scene's path: the shipped scenes' directory, so `mesh
/// "meshes/icosphere.obj"` resolves.
fn scene_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/fuzz.kdl")
}

/// A scene: decoded, its BVH built, rendered at 4x3 (one thread, one sample),
/// where the crashes were (traversal depth, bounds).
pub fn scene(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scene) = rootray::scene::format::load_str(text, &scene_path()) else {
        return;
    };
    let Ok(accel) = rootray::accel::build(scene.world.clone(), Backend::Bvh) else {
        return;
    };
    let req = RenderRequest {
        width: 4,
        height: 3,
        spp: 1,
        aov: Aov::Color,
        threads: 1,
    };
    let _ = rootray::render::render(&scene, accel.as_ref(), &req);
}

/// An equation string, through both parsers (`algebraic`, expanded to a
/// polynomial; `implicit`, compiled to a tape).
pub fn equation(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let params = [("a".to_string(), 0.5), ("k".to_string(), 2.0)];
    let _ = rootray::shapes::algebraic::parse::parse(text, &params);
    let params: HashMap<String, f64> = params.into_iter().collect();
    let _ = rootray::implicit::parse::compile(text, &params);
}

/// The `roots` command's input, through every solver, on a finite and an
/// infinite interval.
pub fn roots(data: &[u8]) {
    for solver in [
        Solver::Auto,
        Solver::Analytic,
        Solver::Laguerre,
        Solver::Sturm,
        Solver::Yuksel,
    ] {
        for interval in [(-10.0, 10.0), (f64::NEG_INFINITY, f64::INFINITY)] {
            for mode in [SolveMode::All, SolveMode::First] {
                let _ = roots_input::run_roots_cli(data, std::io::sink(), solver, interval, mode);
            }
        }
    }
}

/// A scratch directory for mesh files, one per process.
fn scratch() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().expect("scratch directory"))
        .path()
}

/// Imports `data` as the mesh file `name`; the importer's own panic guard
/// turns a panic into an error, which is a finding here.
fn import(name: &str, data: &[u8]) {
    let path = scratch().join(name);
    let mut f = std::fs::File::create(&path).expect("scratch file");
    f.write_all(data).expect("scratch write");
    drop(f);
    if let Err(ImportError::Panic(msg)) = rootray::scene::import::import(&path) {
        panic!("importer panicked: {msg}");
    }
}

/// An OBJ file (its `mtllib` may name a file of the scratch directory).
pub fn obj(data: &[u8]) {
    import("f.obj", data);
}

/// A glTF file: text when it starts with `{`, else binary GLB.
pub fn gltf(data: &[u8]) {
    let name = if data.first() == Some(&b'{') {
        "f.gltf"
    } else {
        "f.glb"
    };
    import(name, data);
}

/// A target: bytes in, nothing out; failing is panicking or worse.
pub type Target = fn(&[u8]);

/// Every target by name, for the harness.
pub const ALL: &[(&str, Target)] = &[
    ("scene", scene),
    ("equation", equation),
    ("roots", roots),
    ("obj", obj),
    ("gltf", gltf),
];
