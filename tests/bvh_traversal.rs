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
        }],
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
