//! A closed mesh lets no ray through between its triangles: rays from inside
//! a finely subdivided sphere, aimed at its shared edges and its vertices
//! (where Embree's f32 test and the f64 test can disagree about which side
//! of an edge a ray passes), all hit on both backends, and both report the
//! same triangle and the same `t`, bit for bit. An open mesh keeps every
//! hit at its rim: rays aimed just inside its boundary edges hit on both.
//!
//! At a vertex, or past an open edge, Embree's own f32 test may offer no
//! triangle at all (there is no neighbour to start the filters' ring search
//! from); Embree is therefore given each triangle widened by a guard band
//! (`accel/embree/guard_band.rs`), and the f64 test decides as everywhere.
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

/// A world of `mesh` placed once, on both backends.
fn both_backends(mesh: Arc<TriangleMesh>) -> (Box<dyn Accel>, Box<dyn Accel>) {
    let world = Arc::new(World {
        prototypes: vec![Prototype {
            name: mesh.name.clone(),
            geometries: vec![Geometry {
                kind: GeometryKind::Mesh(mesh),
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
    (
        accel::build(world.clone(), Backend::Embree).unwrap(),
        accel::build(world, Backend::Bvh).unwrap(),
    )
}

fn sphere() -> Sphere {
    let mesh = Arc::new(sphere_mesh(5));
    let (embree, bvh) = both_backends(mesh.clone());
    Sphere { mesh, embree, bvh }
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

/// Both backends' closest hits and shadow verdicts for `ray`, which the
/// f64 test hits: the same triangle and `t`, bit for bit.
fn same_hit(embree: &dyn Accel, bvh: &dyn Accel, ray: &Ray, what: &str) {
    let b = bvh.intersect(ray, 0.0, f64::INFINITY);
    let b = b.unwrap_or_else(|| panic!("the BVH backend let a ray through {what}"));
    let e = embree.intersect(ray, 0.0, f64::INFINITY);
    let e = e.unwrap_or_else(|| panic!("Embree let a ray through {what}"));
    assert_eq!(
        (e.prim, e.t().to_bits()),
        (b.prim, b.t().to_bits()),
        "{what}"
    );
    assert!(embree.occluded(ray, 0.0, f64::INFINITY), "shadow {what}");
    assert!(bvh.occluded(ray, 0.0, f64::INFINITY), "shadow {what}");
}

#[test]
fn rays_at_vertices_never_escape_and_agree() {
    let s = sphere();
    let aims = targets(&s.mesh, |a, b, _| vec![a, a + 1e-7 * (b - a)]);
    for &target in &aims {
        same_hit(
            &*s.embree,
            &*s.bvh,
            &ray_to(target),
            &format!("at {target:?}"),
        );
    }
}

/// A flat, open grid of `n x n` quads (two triangles each) over
/// `[-1.3, 1.3]^2` at `z = 0.4`, tilted a little so no coordinate is round.
fn open_grid(n: u32) -> TriangleMesh {
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            let (x, y) = (-1.3 + 2.6 * u, -1.3 + 2.6 * v);
            positions.push([x as f32, y as f32, (0.4 + 0.031 * x - 0.017 * y) as f32]);
        }
    }
    let at = |i: u32, j: u32| j * (n + 1) + i;
    let mut indices = Vec::new();
    for j in 0..n {
        for i in 0..n {
            indices.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            indices.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    TriangleMesh {
        name: "grid".into(),
        positions,
        indices,
        normals: None,
        texcoords: None,
    }
}

/// Rays from a camera-like distance aimed a hair inside the grid's rim
/// (1e-9 to 1e-7 of an edge inside, and at the rim's vertices): the f64
/// test hits every one, and so must both backends.
#[test]
fn rays_at_an_open_rim_hit_on_both_backends() {
    let mesh = Arc::new(open_grid(24));
    let (embree, bvh) = both_backends(mesh.clone());
    let v = |i: u32| DVec3::from(mesh.positions[i as usize].map(f64::from));
    let n = 24;
    let at = |i: u32, j: u32| v(j * (n + 1) + i);
    let centre = at(n / 2, n / 2);
    let mut rim = Vec::new();
    for k in 0..n {
        rim.extend([(at(k, 0), at(k + 1, 0)), (at(n, k), at(n, k + 1))]);
        rim.extend([(at(k + 1, n), at(k, n)), (at(0, k + 1), at(0, k))]);
    }
    let origins = [DVec3::new(0.37, -0.61, 7.3), DVec3::new(-5.1, 2.9, -6.7)];
    let mut rays = 0;
    for (p, q) in rim {
        for s in [0.0, 0.13, 0.5, 0.71] {
            let on_edge = p + s * (q - p);
            for inside in [0.0, 1e-9, 1e-8, 1e-7] {
                let target = on_edge + inside * (centre - on_edge);
                for origin in origins {
                    let ray = Ray::new(origin, target - origin).rounded_to_f32();
                    // Only rays the f64 test itself hits count (the rim's
                    // own vertices, rounded, can fall either side).
                    let tri = (0..mesh.indices.len()).find(|&t| {
                        mesh.intersect_triangle(t, &ray, 0.0, f64::INFINITY)
                            .is_some()
                    });
                    if tri.is_some() {
                        rays += 1;
                        same_hit(
                            &*embree,
                            &*bvh,
                            &ray,
                            &format!("at {target:?} from {origin:?}"),
                        );
                    }
                }
            }
        }
    }
    assert!(rays > 1000, "{rays} rays hit the rim");
}
