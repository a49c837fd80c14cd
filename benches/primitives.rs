//! Nanoseconds per ray of the polynomial primitives (quadrics, torus,
//! algebraic surfaces) for each solver choice, and the cost of forming the
//! ray polynomial of an algebraic surface, naive substitution against
//! nested Horner, by degree. Each batch is 1024 rays from 6 units away aimed
//! into the object's box (a mix of hits and misses), through
//! `Shape::intersect`. Results: docs/benchmarks.md ("Quadrics, torus,
//! algebraic").

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rootray::bench::suites::Rng;
use rootray::math::{Aabb, DVec3, Ray};
use rootray::poly::Solver;
use rootray::shapes::algebraic::{parse::parse, Algebraic, NestedHorner, NormalMethod};
use rootray::shapes::quadric::{Quadric, QuadricForm};
use rootray::shapes::sphere::Sphere;
use rootray::shapes::torus::Torus;
use rootray::shapes::Shape;

const N: usize = 1024;

fn rays(seed: u64, spread: f64) -> Vec<Ray> {
    let mut rng = Rng::new(seed);
    (0..N).map(|_| rng.ray_at(6.0, spread)).collect()
}

fn per_ray(c: &mut Criterion, group: &str, cases: Vec<(String, Box<dyn Shape>)>, spread: f64) {
    let rs = rays(42, spread);
    let mut g = c.benchmark_group(group);
    g.throughput(Throughput::Elements(N as u64));
    for (name, shape) in &cases {
        let hits = rs
            .iter()
            .filter(|r| shape.intersect(r, 0.0, f64::INFINITY).is_some())
            .count();
        eprintln!("{group}/{name}: {hits}/{N} rays hit");
        g.bench_function(name.as_str(), |b| {
            b.iter(|| {
                rs.iter()
                    .filter(|r| shape.intersect(black_box(r), 0.0, f64::INFINITY).is_some())
                    .count()
            })
        });
    }
    g.finish();
}

fn algebraic(
    eq: &str,
    params: &[(&str, f64)],
    half: f64,
    clip: Option<f64>,
    solver: Solver,
) -> Algebraic {
    let params: Vec<(String, f64)> = params.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let f = parse(eq, &params).unwrap();
    Algebraic::new(
        f,
        Aabb::new(DVec3::splat(-half), DVec3::splat(half)),
        clip,
        solver,
        NormalMethod::Gradient,
    )
}

fn quadrics(c: &mut Criterion) {
    let z = Some((-1.0, 1.0));
    let cases: Vec<(String, Box<dyn Shape>)> = vec![
        (
            "sphere (sphere.rs)".into(),
            Box::new(Sphere::new(DVec3::ZERO, 1.0)),
        ),
        (
            "quadric sphere".into(),
            Box::new(
                Quadric::named(QuadricForm::Ellipsoid, DVec3::ZERO, DVec3::ONE, None, None)
                    .unwrap(),
            ),
        ),
        (
            "quadric cylinder".into(),
            Box::new(
                Quadric::named(QuadricForm::Cylinder, DVec3::ZERO, DVec3::ONE, None, z).unwrap(),
            ),
        ),
        (
            "quadric hyperboloid".into(),
            Box::new(
                Quadric::named(QuadricForm::Hyperboloid, DVec3::ZERO, DVec3::ONE, None, z).unwrap(),
            ),
        ),
        (
            "quadric general".into(),
            Box::new(
                Quadric::from_coefficients(
                    [1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0],
                    Some(Aabb::new(DVec3::splat(-1.0), DVec3::splat(1.0))),
                )
                .unwrap(),
            ),
        ),
    ];
    per_ray(c, "quadric", cases, 1.2);
}

fn tori(c: &mut Criterion) {
    let cases = Solver::ALL
        .iter()
        .map(|&s| {
            (
                s.name().to_string(),
                Box::new(Torus::new(1.0, 0.3, s)) as Box<dyn Shape>,
            )
        })
        .collect();
    per_ray(c, "torus", cases, 1.3);
}

fn surfaces(c: &mut Criterion) {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    type Make = Box<dyn Fn(Solver) -> Algebraic>;
    let gallery: Vec<(&str, Make)> = vec![
        (
            "slide-1 (deg 4)",
            Box::new(|s| {
                algebraic(
                    "(x^2+y^2+z^2-a*k^2)^2 - b*((z-k)^2-2*x^2)*((z+k)^2-2*y^2)",
                    &[("a", 0.8), ("b", 0.6), ("k", 1.0)],
                    2.0,
                    None,
                    s,
                )
            }),
        ),
        (
            "slide-3 (deg 3)",
            Box::new(|s| algebraic("(x+y+z)^3 = x^3+y^3+z^3+1", &[], 3.0, Some(2.5), s)),
        ),
        (
            "tangle (deg 4)",
            Box::new(|s| {
                algebraic(
                    "x^4 - 5*x^2 + y^4 - 5*y^2 + z^4 - 5*z^2 + 11.8",
                    &[],
                    2.4,
                    None,
                    s,
                )
            }),
        ),
        (
            "kummer (deg 4)",
            Box::new(|s| {
                algebraic("(x^2+y^2+z^2-mu2)^2 - (3*mu2-1)/(3-mu2) * (1-z-r2*x)*(1-z+r2*x)*(1+z+r2*y)*(1+z-r2*y)", &[("mu2", 1.3), ("r2", 2f64.sqrt())], 3.0, Some(3.0), s)
            }),
        ),
        (
            "barth (deg 6)",
            Box::new(move |s| {
                algebraic(
                    "4*(p^2*x^2-y^2)*(p^2*y^2-z^2)*(p^2*z^2-x^2) - (1+2*p)*(x^2+y^2+z^2-1)^2",
                    &[("p", phi)],
                    1.7,
                    Some(1.7),
                    s,
                )
            }),
        ),
        (
            "sphere^8 (deg 16)",
            Box::new(|s| algebraic("(x^2+y^2+z^2)^8 - 1", &[], 1.1, None, s)),
        ),
    ];
    for (name, make) in &gallery {
        let cases = Solver::ALL
            .iter()
            .map(|&s| (s.name().to_string(), Box::new(make(s)) as Box<dyn Shape>))
            .collect();
        per_ray(c, &format!("algebraic/{name}"), cases, 1.5);
    }
}

/// Coefficient forming alone: dense `(1 + x + y + z)^n` (every monomial of
/// degree <= n present) and the sparse `x^n + y^n + z^n - 1`.
fn forming(c: &mut Criterion) {
    let rs = rays(7, 1.0);
    for (kind, eq) in [
        ("dense", "(1 + x + y + z)^{n}"),
        ("sparse", "x^{n} + y^{n} + z^{n} - 1"),
    ] {
        let mut g = c.benchmark_group(format!("forming/{kind}"));
        g.throughput(Throughput::Elements(N as u64));
        for n in [2usize, 3, 4, 6, 8, 12, 16] {
            let f = parse(&eq.replace("{n}", &n.to_string()), &[]).unwrap();
            let h = NestedHorner::new(&f);
            g.bench_with_input(BenchmarkId::new("naive", n), &n, |b, _| {
                b.iter(|| {
                    rs.iter()
                        .map(|r| f.ray_poly_naive(black_box(r.origin), r.dir).coeffs()[0])
                        .sum::<f64>()
                })
            });
            g.bench_with_input(BenchmarkId::new("horner", n), &n, |b, _| {
                b.iter(|| {
                    rs.iter()
                        .map(|r| h.ray_poly(black_box(r.origin), r.dir).coeffs()[0])
                        .sum::<f64>()
                })
            });
        }
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_millis(900));
    targets = quadrics, tori, surfaces, forming
}
criterion_main!(benches);
