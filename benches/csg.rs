//! ns per ray for CSG trees of depth 1..12 (unbalanced: each level combines
//! the subtree with a new sphere or box by union, intersection or
//! difference), through the whole backend stack, Embree and BVH.

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rootray::accel::{self, Backend};
use rootray::csg::{Csg, CsgOp};
use rootray::math::{DVec3, Ray, Transform};
use rootray::shapes::cuboid::Cuboid;
use rootray::shapes::sphere::Sphere;
use rootray::shapes::Shape;
use rootray::world::{Geometry, GeometryKind, Instance, Prototype, World};

fn tree(depth: u32) -> Arc<dyn Shape> {
    let mut acc: Arc<dyn Shape> = Arc::new(Cuboid::new(DVec3::splat(-1.0), DVec3::splat(1.0)));
    for level in 0..depth {
        let a = level as f64 * 0.7;
        let c = DVec3::new(a.cos(), a.sin(), (2.0 * a).sin()) * 0.8;
        let operand: Arc<dyn Shape> = if level % 2 == 0 {
            Arc::new(Sphere::new(c, 0.5))
        } else {
            Arc::new(Cuboid::new(c - 0.35, c + 0.35))
        };
        let op = [CsgOp::Difference, CsgOp::Union, CsgOp::Intersection][level as usize % 3];
        // Keep the solid non-empty: intersect with a generous ball.
        let operand = if op == CsgOp::Intersection {
            Arc::new(Sphere::new(DVec3::ZERO, 1.6))
        } else {
            operand
        };
        acc = Arc::new(Csg::new(op, acc, operand));
    }
    acc
}

fn rays() -> Vec<Ray> {
    let o = DVec3::new(0.3, 0.4, 5.0);
    (0..64)
        .flat_map(|j| (0..64).map(move |i| (i, j)))
        .map(|(i, j)| {
            let target = DVec3::new(
                -1.2 + 2.4 * i as f64 / 63.0,
                -1.2 + 2.4 * j as f64 / 63.0,
                0.0,
            );
            Ray::new(o, target - o).rounded_to_f32()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let rays = rays();
    let mut g = c.benchmark_group("csg-depth");
    g.throughput(Throughput::Elements(rays.len() as u64));
    for depth in [1u32, 2, 3, 4, 6, 8, 10, 12] {
        let world = Arc::new(World {
            prototypes: vec![Prototype {
                name: "csg".into(),
                geometries: vec![Geometry {
                    kind: GeometryKind::Shape(tree(depth)),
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
        for &backend in Backend::available() {
            let accel = accel::build(world.clone(), backend).unwrap();
            g.bench_with_input(
                BenchmarkId::new(backend.to_string(), depth),
                &depth,
                |b, _| {
                    b.iter(|| {
                        rays.iter()
                            .filter(|r| accel.intersect(r, 0.0, f64::INFINITY).is_some())
                            .count()
                    })
                },
            );
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(15).measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
