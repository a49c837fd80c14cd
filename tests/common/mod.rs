//! Scenes built in code, shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rootray::math::{DVec3, Transform};
use rootray::scene::camera::Camera;
use rootray::scene::light::Light;
use rootray::scene::material::Material;
use rootray::scene::{RenderOptions, Scene};
use rootray::shapes::mesh::TriangleMesh;
use rootray::shapes::plane::Plane;
use rootray::shapes::sphere::Sphere;
use rootray::world::{Geometry, GeometryKind, Instance, Prototype, World};

/// An icosahedron of radius 1 (12 vertices, 20 faces).
pub fn icosahedron() -> TriangleMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let raw = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let positions = raw
        .iter()
        .map(|p: &[f64; 3]| {
            let v = DVec3::from(*p).normalize();
            [v.x as f32, v.y as f32, v.z as f32]
        })
        .collect();
    let indices = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let mut m = TriangleMesh {
        name: "icosahedron".into(),
        positions,
        indices,
        normals: None,
        texcoords: None,
    };
    m.validate().unwrap();
    m
}

fn proto(name: &str, kind: GeometryKind, material: u32) -> Prototype {
    Prototype {
        name: name.into(),
        geometries: vec![Geometry { kind, material }],
    }
}

fn place(prototype: u32, transform: Transform) -> Instance {
    Instance {
        prototype,
        transform,
        material: None,
    }
}

/// Spheres, a plane and instanced meshes under rotation, non-uniform scale
/// and translation.
pub fn mixed_world() -> World {
    let prototypes = vec![
        proto(
            "ground",
            GeometryKind::Shape(Arc::new(Plane::new(DVec3::ZERO, DVec3::Y, 20.0))),
            0,
        ),
        proto(
            "ball",
            GeometryKind::Shape(Arc::new(Sphere::new(DVec3::ZERO, 1.0))),
            1,
        ),
        proto("ico", GeometryKind::Mesh(Arc::new(icosahedron())), 2),
    ];
    let mut instances = vec![place(0, Transform::IDENTITY)];
    for i in 0..5 {
        let x = -4.0 + 2.0 * i as f64;
        instances.push(place(1, Transform::translate(DVec3::new(x, 1.0, 0.0))));
        let squash = Transform::scale(DVec3::new(0.8, 1.2, 0.6)).unwrap();
        let spin = Transform::rotate(DVec3::new(1.0, 1.0, 0.0), 17.0 * i as f64).unwrap();
        let at = Transform::translate(DVec3::new(x, 1.0, -3.0));
        instances.push(place(2, at.then(&spin.then(&squash))));
    }
    World {
        prototypes,
        instances: instances.into(),
    }
}

pub fn scene_of(world: World) -> Scene {
    Scene {
        path: "in-code".into(),
        camera: Camera {
            position: DVec3::new(0.0, 3.0, 8.0),
            look_at: DVec3::new(0.0, 0.8, -1.0),
            ..Camera::default()
        },
        lights: vec![
            Light::Point {
                position: DVec3::new(4.0, 8.0, 6.0),
                color: DVec3::splat(1.0),
                falloff: false,
            },
            Light::Directional {
                direction: DVec3::new(-1.0, -2.0, -1.0),
                color: DVec3::splat(0.4),
            },
        ],
        materials: vec![
            Material {
                reflect: 0.3,
                ..Material::default()
            },
            Material {
                color: DVec3::new(0.9, 0.2, 0.2),
                specular: 0.5,
                ..Material::default()
            },
            Material {
                color: DVec3::new(0.2, 0.4, 0.9),
                ..Material::default()
            },
        ],
        material_names: vec!["floor".into(), "red".into(), "blue".into()],
        background: DVec3::new(0.1, 0.1, 0.15),
        options: RenderOptions {
            width: 96,
            height: 72,
            spp: 1,
            max_depth: 3,
            ..RenderOptions::default()
        },
        world: Arc::new(world),
    }
}

/// The files below `dir`, at any depth, whose extension is `ext`, sorted.
pub fn files_with_extension(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut dirs = vec![dir.to_path_buf()];
    while let Some(d) = dirs.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|e| e == ext) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

#[cfg(feature = "cli")]
/// Runs the `rootray` binary with `args` (no backtrace variable, so a panic
/// would show as one, not as a test-harness setting).
pub fn rootray(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_rootray"))
        .args(args)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("run rootray")
}

#[cfg(feature = "cli")]
/// The path of a shipped scene, as a string for [`rootray`]'s arguments.
pub fn shipped_scene(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
        .display()
        .to_string()
}
