//! Packet queries (`Accel::intersect_packet`) give every lane exactly the hit
//! of its own ray asked alone, on both backends: packets whose lanes hit
//! different primitives (user geometry directly attached and instanced,
//! instanced and directly attached triangles, misses), packets of every
//! length, and whole renders with packets on and off.

mod common;

use std::sync::Arc;

use rootray::accel::{self, Accel};
use rootray::math::{DVec3, Ray, Transform};
use rootray::shapes::sphere::Sphere;
use rootray::world::{Geometry, GeometryKind, Hit, Instance, Prototype, World};

/// Two spheres and the icosahedron mesh, each placed once without a
/// transform (attached directly to Embree's top scene).
fn direct_world() -> World {
    let proto = |kind| Prototype {
        name: "p".into(),
        geometries: vec![Geometry { kind, material: 0 }],
    };
    let place = |prototype, transform| Instance {
        prototype,
        transform,
        material: None,
    };
    World {
        prototypes: vec![
            proto(GeometryKind::Shape(Arc::new(Sphere::new(
                DVec3::new(-2.5, 1.0, 0.0),
                1.0,
            )))),
            proto(GeometryKind::Shape(Arc::new(Sphere::new(
                DVec3::new(2.5, 1.0, 0.0),
                1.0,
            )))),
            proto(GeometryKind::Mesh(Arc::new(common::icosahedron()))),
        ],
        instances: vec![
            place(0, Transform::IDENTITY),
            place(1, Transform::IDENTITY),
            place(2, Transform::IDENTITY),
        ]
        .into(),
    }
}

/// Rays from the camera of [`common::scene_of`] toward each of `targets`.
fn rays_toward(targets: &[DVec3]) -> Vec<Ray> {
    let eye = DVec3::new(0.0, 3.0, 8.0);
    targets
        .iter()
        .map(|&t| Ray::new(eye, t - eye).rounded_to_f32())
        .collect()
}

/// The lanes' hits of one packet query, checked against single queries;
/// returns them.
fn check_packet(accel: &dyn Accel, rays: &[Ray], t_min: f64, t_max: f64) -> Vec<Option<Hit>> {
    let mut out = vec![None; rays.len()];
    accel.intersect_packet(rays, t_min, t_max, &mut out);
    for (lane, (ray, hit)) in rays.iter().zip(&out).enumerate() {
        assert_eq!(
            *hit,
            accel.intersect(ray, t_min, t_max),
            "{} lane {lane} of {}",
            accel.backend(),
            rays.len()
        );
    }
    out
}

fn builds(world: World) -> Vec<Box<dyn Accel>> {
    let world = Arc::new(world);
    accel::Backend::available()
        .iter()
        .map(|&b| accel::build(world.clone(), b).unwrap())
        .collect()
}

/// Distinct primitives hit among `hits`.
fn distinct(hits: &[Option<Hit>]) -> usize {
    let mut prims: Vec<_> = hits.iter().flatten().map(|h| h.prim).collect();
    prims.sort();
    prims.dedup();
    prims.len()
}

#[test]
fn each_lane_of_a_mixed_packet_gets_its_own_hit() {
    // Toward the five instanced spheres (x = -4..4, y 1, z 0), the tops of
    // the five instanced icosahedra behind them (z -3; turned, some are
    // missed), the ground plane and the sky: a packet of 8 and one of 4.
    let mut targets = Vec::new();
    for i in 0..5 {
        let x = -4.0 + 2.0 * i as f64;
        targets.push(DVec3::new(x, 1.0, 0.0));
        targets.push(DVec3::new(x, 1.9, -3.0));
    }
    targets.push(DVec3::new(0.5, 0.0, 5.0));
    targets.push(DVec3::new(0.0, 30.0, -10.0));
    let rays = rays_toward(&targets);
    for accel in builds(common::mixed_world()) {
        let hits = check_packet(accel.as_ref(), &rays, 0.0, f64::INFINITY);
        assert!(hits[11].is_none(), "the sky ray misses");
        // Five spheres, the ground and icosahedra (instances 2, 4, ...)
        // that are not hidden, one primitive each.
        let triangles = hits
            .iter()
            .flatten()
            .filter(|h| h.prim.instance > 0 && h.prim.instance % 2 == 0)
            .count();
        assert!(triangles >= 2, "{}: {hits:?}", accel.backend());
        assert_eq!(distinct(&hits), 6 + triangles, "{}", accel.backend());
        // Reversed, each ray in another lane.
        let reversed: Vec<Ray> = rays.iter().rev().copied().collect();
        let back = check_packet(accel.as_ref(), &reversed, 0.0, f64::INFINITY);
        assert!(back.iter().rev().eq(hits.iter()));
    }
}

#[test]
fn directly_attached_triangles_and_shapes_in_one_packet() {
    let targets = [
        DVec3::new(-2.5, 1.0, 0.0),
        DVec3::new(0.0, 0.3, 0.0),
        DVec3::new(2.5, 1.0, 0.0),
        DVec3::new(0.2, -0.4, 0.3),
        DVec3::new(0.0, 10.0, -50.0),
        DVec3::new(-2.3, 1.5, 0.2),
        DVec3::new(-0.4, 0.5, 0.6),
        DVec3::new(2.8, 0.7, 0.1),
    ];
    let rays = rays_toward(&targets);
    for accel in builds(direct_world()) {
        let hits = check_packet(accel.as_ref(), &rays, 0.0, f64::INFINITY);
        assert!(hits[4].is_none());
        let triangles = hits
            .iter()
            .flatten()
            .filter(|h| h.prim.instance == 2)
            .count();
        assert_eq!(triangles, 3, "{}", accel.backend());
        // Different triangles and both spheres: 3 + 2 distinct at least.
        assert!(distinct(&hits) >= 5, "{}: {hits:?}", accel.backend());
    }
}

#[test]
fn packets_of_every_length_and_a_t_range() {
    // Rays of consecutive pixels of a row across the mixed world, in
    // packets of 1 to 40 (partial packets, more than one packet per call).
    let scene = common::scene_of(common::mixed_world());
    let frame = scene.camera.frame(96, 72).unwrap();
    for accel in builds((*scene.world).clone()) {
        for y in [20, 36, 50] {
            let row: Vec<Ray> = (0..96)
                .map(|x| frame.ray(x as f64 + 0.5, y as f64 + 0.5))
                .collect();
            for len in 1..=40 {
                for start in (0..96 - len).step_by(37) {
                    check_packet(accel.as_ref(), &row[start..start + len], 0.0, f64::INFINITY);
                }
            }
            // A t range that cuts some lanes' nearest hit away.
            check_packet(accel.as_ref(), &row, 7.5, 9.0);
        }
    }
}

/// The scene rendered with Embree packets on, off and on the BVH backend
/// at `width` x `height`: checks the three are the same pixels and returns
/// the packet render's, and the packet build (for its settings).
#[cfg(feature = "embree")]
fn renders_with_packets_on_and_off(
    scene: &rootray::scene::Scene,
    width: u32,
    height: u32,
) -> (Vec<DVec3>, Box<dyn Accel>) {
    use rootray::accel::{Backend, BuildOptions};
    use rootray::render::aov::Aov;
    use rootray::render::{render, RenderRequest};
    let options = |packets| BuildOptions {
        packets,
        ..BuildOptions::default()
    };
    let on = accel::build_with(scene.world.clone(), Backend::Embree, &options(true)).unwrap();
    let off = accel::build_with(scene.world.clone(), Backend::Embree, &options(false)).unwrap();
    let bvh = accel::build(scene.world.clone(), Backend::Bvh).unwrap();
    let req = RenderRequest {
        width,
        height,
        spp: 1,
        aov: Aov::Color,
        threads: 2,
    };
    let (a, _) = render(scene, on.as_ref(), &req).unwrap();
    let (b, _) = render(scene, off.as_ref(), &req).unwrap();
    let (c, _) = render(scene, bvh.as_ref(), &req).unwrap();
    assert!(a.pixels == b.pixels, "packets on and off differ");
    assert!(a.pixels == c.pixels, "embree packets and bvh differ");
    (a.pixels, on)
}

#[test]
#[cfg(feature = "embree")]
fn renders_match_with_packets_on_and_off() {
    let scene = common::scene_of(common::mixed_world());
    let (pixels, _) = renders_with_packets_on_and_off(&scene, 90, 70);
    assert!(pixels.iter().any(|p| *p != scene.background));
}

#[test]
fn occlusion_packets_match_single_rays() {
    // Shadow rays from hit points of a row toward a light, each lane with
    // its own end: some blocked by a sphere or an icosahedron, some free,
    // some ending short of the blocker.
    let scene = common::scene_of(common::mixed_world());
    let frame = scene.camera.frame(96, 72).unwrap();
    let light = DVec3::new(4.0, 8.0, 6.0);
    for accel in builds((*scene.world).clone()) {
        let (mut blocked_lanes, mut free_lanes) = (0, 0);
        for y in [30, 40, 50, 60] {
            let mut rays = Vec::new();
            let mut ends = Vec::new();
            for x in 0..96 {
                let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
                let Some(hit) = accel.intersect(&ray, 0.0, f64::INFINITY) else {
                    continue;
                };
                let sp = scene.world.interaction(&ray, &hit);
                let to = light - sp.p;
                let shadow = sp.spawn_ray(to.normalize());
                rays.push(shadow);
                // Every third lane ends halfway to the light.
                ends.push(if x % 3 == 0 {
                    0.5 * to.length()
                } else {
                    to.length()
                });
            }
            for len in [1, 5, 8, 13, rays.len()] {
                let (rays, ends) = (&rays[..len], &ends[..len]);
                let mut out = vec![false; len];
                accel.occluded_packet(rays, 0.0, ends, &mut out);
                for (lane, ((ray, &end), &blocked)) in rays.iter().zip(ends).zip(&out).enumerate() {
                    assert_eq!(
                        blocked,
                        accel.occluded(ray, 0.0, end),
                        "{} lane {lane} of {len}",
                        accel.backend()
                    );
                    if blocked {
                        blocked_lanes += 1;
                    } else {
                        free_lanes += 1;
                    }
                }
            }
        }
        assert!(
            blocked_lanes > 20 && free_lanes > 20,
            "{blocked_lanes} {free_lanes}"
        );
    }
}

/// The race's Julia set (its escape test and estimate run in SIMD lanes
/// where the CPU has AVX2), seen from 4 units with the pixel footprint of a
/// 160-pixel-wide image.
fn julia(
) -> rootray::fractal::distance::DistanceEstimated<rootray::fractal::escape::QuaternionJulia> {
    use rootray::fractal::distance::DistanceEstimated;
    use rootray::fractal::escape::QuaternionJulia;
    let set = QuaternionJulia {
        c: [-0.083, 0.0, 0.83, -0.025],
        iterations: 8,
        slice: 0.0,
    };
    DistanceEstimated::new(set, 1e-6).with_pixel_angle(0.785 / 160.0)
}

/// Rays of a few image rows from `eye` toward the set, with the `t` range
/// of a packet lane: `keep` is short of some hits, and some rays start past
/// the set's near side.
fn julia_group_rays(eye: DVec3) -> Vec<rootray::shapes::GroupRay> {
    let mut rays = Vec::new();
    for y in 0..6 {
        for x in 0..40 {
            let target = DVec3::new(-1.3 + x as f64 * 0.065, -0.9 + y as f64 * 0.3, 0.0);
            let ray = Ray::new(eye, target - eye);
            let k = rays.len();
            rays.push(rootray::shapes::GroupRay {
                ray,
                t_min: if k % 11 == 0 { 0.9 } else { 0.0 },
                t_max: f64::INFINITY,
                keep: if k % 7 == 0 { 0.62 } else { f64::INFINITY },
            });
        }
    }
    rays
}

/// A group traced together gives each ray the hit (and occlusion) it gets
/// alone, bit for bit: the shape itself and under a transform, for groups
/// of every length up to the widest packet and beyond.
#[test]
fn julia_groups_match_single_rays() {
    use rootray::shapes::placed::Placed;
    use rootray::shapes::{GroupRay, Shape};
    let julia = Arc::new(julia());
    let turned = Transform::rotate(DVec3::Y, 30.0).unwrap();
    let placed = Placed::new(julia.clone(), turned, None);
    let shapes: [(&str, &dyn Shape); 2] = [("julia", julia.as_ref()), ("placed", &placed)];
    let rays = julia_group_rays(DVec3::new(0.0, 0.6, 2.6));
    for (name, shape) in shapes {
        let (mut hits, mut blocked) = (0, 0);
        for len in [1, 2, 3, 5, 8, 16, 23] {
            for group in rays.chunks(len) {
                let mut out = vec![None; group.len()];
                shape.intersect_group(group, &mut out);
                let mut occ = vec![false; group.len()];
                let ends: Vec<GroupRay> = group
                    .iter()
                    .map(|r| GroupRay { t_max: 2.2, ..*r })
                    .collect();
                shape.occluded_group(&ends, &mut occ);
                for (i, r) in group.iter().enumerate() {
                    let alone = shape.intersect_before(&r.ray, r.t_min, r.t_max, r.keep);
                    assert_eq!(out[i], alone, "{name} ray {i} of {len}");
                    assert_eq!(
                        occ[i],
                        shape.occluded(&r.ray, r.t_min, 2.2),
                        "{name} shadow {i} of {len}"
                    );
                    hits += alone.is_some() as usize;
                    blocked += occ[i] as usize;
                }
            }
        }
        // Hits, misses, and segments that end short of the set all occur.
        let total = 7 * rays.len();
        assert!(
            hits > total / 10 && hits < total * 9 / 10,
            "{name}: {hits} of {total}"
        );
        assert!(
            blocked > hits / 2 && blocked < total,
            "{name}: {blocked} of {total}"
        );
    }
}

/// A Julia set's renders are the same with packets (its marches four rays
/// at a time, its shadow rays in packets) and without, and on the BVH
/// backend.
#[test]
#[cfg(feature = "embree")]
fn julia_renders_match_with_packets_on_and_off() {
    let proto = Prototype {
        name: "julia".into(),
        geometries: vec![Geometry {
            kind: GeometryKind::Shape(Arc::new(julia())),
            material: 1,
        }],
    };
    let mut world = common::mixed_world();
    let turned = Transform::translate(DVec3::new(0.0, 2.4, 1.5))
        .then(&Transform::rotate(DVec3::Y, 30.0).unwrap());
    world.prototypes.push(proto);
    let mut instances: Vec<Instance> = world
        .instances
        .iter()
        .map(|p| Instance {
            prototype: p.prototype,
            transform: p.transform,
            material: p.material,
        })
        .collect();
    instances.push(Instance {
        prototype: world.prototypes.len() as u32 - 1,
        transform: turned,
        material: None,
    });
    world.instances = instances.into();
    let scene = common::scene_of(world);
    let (pixels, on) = renders_with_packets_on_and_off(&scene, 96, 72);
    assert!(on.traces_packets());
    #[cfg(target_arch = "x86_64")]
    assert_eq!(
        on.traces_shadow_packets(),
        std::is_x86_feature_detected!("avx2"),
        "shadow packets where the set runs in lanes"
    );
    // The set covers a good part of the image.
    let plain = common::scene_of(common::mixed_world());
    let (without, _) = renders_with_packets_on_and_off(&plain, 96, 72);
    let covered = pixels.iter().zip(&without).filter(|(p, q)| p != q).count();
    assert!(covered > 500, "{covered} pixels show the set");
}
