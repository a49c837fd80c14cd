//! Primary and shadow rays per second on a triangle-mesh scene (a 256k-
//! triangle heightfield, instanced 4 times), Embree against the obvhs BVH in
//! the same run. Criterion reports elements (rays) per second; the ratio is
//! recorded in docs/benchmarks.md.

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rootray::accel::{self, Accel, Backend};
use rootray::math::{DVec3, Ray, Transform};
use rootray::scene::camera::Camera;
use rootray::shapes::mesh::TriangleMesh;
use rootray::world::{Geometry, GeometryKind, Instance, Prototype, World};

/// n x n quads of a smooth pseudo-random heightfield on [-1, 1]².
fn terrain(n: u32) -> TriangleMesh {
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, z) = (
                2.0 * i as f64 / n as f64 - 1.0,
                2.0 * j as f64 / n as f64 - 1.0,
            );
            let y = 0.15 * (7.0 * x).sin() * (5.0 * z).cos() + 0.05 * (23.0 * x + 17.0 * z).sin();
            positions.push([x as f32, y as f32, z as f32]);
        }
    }
    let mut indices = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            let (b, c, d) = (a + 1, a + n + 1, a + n + 2);
            indices.push([a, c, b]);
            indices.push([b, c, d]);
        }
    }
    TriangleMesh {
        name: "terrain".into(),
        positions,
        indices,
        normals: None,
        texcoords: None,
    }
}

fn world() -> World {
    let proto = Prototype {
        name: "terrain".into(),
        geometries: vec![Geometry {
            kind: GeometryKind::Mesh(Arc::new(terrain(358))),
            material: 0,
        }],
    };
    let instances: Vec<Instance> = (0..4)
        .map(|k| Instance {
            prototype: 0,
            transform: Transform::translate(DVec3::new(
                2.0 * (k % 2) as f64 - 1.0,
                0.0,
                2.0 * (k / 2) as f64 - 1.0,
            )),
            material: None,
        })
        .collect();
    World {
        prototypes: vec![proto],
        instances: instances.into(),
    }
}

fn primary_rays(w: u32, h: u32) -> Vec<Ray> {
    let cam = Camera {
        position: DVec3::new(0.0, 1.6, 3.2),
        look_at: DVec3::new(0.0, 0.0, 0.0),
        ..Camera::default()
    };
    let frame = cam.frame(w, h).unwrap();
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| frame.ray(x as f64 + 0.5, y as f64 + 0.5))
        .collect()
}

fn shadow_rays(accel: &dyn Accel, primary: &[Ray]) -> Vec<Ray> {
    let light = DVec3::new(3.0, 4.0, 2.0);
    primary
        .iter()
        .filter_map(|r| accel.intersect(r, 0.0, f64::INFINITY).map(|h| r.at(h.t())))
        .map(|p| {
            let d = light - p;
            Ray::new(p + d * 1e-4, d).rounded_to_f32()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let world = Arc::new(world());
    let primary = primary_rays(128, 96);
    let reference = accel::build(world.clone(), Backend::Bvh).unwrap();
    let shadows = shadow_rays(reference.as_ref(), &primary);
    for &backend in Backend::available() {
        let accel = accel::build(world.clone(), backend).unwrap();
        let mut g = c.benchmark_group(format!("rays/{backend}"));
        g.throughput(Throughput::Elements(primary.len() as u64));
        g.bench_function("primary", |b| {
            b.iter(|| {
                primary
                    .iter()
                    .filter(|r| accel.intersect(r, 0.0, f64::INFINITY).is_some())
                    .count()
            })
        });
        g.throughput(Throughput::Elements(shadows.len() as u64));
        g.bench_function("shadow", |b| {
            b.iter(|| {
                shadows
                    .iter()
                    .filter(|r| accel.occluded(r, 0.0, 1.0))
                    .count()
            })
        });
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(4));
    targets = bench
}
criterion_main!(benches);
