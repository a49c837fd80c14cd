//! A closed mesh lets no ray through between its triangles: rays from inside
//! a finely subdivided sphere, aimed at its shared edges (where Embree's f32
//! test and the f64 test can disagree about which side of an edge a ray
//! passes), all hit on both backends, and both report the same triangle and
//! the same `t`, bit for bit.
//!
//! Rays aimed at a vertex (within ~1e-7 of it) are the known exception on
//! the Embree backend: there Embree's own f32 test can offer no triangle of
//! the vertex's fan at all (about 1 % of such rays on this mesh), so nothing
//! is left for the f64 test to confirm; the BVH backend, which tests every
//! triangle whose box the ray meets, lets none through, and where Embree
//! hits, it agrees.
#![cfg(feature = "embree")]

mod common;

use std::collections::HashMap;
use std::sync::Arc;

use rootray::accel::{self, Accel, Backend};
use rootray::math::{DVec3, Ray, Transform};
use rootray::shapes::mesh::TriangleMesh;
use rootray::world::{Geometry, GeometryKind, Instance, Prototype, World};

/// The icosahedron subdivided `levels` times, projected to a sphere of
/// radius 1.7 (f32 vertices, every edge shared by two triangles).
fn sphere_mesh(levels: u32) -> TriangleMesh {
    let mut mesh = common::icosahedron();
    for _ in 0..levels {
        let mut mids: HashMap<(u32, u32), u32> = HashMap::new();
        let mut indices = Vec::new();
        let mut mid = |a: u32, b: u32, pos: &mut Vec<[f32; 3]>| -> u32 {
            *mids.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let (p, q) = (pos[a as usize], pos[b as usize]);
                let m = DVec3::new(
                    (p[0] + q[0]) as f64,
                    (p[1] + q[1]) as f64,
                    (p[2] + q[2]) as f64,
                )
                .normalize();
                pos.push([m.x as f32, m.y as f32, m.z as f32]);
                (pos.len() - 1) as u32
            })
        };
        for [a, b, c] in mesh.indices.clone() {
            let ab = mid(a, b, &mut mesh.positions);
            let bc = mid(b, c, &mut mesh.positions);
            let ca = mid(c, a, &mut mesh.positions);
            indices.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        mesh.indices = indices;
    }
    for p in &mut mesh.positions {
        *p = p.map(|v| v * 1.7);
    }
    mesh
}

struct Sphere {
    mesh: Arc<TriangleMesh>,
    embree: Box<dyn Accel>,
    bvh: Box<dyn Accel>,
}

fn sphere() -> Sphere {
    let mesh = Arc::new(sphere_mesh(5));
    let world = Arc::new(World {
        prototypes: vec![Prototype {
            name: "sphere".into(),
            geometries: vec![Geometry {
                kind: GeometryKind::Mesh(mesh.clone()),
                material: 0,
            }],
        }],
        instances: vec![Instance {
            prototype: 0,
            transform: Transform::IDENTITY,
            material: None,
        }]
        .into(),
    });
    Sphere {
        mesh,
        embree: accel::build(world.clone(), Backend::Embree).unwrap(),
        bvh: accel::build(world, Backend::Bvh).unwrap(),
    }
}

/// For every triangle `(a, b, c)`, the targets `aim(a, b, c)` names.
fn targets(mesh: &TriangleMesh, aim: impl Fn(DVec3, DVec3, DVec3) -> Vec<DVec3>) -> Vec<DVec3> {
    let v = |i: u32| {
        let p = mesh.positions[i as usize];
        DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
    };
    mesh.indices
        .iter()
        .flat_map(|t| aim(v(t[0]), v(t[1]), v(t[2])))
        .collect()
}

fn ray_to(target: DVec3) -> Ray {
    let origin = DVec3::new(0.1, 0.05, -0.03);
    Ray::new(origin, target - origin).rounded_to_f32()
}

#[test]
fn rays_at_shared_edges_never_escape_and_agree() {
    let s = sphere();
    let aims = targets(&s.mesh, |a, b, c| {
        vec![
            0.5 * (a + b),
            0.5 * (b + c),
            0.5 * (c + a),
            0.5 * (a + b) + 1e-9 * (c - a),
            0.5 * (a + b) + 1e-7 * (c - a),
        ]
    });
    for target in aims {
        let ray = ray_to(target);
        let e = s.embree.intersect(&ray, 0.0, f64::INFINITY);
        let b = s.bvh.intersect(&ray, 0.0, f64::INFINITY);
        let (Some(e), Some(b)) = (e, b) else {
            panic!("escaped at {target:?}: embree {e:?}, bvh {b:?}");
        };
        assert_eq!(
            (e.prim, e.t().to_bits()),
            (b.prim, b.t().to_bits()),
            "at {target:?}"
        );
        assert!(s.embree.occluded(&ray, 0.0, f64::INFINITY));
        assert!(s.bvh.occluded(&ray, 0.0, f64::INFINITY));
    }
}

#[test]
fn rays_at_vertices_never_escape_the_bvh_backend_and_embree_agrees_where_it_hits() {
    let s = sphere();
    let aims = targets(&s.mesh, |a, b, _| vec![a, a + 1e-7 * (b - a)]);
    let mut escaped = 0;
    for &target in &aims {
        let ray = ray_to(target);
        let b = s.bvh.intersect(&ray, 0.0, f64::INFINITY);
        let b = b.unwrap_or_else(|| panic!("the BVH backend let a ray through at {target:?}"));
        match s.embree.intersect(&ray, 0.0, f64::INFINITY) {
            Some(e) => assert_eq!((e.prim, e.t().to_bits()), (b.prim, b.t().to_bits())),
            None => escaped += 1,
        }
    }
    // The Embree exception stays the rare case it is (measured: 398 of
    // 40,960 such rays).
    assert!(
        escaped * 50 < aims.len(),
        "{escaped} of {} escaped Embree",
        aims.len()
    );
}
