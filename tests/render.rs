//! Renderer behaviour: known-pixel hits, thread-count determinism, backend
//! agreement of whole images, AOVs and atomic output.

mod common;

use std::sync::Arc;

use rootray::accel::{self, Backend};
use rootray::math::DVec3;
use rootray::render::aov::{primary_hit, Aov};
use rootray::render::{render, RenderRequest};
use rootray::scene::camera::Camera;
use rootray::shapes::sphere::Sphere;
use rootray::world::{Geometry, GeometryKind, Instance, Prototype, World};

fn request(w: u32, h: u32, spp: u32, aov: Aov, threads: usize) -> RenderRequest {
    RenderRequest {
        width: w,
        height: h,
        spp,
        aov,
        threads,
    }
}

fn unit_sphere_scene() -> rootray::scene::Scene {
    let world = World {
        prototypes: vec![Prototype {
            name: "s".into(),
            geometries: vec![Geometry {
                kind: GeometryKind::Shape(Arc::new(Sphere::new(DVec3::ZERO, 1.0))),
                material: 0,
            }],
        }],
        instances: vec![Instance {
            prototype: 0,
            transform: rootray::math::Transform::IDENTITY,
            material: None,
        }]
        .into(),
    };
    let mut scene = common::scene_of(world);
    scene.camera = Camera {
        position: DVec3::new(0.0, 0.0, 5.0),
        look_at: DVec3::ZERO,
        ..Camera::default()
    };
    scene
}

#[test]
fn center_pixel_hits_the_sphere_at_the_known_distance() {
    let scene = unit_sphere_scene();
    let frame = scene.camera.frame(101, 101).unwrap();
    for &backend in Backend::available() {
        let accel = accel::build(scene.world.clone(), backend).unwrap();
        let hit = primary_hit(accel.as_ref(), &frame, 50, 50).expect("center pixel hits");
        assert!((hit.t() - 4.0).abs() < 1e-12, "{backend}: t = {}", hit.t());
        assert!((hit.surface.normal - DVec3::Z).length() < 1e-12);
        // A corner pixel misses: the sphere subtends less than the 40° view.
        assert!(primary_hit(accel.as_ref(), &frame, 0, 0).is_none());
        // The silhouette is where it must be: the sphere's angular radius is
        // asin(1/5); pixels whose center ray is inside it hit, outside miss.
        let half = (20f64).to_radians().tan();
        for x in 50..101 {
            let sx = (2.0 * (x as f64 + 0.5) / 101.0 - 1.0) * half;
            let angle = sx.atan();
            let inside = angle < (0.2f64).asin();
            let margin = (angle - (0.2f64).asin()).abs();
            if margin > 1e-4 {
                assert_eq!(
                    primary_hit(accel.as_ref(), &frame, x, 50).is_some(),
                    inside,
                    "{backend}: x = {x}"
                );
            }
        }
    }
}

#[test]
fn images_are_identical_for_any_thread_count() {
    let scene = common::scene_of(common::mixed_world());
    for &backend in Backend::available() {
        let accel = accel::build(scene.world.clone(), backend).unwrap();
        let (one, _) = render(&scene, accel.as_ref(), &request(97, 61, 4, Aov::Color, 1)).unwrap();
        let (two, _) = render(&scene, accel.as_ref(), &request(97, 61, 4, Aov::Color, 2)).unwrap();
        let (three, _) =
            render(&scene, accel.as_ref(), &request(97, 61, 4, Aov::Color, 3)).unwrap();
        assert_eq!(one.pixels, two.pixels, "{backend}");
        assert_eq!(one.pixels, three.pixels, "{backend}");
    }
}

#[cfg(feature = "embree")]
#[test]
fn both_backends_render_the_same_image() {
    let scene = common::scene_of(common::mixed_world());
    let e = accel::build(scene.world.clone(), Backend::Embree).unwrap();
    let b = accel::build(scene.world.clone(), Backend::Bvh).unwrap();
    let (ie, se) = render(&scene, e.as_ref(), &request(160, 120, 1, Aov::Color, 0)).unwrap();
    let (ib, sb) = render(&scene, b.as_ref(), &request(160, 120, 1, Aov::Color, 0)).unwrap();
    assert_eq!(se.rays, sb.rays, "same rays traced");
    let differing = ie
        .to_rgb8()
        .chunks(3)
        .zip(ib.to_rgb8().chunks(3))
        .filter(|(a, b)| a != b)
        .count();
    assert!(differing <= 2, "{differing} pixels differ between backends");
}

#[test]
fn hit_aov_is_white_exactly_where_primary_rays_hit() {
    let scene = unit_sphere_scene();
    let accel = accel::build(scene.world.clone(), Backend::default_available()).unwrap();
    let (film, _) = render(&scene, accel.as_ref(), &request(41, 41, 1, Aov::Hit, 0)).unwrap();
    let frame = scene.camera.frame(41, 41).unwrap();
    let mut white = 0;
    for y in 0..41 {
        for x in 0..41 {
            let hit = primary_hit(accel.as_ref(), &frame, x, y).is_some();
            assert_eq!(film.get(x, y), DVec3::splat(if hit { 1.0 } else { 0.0 }));
            white += hit as u32;
        }
    }
    assert!(white > 100 && white < 41 * 41 / 2, "{white}");
    // Normal AOV at the center faces the camera: (0, 0, 1) -> (0.5, 0.5, 1).
    let (normals, _) = render(&scene, accel.as_ref(), &request(41, 41, 1, Aov::Normal, 0)).unwrap();
    assert!((normals.get(20, 20) - DVec3::new(0.5, 0.5, 1.0)).length() < 1e-3);
    let (depth, _) = render(&scene, accel.as_ref(), &request(41, 41, 1, Aov::Depth, 0)).unwrap();
    assert_eq!(depth.get(20, 20), DVec3::splat(1.0), "nearest hit is white");
    assert_eq!(depth.get(0, 0), DVec3::ZERO, "miss is black");
}

#[test]
fn png_output_is_atomic_and_complete() {
    let scene = unit_sphere_scene();
    let accel = accel::build(scene.world.clone(), Backend::default_available()).unwrap();
    let (film, _) = render(&scene, accel.as_ref(), &request(32, 24, 1, Aov::Color, 0)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.png");
    film.write_png(&out).unwrap();
    let back = image::open(&out).unwrap().to_rgb8();
    assert_eq!(back.dimensions(), (32, 24));
    assert_eq!(back.into_raw(), film.to_rgb8());
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "no temp file is left: {leftovers:?}");
    // A directory that does not exist: an error, and nothing written.
    let bad = dir.path().join("missing").join("b.png");
    assert!(film.write_png(&bad).is_err());
    assert!(!bad.exists());
}
