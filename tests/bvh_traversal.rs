//! Keeps the obvhs traversal case that made the BVH backend normalise ray
//! directions: a shadow ray starting inside a CSG box with a direction of
//! length ~50 (toward a point light), which obvhs 0.4's CWBVH test missed.

use std::sync::Arc;

use rootray::accel::{self, Backend};
use rootray::csg::{Csg, CsgOp};
use rootray::math::{DVec3, Ray, Transform};
use rootray::shapes::cuboid::Cuboid;
use rootray::shapes::sphere::Sphere;
use rootray::shapes::Shape;
use rootray::world::{Geometry, GeometryKind, Instance, Prototype, World};

#[test]
fn long_direction_from_inside_a_leaf_box_is_not_culled() {
    let csg: Arc<dyn Shape> = Arc::new(Csg::new(
        CsgOp::Intersection,
        Arc::new(Cuboid::new(
            DVec3::new(0.0, 0.0, -0.2),
            DVec3::new(0.4, 0.4, 0.2),
        )),
        Arc::new(Sphere::new(DVec3::new(0.2, 0.2, 0.0), 0.27)),
    ));
    let ball: Arc<dyn Shape> = Arc::new(Sphere::new(DVec3::new(-0.3, 0.22, 0.0), 0.22));
    let geometries = [ball, csg]
        .into_iter()
        .map(|s| Geometry {
            kind: GeometryKind::Shape(s),
            material: 0,
        })
        .collect();
    let world = Arc::new(World {
        prototypes: vec![Prototype {
            name: "thing".into(),
            geometries,
        }],
        instances: vec![Instance {
            prototype: 0,
            transform: Transform::IDENTITY,
            material: None,
        }]
        .into(),
    });
    let ray = Ray::new(
        DVec3::new(
            0.3816974408895466,
            0.21259883289388354,
            -0.19931561297222444,
        ),
        DVec3::new(-25.523903913382853, 39.637203216552734, -20.605907922758657),
    )
    .rounded_to_f32();
    let direct = world.geometry(rootray::world::PrimRef {
        instance: 0,
        geometry: 1,
        prim: 0,
    });
    let t = direct
        .intersect(0, &ray, 0.0, 1.0)
        .expect("the ray leaves the solid at a small t")
        .t;
    for &backend in Backend::available() {
        let accel = accel::build(world.clone(), backend).unwrap();
        assert_eq!(
            accel.intersect(&ray, 0.0, 1.0).map(|h| h.t()),
            Some(t),
            "{backend}"
        );
        assert!(accel.occluded(&ray, 0.0, 1.0), "{backend}");
    }
}

/// obvhs 0.4's CWBVH node test floors a box's entry t at 1e-4, so a ray
/// that leaves a box within 1e-4 of its origin never visits it: a shadow
/// ray starting just inside a box face must still find the exit, on both
/// backends, at every distance from the face down to one ulp, and in an
/// instance scaled by 1e-3 (the floor is in the BVH's own units).
#[test]
fn a_box_left_within_1e_4_of_the_origin_is_visited() {
    for scale in [1.0, 1e-3] {
        let cube: Arc<dyn Shape> = Arc::new(Cuboid::new(DVec3::splat(-1.0), DVec3::splat(1.0)));
        let world = Arc::new(World {
            prototypes: vec![Prototype {
                name: "cube".into(),
                geometries: vec![Geometry {
                    kind: GeometryKind::Shape(cube),
                    material: 0,
                }],
            }],
            instances: vec![Instance {
                prototype: 0,
                transform: Transform::scale(DVec3::splat(scale)).unwrap(),
                material: None,
            }]
            .into(),
        });
        for &backend in Backend::available() {
            let a = accel::build(world.clone(), backend).unwrap();
            for depth in [1e-3, 3e-5, 1e-7, 1e-12] {
                let ray = Ray::new(
                    DVec3::new(-0.8, -1.0 + depth, 0.9) * scale,
                    DVec3::new(-0.5, -0.7, 0.6),
                );
                let h = a.intersect(&ray, 0.0, f64::INFINITY);
                assert!(
                    h.is_some(),
                    "{backend}, scale {scale}, {depth} inside the face: no exit found"
                );
                assert!(
                    a.occluded(&ray, 0.0, f64::INFINITY),
                    "{backend}, scale {scale}, {depth}"
                );
            }
        }
    }
}

/// Rays exactly parallel to an axis (direction components of +0 and -0):
/// both backends hit a sphere straight ahead, alone in the scene and among
/// others, placed directly and through an instance.
#[test]
fn axis_parallel_rays_hit_on_both_backends() {
    let ball = |c: DVec3| -> Geometry {
        Geometry {
            kind: GeometryKind::Shape(Arc::new(Sphere::new(c, 0.5))),
            material: 0,
        }
    };
    let scenes = [
        vec![ball(DVec3::new(0.0, -4.0, 0.0))],
        vec![
            ball(DVec3::new(0.0, -4.0, 0.0)),
            ball(DVec3::new(2.0, 1.0, -3.0)),
            ball(DVec3::new(-2.0, 0.5, 1.0)),
        ],
    ];
    for geometries in scenes {
        for transform in [
            Transform::IDENTITY,
            Transform::translate(DVec3::new(0.0, 0.0, 1e-3)),
        ] {
            let world = Arc::new(World {
                prototypes: vec![Prototype {
                    name: "balls".into(),
                    geometries: geometries.clone(),
                }],
                instances: vec![Instance {
                    prototype: 0,
                    transform,
                    material: None,
                }]
                .into(),
            });
            for &backend in Backend::available() {
                let a = accel::build(world.clone(), backend).unwrap();
                for (origin, dir) in [
                    (DVec3::new(0.0, 3.0, 0.0), DVec3::new(0.0, -1.0, 0.0)),
                    (DVec3::new(0.0, 3.0, 0.0), DVec3::new(-0.0, -1.0, -0.0)),
                    (DVec3::new(0.0, 3.0, 0.0), DVec3::new(0.0, -2.5, 0.0)),
                    (DVec3::new(0.0, -4.0, 6.0), DVec3::new(0.0, 0.0, -1.0)),
                    (DVec3::new(5.0, -4.0, 0.0), DVec3::new(-1.0, 0.0, 0.0)),
                ] {
                    let ray = Ray::new(origin, dir);
                    let h = a.intersect(&ray, 0.0, f64::INFINITY);
                    assert!(
                        h.is_some(),
                        "{backend}: {origin} + t {dir} misses the ball ahead"
                    );
                    assert!(
                        a.occluded(&ray, 0.0, f64::INFINITY),
                        "{backend}: {origin} {dir}"
                    );
                }
            }
        }
    }
}
