//! Both backends give the same hits (object and t) on a world built in code
//! with spheres, a plane and instanced meshes under affine transforms.
#![cfg(feature = "embree")]

mod common;

use rootray::accel::{self, Backend};
use rootray::render::aov::primary_hit;

#[test]
fn primary_hits_match_between_backends() {
    let scene = common::scene_of(common::mixed_world());
    let embree = accel::build(scene.world.clone(), Backend::Embree).unwrap();
    let bvh = accel::build(scene.world.clone(), Backend::Bvh).unwrap();
    let (w, h) = (320, 240);
    let frame = scene.camera.frame(w, h).unwrap();
    let (mut hits, mut ties) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            let a = primary_hit(embree.as_ref(), &frame, x, y);
            let b = primary_hit(bvh.as_ref(), &frame, x, y);
            match (a, b) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    hits += 1;
                    let rel = (a.t() - b.t()).abs() / a.t().abs().max(1e-300);
                    assert!(rel <= 1e-6, "pixel {x},{y}: t {} vs {}", a.t(), b.t());
                    if a.prim != b.prim {
                        // Only a shared triangle edge may pick a different
                        // triangle of the same mesh at (nearly) the same t.
                        assert_eq!(
                            (a.prim.instance, a.prim.geometry),
                            (b.prim.instance, b.prim.geometry),
                            "pixel {x},{y}"
                        );
                        ties += 1;
                    }
                }
                (a, b) => panic!("pixel {x},{y}: embree {a:?} vs bvh {b:?}"),
            }
        }
    }
    assert!(
        hits > w * h / 3,
        "scene should cover the image, got {hits} hits"
    );
    assert!(ties * 1000 <= hits, "{ties} edge ties in {hits} hits");
}

#[test]
fn shadow_queries_match_between_backends() {
    let scene = common::scene_of(common::mixed_world());
    let embree = accel::build(scene.world.clone(), Backend::Embree).unwrap();
    let bvh = accel::build(scene.world.clone(), Backend::Bvh).unwrap();
    let frame = scene.camera.frame(160, 120).unwrap();
    let light = rootray::math::DVec3::new(4.0, 8.0, 6.0);
    let mut occluded = 0;
    for y in 0..120 {
        for x in 0..160 {
            let Some(hit) = primary_hit(bvh.as_ref(), &frame, x, y) else {
                continue;
            };
            let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
            let sp = scene.world.interaction(&ray, &hit);
            let d = light - sp.p;
            let shadow = rootray::math::Ray::new(sp.spawn_origin(d), d).rounded_to_f32();
            let (a, b) = (
                embree.occluded(&shadow, 0.0, 1.0),
                bvh.occluded(&shadow, 0.0, 1.0),
            );
            assert_eq!(a, b, "pixel {x},{y}");
            occluded += a as u32;
        }
    }
    assert!(occluded > 100, "the scene casts shadows ({occluded})");
}
