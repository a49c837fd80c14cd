//! The scenes of the BVH benchmark: scene files, bare mesh files (framed by
//! a default camera), and generated ones named `builtin:NAME`, so any scene
//! can be measured without an asset on disk.

use std::path::{Path, PathBuf};

use crate::bench::bvh::BvhBenchError;
use crate::math::DVec3;
use crate::scene::{self, Camera, Scene};

/// The `builtin:` scenes: a ≥ 1M-triangle single mesh, a gradient-fBm
/// terrain of 724² cells meshed into 1,048,352 triangles (the same bits on
/// every machine: the terrain generator is seeded integer hashing).
pub const BUILTINS: &[(&str, &str)] = &[(
    "terrain-1m",
    "terrain { generator \"gradient-fbm\"; resolution 724; octaves 10; frequency 3; \
     extent 20; height 2; seed 7; trace \"mesh\" }",
)];

/// A scene to measure, as named on the command line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SceneSpec {
    File(PathBuf),
    Builtin(&'static str),
}

impl SceneSpec {
    /// `builtin:NAME` or a path.
    pub fn parse(s: &str) -> Result<Self, BvhBenchError> {
        match s.strip_prefix("builtin:") {
            Some(name) => BUILTINS
                .iter()
                .find(|b| b.0 == name)
                .map(|b| SceneSpec::Builtin(b.0))
                .ok_or_else(|| {
                    let names: Vec<&str> = BUILTINS.iter().map(|b| b.0).collect();
                    BvhBenchError::UnknownBuiltin(name.to_string(), names.join(", "))
                }),
            None => Ok(SceneSpec::File(PathBuf::from(s))),
        }
    }

    pub fn name(&self) -> String {
        match self {
            SceneSpec::File(p) => p
                .file_stem()
                .map_or_else(|| p.display().to_string(), |s| s.to_string_lossy().into()),
            SceneSpec::Builtin(n) => n.to_string(),
        }
    }

    /// The file this scene needs, if any.
    pub fn path(&self) -> Option<&Path> {
        match self {
            SceneSpec::File(p) => Some(p),
            SceneSpec::Builtin(_) => None,
        }
    }

    pub fn load(&self) -> Result<Scene, BvhBenchError> {
        match self {
            SceneSpec::File(p) if is_mesh_file(p) => mesh_scene(p),
            SceneSpec::File(p) => Ok(scene::load(p)?),
            SceneSpec::Builtin(name) => {
                let text = BUILTINS.iter().find(|b| b.0 == *name).map_or("", |b| b.1);
                framed(scene::format::load_str(
                    text,
                    Path::new(&format!("builtin:{name}")),
                )?)
            }
        }
    }
}

/// The set run when no scene is named, from the repository root: the
/// bunny and the glTF engine (`scripts/fetch-assets.sh`), the 1M-triangle
/// terrain mesh, and a scene of implicit surfaces only (user geometry).
pub fn default_specs() -> Vec<SceneSpec> {
    vec![
        SceneSpec::File("assets/bunny.obj".into()),
        SceneSpec::File("assets/assimp/glb/2CylinderEngine.glb".into()),
        SceneSpec::Builtin("terrain-1m"),
        SceneSpec::File("scenes/quadrics.kdl".into()),
    ]
}

fn is_mesh_file(p: &Path) -> bool {
    let ext = p
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    matches!(ext.as_str(), "obj" | "gltf" | "glb")
}

/// A mesh file alone: the file as the only primitive, the camera framing
/// its bounds.
fn mesh_scene(path: &Path) -> Result<Scene, BvhBenchError> {
    let abs = std::fs::canonicalize(path).map_err(|e| BvhBenchError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let quoted = abs
        .display()
        .to_string()
        .replace('\\', "\\\\")
        .replace('"', "\\\"");
    framed(scene::format::load_str(
        &format!("mesh \"{quoted}\"\n"),
        path,
    )?)
}

/// The scene with a camera that sees all of its bounds at a 4:3 aspect,
/// from the front, above and to the right: the camera backs off along the
/// view until every corner of the box is inside the frustum.
fn framed(mut scene: Scene) -> Result<Scene, BvhBenchError> {
    let b = scene.world.bounds();
    if b.is_empty() || !b.is_finite() {
        return Err(BvhBenchError::Unframeable(scene.path.clone()));
    }
    let fov: f64 = 40.0;
    let tan_v = (0.5 * fov.to_radians()).tan();
    let tan_h = tan_v * 4.0 / 3.0;
    let center = b.center();
    let back = DVec3::new(0.35, 0.6, 1.0).normalize();
    let forward = -back;
    let right = forward.cross(DVec3::Y).normalize();
    let up = right.cross(forward);
    // A corner at offset o from the centre is inside when the camera is at
    // least `|o·right| / tan_h - o·forward` (and the same vertically) back.
    let distance = b
        .corners()
        .iter()
        .map(|&c| {
            let o = c - center;
            let along = o.dot(forward);
            (o.dot(right).abs() / tan_h - along).max(o.dot(up).abs() / tan_v - along)
        })
        .fold(0.0, f64::max)
        * 1.05;
    let distance = if distance > 0.0 { distance } else { 1.0 };
    scene.camera = Camera {
        position: center + distance * back,
        look_at: center,
        fov,
        ..Camera::default()
    };
    Ok(scene)
}
