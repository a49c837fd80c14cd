//! The implicit tape (point, interval, AD evaluations per second) and ns per
//! ray per implicit primitive; with `--features fidget-bench`, the same
//! gyroid in fidget (VM and JIT) side by side. Results: docs/benchmarks.md,
//! "Superquadrics and implicits".

use std::collections::HashMap;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rootray::implicit::dual::Dual;
use rootray::implicit::superquadric;
use rootray::implicit::{compile, Interval, Tape};
use rootray::math::{DVec3, Ray};
use rootray::shapes::ratioquadric::RatioEllipsoid;
use rootray::shapes::Shape;

const GYROID: &str = "max(abs(sin(3.2*x)*cos(3.2*y) + sin(3.2*y)*cos(3.2*z) + sin(3.2*z)*cos(3.2*x)) - 0.25, sqrt(x^2+y^2+z^2) - 1.5)";

fn points(n: usize) -> Vec<DVec3> {
    // A fixed quasi-random point set in [-1.5, 1.5]^3.
    (0..n)
        .map(|i| {
            let f = |k: f64| ((i as f64 + 0.5) * k).fract() * 3.0 - 1.5;
            DVec3::new(f(0.754877666), f(0.569840291), f(0.362369534))
        })
        .collect()
}

fn tape_eval(c: &mut Criterion) {
    let tape: Tape = compile(GYROID, &HashMap::new()).unwrap();
    let pts = points(1024);
    let mut g = c.benchmark_group("implicit_tape_gyroid");
    g.throughput(Throughput::Elements(pts.len() as u64));
    let mut fb: Vec<f64> = Vec::new();
    g.bench_function("point_f64", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for p in &pts {
                s += tape.eval(p.x, p.y, p.z, &mut fb);
            }
            black_box(s)
        })
    });
    let mut ib: Vec<Interval> = Vec::new();
    g.bench_function("interval", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for p in &pts {
                let iv = |v: f64| Interval::new(v, v + 0.05);
                s += tape.eval(iv(p.x), iv(p.y), iv(p.z), &mut ib).lo;
            }
            black_box(s)
        })
    });
    let mut gb: Vec<Dual<f64, 3>> = Vec::new();
    g.bench_function("gradient_dual3", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for p in &pts {
                let r = tape.eval(
                    Dual::var(p.x, [1.0, 0.0, 0.0]),
                    Dual::var(p.y, [0.0, 1.0, 0.0]),
                    Dual::var(p.z, [0.0, 0.0, 1.0]),
                    &mut gb,
                );
                s += r.d[0];
            }
            black_box(s)
        })
    });
    let mut idb: Vec<Dual<Interval, 1>> = Vec::new();
    g.bench_function("interval_with_derivative", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for p in &pts {
                let iv =
                    |v: f64, d: f64| Dual::var(Interval::new(v, v + 0.05), [Interval::point(d)]);
                s += tape
                    .eval(iv(p.x, 0.6), iv(p.y, 0.7), iv(p.z, 0.4), &mut idb)
                    .d[0]
                    .lo;
            }
            black_box(s)
        })
    });
    g.finish();
}

#[cfg(feature = "fidget-bench")]
fn fidget_eval(c: &mut Criterion) {
    use fidget::context::Context;
    use fidget::shape::EzShape;
    use fidget::types::{Grad, Interval as FInterval};

    let mut ctx = Context::new();
    let (x, y, z) = (ctx.x(), ctx.y(), ctx.z());
    let k = 3.2;
    let kx = ctx.mul(x, k).unwrap();
    let ky = ctx.mul(y, k).unwrap();
    let kz = ctx.mul(z, k).unwrap();
    let (sx, sy, sz) = (
        ctx.sin(kx).unwrap(),
        ctx.sin(ky).unwrap(),
        ctx.sin(kz).unwrap(),
    );
    let (cx, cy, cz) = (
        ctx.cos(kx).unwrap(),
        ctx.cos(ky).unwrap(),
        ctx.cos(kz).unwrap(),
    );
    let a = ctx.mul(sx, cy).unwrap();
    let b = ctx.mul(sy, cz).unwrap();
    let cc = ctx.mul(sz, cx).unwrap();
    let s = ctx.add(a, b).unwrap();
    let s = ctx.add(s, cc).unwrap();
    let s = ctx.abs(s).unwrap();
    let shell = ctx.sub(s, 0.25).unwrap();
    let (x2, y2, z2) = (
        ctx.square(x).unwrap(),
        ctx.square(y).unwrap(),
        ctx.square(z).unwrap(),
    );
    let r = ctx.add(x2, y2).unwrap();
    let r = ctx.add(r, z2).unwrap();
    let r = ctx.sqrt(r).unwrap();
    let ball = ctx.sub(r, 1.5).unwrap();
    let root = ctx.max(shell, ball).unwrap();

    let pts = points(1024);
    let xs: Vec<f32> = pts.iter().map(|p| p.x as f32).collect();
    let ys: Vec<f32> = pts.iter().map(|p| p.y as f32).collect();
    let zs: Vec<f32> = pts.iter().map(|p| p.z as f32).collect();

    macro_rules! suite {
        ($name:literal, $Shape:ty) => {{
            let shape = <$Shape>::new(&ctx, root).unwrap();
            let mut g = c.benchmark_group(concat!("fidget_gyroid_", $name));
            g.throughput(Throughput::Elements(pts.len() as u64));
            let tape = shape.ez_point_tape();
            let mut eval = <$Shape>::new_point_eval();
            g.bench_function("point_f32", |b| {
                b.iter(|| {
                    let mut s = 0.0;
                    for i in 0..xs.len() {
                        s += eval.eval(&tape, xs[i], ys[i], zs[i]).unwrap().0;
                    }
                    black_box(s)
                })
            });
            let tape = shape.ez_interval_tape();
            let mut eval = <$Shape>::new_interval_eval();
            g.bench_function("interval", |b| {
                b.iter(|| {
                    let mut s = 0.0;
                    for i in 0..xs.len() {
                        let iv = |v: f32| FInterval::new(v, v + 0.05);
                        s += eval
                            .eval(&tape, iv(xs[i]), iv(ys[i]), iv(zs[i]))
                            .unwrap()
                            .0
                            .lower();
                    }
                    black_box(s)
                })
            });
            let tape = shape.ez_grad_slice_tape();
            let mut eval = <$Shape>::new_grad_slice_eval();
            let gx: Vec<Grad> = xs.iter().map(|&v| Grad::new(v, 1.0, 0.0, 0.0)).collect();
            let gy: Vec<Grad> = ys.iter().map(|&v| Grad::new(v, 0.0, 1.0, 0.0)).collect();
            let gz: Vec<Grad> = zs.iter().map(|&v| Grad::new(v, 0.0, 0.0, 1.0)).collect();
            g.bench_function("gradient_slice_1024", |b| {
                b.iter(|| black_box(eval.eval(&tape, &gx, &gy, &gz).unwrap()[0].dx))
            });
            let tape = shape.ez_float_slice_tape();
            let mut eval = <$Shape>::new_float_slice_eval();
            g.bench_function("point_slice_1024", |b| {
                b.iter(|| black_box(eval.eval(&tape, &xs, &ys, &zs).unwrap()[0]))
            });
            g.finish();
        }};
    }
    suite!("vm", fidget::vm::VmShape);
    suite!("jit", fidget::jit::JitShape);
}

#[cfg(not(feature = "fidget-bench"))]
fn fidget_eval(_: &mut Criterion) {}

/// Rays from a ring of eye points through the shape's box.
fn rays(shape: &dyn Shape, n: usize) -> Vec<Ray> {
    let b = shape.bounds();
    let (c, r) = (b.center(), 0.5 * b.diagonal().length());
    (0..n)
        .map(|i| {
            let a = i as f64 * 2.399963;
            let eye = c + DVec3::new(a.cos(), 0.35, a.sin()) * (3.0 * r);
            let f = |k: f64| ((i as f64 + 0.5) * k).fract() - 0.5;
            let target = c + DVec3::new(f(0.7548), f(0.5698), f(0.3623)) * b.diagonal() * 0.8;
            Ray::new(eye, target - eye)
        })
        .collect()
}

fn per_ray(c: &mut Criterion) {
    let mut shapes: Vec<(&str, Box<dyn Shape>)> = Vec::new();
    for (p, se, re) in [
        (0.6, "superellipsoid_0.6", "ratioellipsoid_0.6"),
        (3.0, "superellipsoid_3", "ratioellipsoid_3"),
        (8.0, "superellipsoid_8", "ratioellipsoid_8"),
    ] {
        let e = DVec3::splat(p);
        shapes.push((se, Box::new(superquadric::superellipsoid(DVec3::ONE, e))));
        shapes.push((re, Box::new(RatioEllipsoid::new(DVec3::ONE, e))));
    }
    let scene = |name: &str| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(name);
        rootray::scene::load(&path).unwrap()
    };
    for (file, kind) in [
        ("gyroid.kdl", "implicit"),
        ("batman.kdl", "implicit-2d"),
        ("thin-shell.kdl", "implicit"),
    ] {
        let s = scene(file);
        for proto in &s.world.prototypes {
            for g in &proto.geometries {
                if let rootray::world::GeometryKind::Shape(sh) = &g.kind {
                    if sh.kind() == kind {
                        let leaked: &'static str =
                            Box::leak(file.trim_end_matches(".kdl").to_string().into_boxed_str());
                        shapes.push((leaked, Box::new(ArcShape(sh.clone()))));
                    }
                }
            }
        }
    }
    let mut g = c.benchmark_group("implicit_ray");
    for (name, shape) in &shapes {
        let rs = rays(shape.as_ref(), 512);
        g.throughput(Throughput::Elements(rs.len() as u64));
        g.bench_function(*name, |b| {
            b.iter(|| {
                let mut hits = 0u32;
                for r in &rs {
                    hits += shape.intersect(r, 0.0, f64::INFINITY).is_some() as u32;
                }
                black_box(hits)
            })
        });
    }
    g.finish();
}

#[derive(Debug)]
struct ArcShape(std::sync::Arc<dyn Shape>);

impl Shape for ArcShape {
    fn kind(&self) -> &'static str {
        self.0.kind()
    }
    fn bounds(&self) -> rootray::math::Aabb {
        self.0.bounds()
    }
    fn intersect(&self, ray: &Ray, t0: f64, t1: f64) -> Option<rootray::shapes::SurfaceHit> {
        self.0.intersect(ray, t0, t1)
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = tape_eval, fidget_eval, per_ray
}
criterion_main!(benches);
