//! Blob frame time against component count (results: docs/benchmarks.md,
//! "Blobs"). Components are soft-object points of fixed radius scattered
//! over a square layer whose area grows with the count, seen whole by a
//! 160x120 camera: the number of supports a ray meets stays about the same
//! (printed), so frame time should follow it and not the total count. A
//! second series keeps the layer fixed, so the active count per ray grows.
//! One thread, primary rays only (`Shape::intersect` per pixel).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rootray::blob::bvh::ComponentBvh;
use rootray::blob::tree::NodeDesc;
use rootray::blob::{Blob, Component, Kernel, Skeleton};
use rootray::math::{DVec3, Ray};
use rootray::shapes::Shape;

const W: usize = 160;
const H: usize = 120;

fn layer(n: usize, side: f64) -> Blob {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let comps: Vec<Component> = (0..n)
        .map(|_| {
            let p = DVec3::new(
                (rnd() - 0.5) * side,
                (rnd() - 0.5) * side,
                (rnd() - 0.5) * 0.6,
            );
            Component::new(Skeleton::Point(p), Kernel::SoftObject { radius: 0.5 }, 1.0)
        })
        .collect();
    Blob::from_tree(NodeDesc::sum(comps), 0.3).unwrap()
}

fn camera_rays(b: &Blob) -> Vec<Ray> {
    let bb = b.bounds();
    let c = bb.center();
    let half = 0.5 * bb.diagonal().x.max(bb.diagonal().y);
    let eye = c + DVec3::new(0.0, -0.3 * half, 2.5 * half);
    (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .map(|(x, y)| {
            let u = ((x as f64 + 0.5) / W as f64 - 0.5) * 2.0 * half;
            let v = ((y as f64 + 0.5) / H as f64 - 0.5) * 1.5 * half;
            Ray::new(eye, c + DVec3::new(u, v, 0.0) - eye)
        })
        .collect()
}

/// Mean number of supports met per ray that meets any.
fn active_per_ray(b: &Blob, rays: &[Ray]) -> f64 {
    let boxes: Vec<_> = b
        .components()
        .iter()
        .map(|c| c.skeleton.support_box(c.radius()))
        .collect();
    let bvh = ComponentBvh::build(&boxes);
    let (mut rays_hit, mut total) = (0usize, 0usize);
    for r in rays {
        let mut k = 0;
        bvh.visit(r, 0.0, f64::INFINITY, |i| {
            let c = &b.components()[i as usize];
            if c.skeleton.support_interval(r, c.radius()).is_some() {
                k += 1;
            }
        });
        if k > 0 {
            rays_hit += 1;
            total += k;
        }
    }
    total as f64 / rays_hit.max(1) as f64
}

fn frame(b: &Blob, rays: &[Ray]) -> usize {
    rays.iter()
        .filter(|r| b.intersect(r, 0.0, f64::INFINITY).is_some())
        .count()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("blob_frame_160x120");
    g.sample_size(10);
    for (series, fixed) in [("spread", false), ("fixed-layer", true)] {
        for n in [10usize, 100, 1000, 10000] {
            // Spread: density constant (side ∝ √n); fixed: side of the
            // 1,000-component spread layer.
            let side = if fixed {
                1.6 * (1000f64).sqrt() / 3.0
            } else {
                1.6 * (n as f64).sqrt() / 3.0
            };
            let b = layer(n, side);
            let rays = camera_rays(&b);
            let hits = frame(&b, &rays);
            eprintln!(
                "{series} n={n}: {:.2} supports per ray (rays meeting any), {hits} hits",
                active_per_ray(&b, &rays)
            );
            g.bench_with_input(BenchmarkId::new(series, n), &n, |bch, _| {
                bch.iter(|| frame(&b, &rays))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
