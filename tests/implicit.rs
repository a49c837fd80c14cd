//! The implicit tape: inclusion functions (proptest), parser errors, root
//! isolation (points on the surface, thin shells a fixed-step marcher
//! misses, Lipschitz mode agrees), AD vs central-difference normals, CSG
//! crossings vs `contains`, the extruded Batman equation.

use std::collections::HashMap;

use proptest::prelude::*;
use rootray::implicit::dual::{Dual, Num};
use rootray::implicit::extrude::Extruded2d;
use rootray::implicit::solve::Method;
use rootray::implicit::{compile, parse, ImplicitSurface, Interval, NormalMode};
use rootray::math::{Aabb, DVec2, DVec3, Ray};
use rootray::shapes::Shape;

type Un = (&'static str, fn(f64) -> f64, fn(Interval) -> Interval);

fn unary() -> Vec<Un> {
    vec![
        ("sqr", Num::sqr, Num::sqr),
        ("abs", Num::abs, Num::abs),
        ("sqrt", Num::sqrt, Num::sqrt),
        ("cbrt", Num::cbrt, Num::cbrt),
        ("exp", Num::exp, Num::exp),
        ("ln", Num::ln, Num::ln),
        ("sin", Num::sin, Num::sin),
        ("cos", Num::cos, Num::cos),
        ("tan", Num::tan, Num::tan),
        ("floor", Num::floor, Num::floor),
        ("sign", Num::sign, Num::sign),
        ("unit", Num::unit, Num::unit),
        ("mask", Num::mask, Num::mask),
        ("neg", Num::neg, Num::neg),
        ("pow0.05", |x| x.powf(0.05), |x| x.powf(0.05)),
        ("pow0.5", |x| x.powf(0.5), |x| x.powf(0.5)),
        ("pow2.5", |x| x.powf(2.5), |x| x.powf(2.5)),
        ("pow3", |x| x.powf(3.0), |x| x.powf(3.0)),
        ("pow4", |x| x.powf(4.0), |x| x.powf(4.0)),
        ("pow-1", |x| x.powf(-1.0), |x| x.powf(-1.0)),
        ("pow-2", |x| x.powf(-2.0), |x| x.powf(-2.0)),
        ("pow-0.7", |x| x.powf(-0.7), |x| x.powf(-0.7)),
    ]
}

type Bin = (
    &'static str,
    fn(f64, f64) -> f64,
    fn(Interval, Interval) -> Interval,
);

fn binary() -> Vec<Bin> {
    vec![
        ("add", Num::add, Num::add),
        ("sub", Num::sub, Num::sub),
        ("mul", Num::mul, Num::mul),
        ("div", Num::div, Num::div),
        ("pow", Num::pow, Num::pow),
        ("atan2", Num::atan2, Num::atan2),
        ("min", Num::min, Num::min),
        ("max", Num::max, Num::max),
    ]
}

fn encloses(iv: Interval, v: f64) -> bool {
    v.is_nan() || iv.contains(v)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// Every unary operator: the interval over [lo, lo + w] contains the
    /// point value at sampled points, and the interval derivative (AD over
    /// intervals) contains the point derivative.
    #[test]
    fn unary_inclusion(lo in -40.0f64..40.0, w in prop_oneof![0.0f64..1e-9, 0.0f64..0.5, 0.0f64..30.0], s in 0.0f64..=1.0) {
        let x = (lo + s * w).min(lo + w);
        let b = Interval::new(lo, lo + w);
        for (name, f, fi) in unary() {
            let v = f(x);
            let iv = fi(b);
            prop_assert!(encloses(iv, v), "{name}({x}) = {v} not in {name}([{}, {}]) = {iv:?}", b.lo, b.hi);
        }
    }

    #[test]
    fn unary_derivative_inclusion(lo in -20.0f64..20.0, w in 0.0f64..3.0, s in 0.0f64..=1.0) {
        let x = (lo + s * w).min(lo + w);
        let b = Interval::new(lo, lo + w);
        // Through the tape, so the derivative rules of every op are used.
        for (name, expr) in [("sin", "sin(x)"), ("cos", "cos(x)"), ("tan", "tan(x)"), ("exp", "exp(x)"),
                             ("ln", "ln(x)"), ("sqrt", "sqrt(x)"), ("cbrt", "cbrt(x)"), ("abs", "abs(x)"),
                             ("pow", "abs(x)^0.3"), ("div", "1/(x-0.5)"), ("atan2", "atan2(x, 2)"),
                             ("min", "min(x, 1)"), ("max", "max(x^2, 4)"), ("hypot", "hypot(x, 1)"),
                             ("clamp", "clamp(x, -1, 2)"), ("powxy", "pow(2, x)")] {
            let tape = compile(expr, &HashMap::new()).unwrap();
            let p = tape.eval(Dual::var(x, [1.0]), Dual::konst(0.0), Dual::konst(0.0), &mut Vec::new());
            let i = tape.eval(
                Dual::var(b, [Interval::point(1.0)]),
                Dual::konst(0.0),
                Dual::konst(0.0),
                &mut Vec::new(),
            );
            prop_assert!(encloses(i.v, p.v), "{name} value {} not in {:?}", p.v, i.v);
            if p.d[0].is_finite() {
                prop_assert!(encloses(i.d[0], p.d[0]), "{name}'({x}) = {} not in {:?}", p.d[0], i.d[0]);
            }
        }
    }

    #[test]
    fn binary_inclusion(a in -30.0f64..30.0, wa in 0.0f64..10.0, b in -30.0f64..30.0, wb in 0.0f64..10.0,
                        s in 0.0f64..=1.0, t in 0.0f64..=1.0) {
        let (x, y) = ((a + s * wa).min(a + wa), (b + t * wb).min(b + wb));
        let (ia, ib) = (Interval::new(a, a + wa), Interval::new(b, b + wb));
        for (name, f, fi) in binary() {
            let v = f(x, y);
            let iv = fi(ia, ib);
            prop_assert!(encloses(iv, v), "{name}({x}, {y}) = {v} not in {iv:?}");
        }
    }
}

#[test]
fn parser_errors_name_the_position() {
    let p = HashMap::new();
    let cases = [
        ("x + * y", 4, "unexpected `*`"),
        ("sin(x", 5, "expected `,` or `)`"),
        ("foo(x)", 0, "unknown name `foo`"),
        ("min(x)", 0, "`min` takes at least 2 arguments"),
        ("x ^ ", 4, "unexpected end"),
        ("2 * (x + 1", 10, "expected `)`"),
        ("x y", 2, "unexpected `y`"),
        ("atan2(x)", 0, "`atan2` takes 2 arguments"),
    ];
    for (text, pos, msg) in cases {
        let e = compile(text, &p).unwrap_err();
        assert_eq!(e.pos, pos, "{text}: {e}");
        assert!(e.message.contains(msg), "{text}: {e}");
    }
    // In a scene, the error points into the equation string.
    let scene = "implicit {\n    equation \"x^2 + y^2 + z^2 - @\"\n    bounds -1 -1 -1 1 1 1\n}\n";
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.kdl");
    std::fs::write(&path, scene).unwrap();
    let e = rootray::scene::load(&path).unwrap_err();
    assert_eq!((e.line, e.col), (2, 33), "{e}");
    assert!(e.to_string().contains("unexpected `@`"), "{e}");
}

fn shape(expr: &str, b: f64) -> ImplicitSurface {
    let tape = compile(expr, &HashMap::new()).unwrap();
    ImplicitSurface::new(
        "implicit",
        tape,
        Aabb::new(DVec3::splat(-b), DVec3::splat(b)),
    )
}

const GYROID: &str = "max(abs(sin(3.2*x)*cos(3.2*y) + sin(3.2*y)*cos(3.2*z) + sin(3.2*z)*cos(3.2*x)) - 0.25, sqrt(x^2+y^2+z^2) - 1.5)";

/// Rays from a sphere of eyes at distance 6 toward points in the box.
fn rays(n: usize, spread: f64) -> Vec<Ray> {
    (0..n)
        .map(|i| {
            let f = |k: f64| ((i as f64 + 0.5) * k).fract();
            let (u, v) = (
                f(0.754877666) * std::f64::consts::TAU,
                f(0.569840291) * 2.0 - 1.0,
            );
            let eye = DVec3::new(
                (1.0 - v * v).sqrt() * u.cos(),
                v,
                (1.0 - v * v).sqrt() * u.sin(),
            ) * 6.0;
            let target = (DVec3::new(f(0.362), f(0.8191), f(0.2357)) * 2.0 - 1.0) * spread;
            Ray::new(eye, target - eye)
        })
        .collect()
}

#[test]
fn hits_lie_on_the_surface_and_normals_agree() {
    let s = shape(GYROID, 1.55);
    let (mut hits, mut worst_dist, mut worst_angle) = (0, 0.0f64, 0.0f64);
    for ray in rays(3000, 1.3) {
        let Some(h) = s.intersect(&ray, 0.0, f64::INFINITY) else {
            continue;
        };
        hits += 1;
        let p = ray.at(h.t);
        let g = s.gradient(p);
        // Distance to the surface, to first order.
        let dist = s.value(p).abs() / g.length();
        worst_dist = worst_dist.max(dist);
        // AD vs central differences (step u^(1/3) * box).
        let c = s.gradient_central(p);
        if g.length() > 1e-3 {
            worst_angle = worst_angle.max(g.normalize().angle_between(c.normalize()));
        }
        assert!(
            dist <= 1e-9 + h.error,
            "hit {p:?} is {dist} from the surface"
        );
    }
    eprintln!("gyroid: {hits} hits, max distance {worst_dist:e}, max AD/central angle {worst_angle:e} rad");
    assert!(hits > 1000);
    assert!(
        worst_angle < 1e-5,
        "AD and central differences disagree by {worst_angle} rad"
    );
}

/// A naive fixed-step marcher: sign changes at `n` equal steps over the box.
fn fixed_step_hits(s: &ImplicitSurface, ray: &Ray, steps: usize) -> bool {
    let Some((t0, t1)) = s.bounds().ray_range(ray, 0.0, f64::INFINITY) else {
        return false;
    };
    let dt = (t1 - t0) / steps as f64;
    let mut prev = s.value(ray.at(t0));
    (1..=steps).any(|i| {
        let v = s.value(ray.at(t0 + i as f64 * dt));
        let hit = (prev < 0.0) != (v < 0.0);
        prev = v;
        hit
    })
}

#[test]
fn thin_shell_is_found_where_a_fixed_step_marcher_misses_it() {
    let w = 0.002;
    let s = shape(&format!("abs(sqrt(x^2+y^2+z^2) - 1) - {w}"), 1.1);
    let (mut truth, mut ours, mut marched) = (0, 0, 0);
    // Parallel rays along -z over a 60x60 grid.
    for j in 0..60 {
        for i in 0..60 {
            let (x, y) = (
                -1.05 + 2.1 * (i as f64 + 0.5) / 60.0,
                -1.05 + 2.1 * (j as f64 + 0.5) / 60.0,
            );
            let ray = Ray::new(DVec3::new(x, y, 5.0), DVec3::new(0.0, 0.0, -1.0));
            let hits_shell = (x * x + y * y).sqrt() <= 1.0 + w;
            truth += hits_shell as u32;
            let h = s.intersect(&ray, 0.0, f64::INFINITY);
            assert_eq!(h.is_some(), hits_shell, "ray at {x}, {y}");
            ours += h.is_some() as u32;
            // The step one would naively pick: 1/100 of the box.
            marched += fixed_step_hits(&s, &ray, 100) as u32;
        }
    }
    eprintln!(
        "thin shell: {truth} rays cross it; interval solver {ours}, fixed step (box/100) {marched}"
    );
    assert_eq!(ours, truth);
    assert!(
        marched * 2 < truth,
        "the fixed-step marcher found {marched} of {truth}"
    );
}

#[test]
fn lipschitz_mode_agrees_with_the_interval_method() {
    // Distance-like: a sphere of radius 1 minus a smaller one (a shell).
    let expr = "max(sqrt(x^2+y^2+z^2) - 1, 0.6 - sqrt((x-0.3)^2+y^2+z^2))";
    let a = shape(expr, 1.1);
    let b = shape(expr, 1.1).with_method(Method::Lipschitz);
    let (mut n, mut worst) = (0, 0.0f64);
    for ray in rays(2000, 1.0) {
        let (ha, hb) = (
            a.intersect(&ray, 0.0, f64::INFINITY),
            b.intersect(&ray, 0.0, f64::INFINITY),
        );
        assert_eq!(ha.is_some(), hb.is_some(), "{ray:?}: {ha:?} vs {hb:?}");
        if let (Some(x), Some(y)) = (ha, hb) {
            n += 1;
            if (x.t - y.t).abs() / x.t > 1e-9 && n < 1000000 {
                eprintln!("{ray:?} {x:?} {y:?}");
            }
            worst = worst.max((x.t - y.t).abs() / x.t);
        }
    }
    eprintln!("lipschitz vs interval: {n} hits, max relative t difference {worst:e}");
    assert!(n > 500 && worst < 1e-9);
}

#[test]
fn crossings_agree_with_contains() {
    let s = shape(GYROID, 1.55).with_normals(NormalMode::AutoDiff);
    let mut checked = 0;
    for ray in rays(400, 1.3) {
        let mut cr = Vec::new();
        s.crossings(&ray, 0.0, f64::INFINITY, &mut cr).unwrap();
        for w in cr.windows(2) {
            assert!(w[0].hit.t <= w[1].hit.t);
            assert_ne!(w[0].entering, w[1].entering, "crossings alternate");
            let mid = ray.at(0.5 * (w[0].hit.t + w[1].hit.t));
            assert_eq!(
                s.contains(mid),
                Some(w[0].entering),
                "{ray:?} between {} and {}",
                w[0].hit.t,
                w[1].hit.t
            );
            checked += 1;
        }
        if let Some(first) = cr.first() {
            assert!(first.entering);
        }
    }
    assert!(checked > 500, "{checked}");
}

const BATMAN: &str = "((x/7)^2*sqrt(abs(abs(x)-3)/(abs(x)-3)) + (y/3)^2*sqrt(abs(y+3*sqrt(33)/7)/(y+3*sqrt(33)/7)) - 1) * (abs(x/2) - ((3*sqrt(33)-7)/112)*x^2 - 3 + sqrt(1-(abs(abs(x)-2)-1)^2) - y) * (9*sqrt(abs((abs(x)-1)*(abs(x)-0.75))/((1-abs(x))*(abs(x)-0.75))) - 8*abs(x) - y) * (3*abs(x) + 0.75*sqrt(abs((abs(x)-0.75)*(abs(x)-0.5))/((0.75-abs(x))*(abs(x)-0.5))) - y) * (2.25*sqrt(abs((x-0.5)*(x+0.5))/((0.5-x)*(0.5+x))) - y) * (6*sqrt(10)/7 + (1.5-0.5*abs(x))*sqrt(abs(abs(x)-1)/(abs(x)-1)) - (6*sqrt(10)/14)*sqrt(4-(abs(x)-1)^2) - y) = 0";

#[test]
fn batman_extrusion_is_a_solid_with_the_right_outline() {
    let e = parse::parse(BATMAN, &HashMap::new()).unwrap();
    let s = Extruded2d::new(&e, DVec2::new(-7.25, -3.25), DVec2::new(7.25, 3.25), 1.0);
    assert_eq!(s.piece_count(), 6);
    // Inside: body, wings, ears; outside: between the ears, under the scallops.
    for (x, y, inside) in [
        (0.0, 0.0, true),
        (5.0, 0.0, true),
        (-6.5, 0.5, true),
        (0.6, 2.5, true),
        (0.0, 2.6, false),
        (2.0, 2.5, false),
        (2.0, -2.5, false),
        (7.1, 0.0, false),
    ] {
        assert_eq!(
            s.contains(DVec3::new(x, y, 0.0)),
            Some(inside),
            "({x}, {y})"
        );
    }
    // Front view: every ray hits the cap iff the point is inside (no holes,
    // no speckles), at z = 0.5 with normal +z.
    let (mut n, mut cap) = (0, 0);
    for j in 0..60 {
        for i in 0..140 {
            let (x, y) = (
                -7.0 + 14.0 * (i as f64 + 0.37) / 140.0,
                -3.0 + 6.0 * (j as f64 + 0.41) / 60.0,
            );
            let ray = Ray::new(DVec3::new(x, y, 10.0), DVec3::new(0.0, 0.0, -1.0));
            let h = s.intersect(&ray, 0.0, f64::INFINITY);
            let inside = s.contains(DVec3::new(x, y, 0.0)).unwrap();
            assert_eq!(h.is_some(), inside, "({x}, {y})");
            if let Some(h) = h {
                assert!((h.t - 9.5).abs() < 1e-12 && h.normal == DVec3::Z);
                cap += 1;
            }
            n += 1;
        }
    }
    assert!(cap * 3 > n, "{cap} of {n}");
    // Side rays hit the walls with outward normals.
    let ray = Ray::new(DVec3::new(20.0, 0.0, 0.1), DVec3::new(-1.0, 0.0, 0.0));
    let h = s.intersect(&ray, 0.0, f64::INFINITY).unwrap();
    assert!((h.t - 13.0).abs() < 1e-9, "{h:?}");
    assert!(h.normal.x > 0.0);
}

/// A surface where `F` reaches 0 without changing sign (`|G|`, `G²`, and a
/// touching zero set inside a solid) is hit exactly where `G = 0` is: every
/// ray that crosses the unit sphere hits it, at the sphere's `t`, in both
/// methods, and occlusion agrees; rays that pass it do not.
#[test]
fn zeros_without_a_sign_change_are_hit() {
    let exprs = [
        "abs(x^2+y^2+z^2-1)",
        "(x^2+y^2+z^2-1)^2",
        "max(x^2+y^2+z^2-1, 1-x^2-y^2-z^2)",
        "(x^2+y^2+z^2-1)*(x^2+y^2+z^2-1)",
        "abs(sqrt(x^2+y^2+z^2) - 1)",
    ];
    for expr in exprs {
        for method in [Method::Interval, Method::Lipschitz] {
            let s = shape(expr, 1.3).with_method(method);
            let (mut truth, mut hits, mut worst) = (0, 0, 0.0f64);
            for j in 0..48 {
                for i in 0..48 {
                    let (x, y) = (
                        -1.2 + 2.4 * (i as f64 + 0.5) / 48.0,
                        -1.2 + 2.4 * (j as f64 + 0.5) / 48.0,
                    );
                    let ray = Ray::new(DVec3::new(x, y, 5.0), DVec3::new(0.1, -0.05, -1.0));
                    // The analytic sphere along this ray.
                    let (b, c) = (ray.origin.dot(ray.dir), ray.origin.length_squared() - 1.0);
                    let a = ray.dir.length_squared();
                    let disc = b * b - a * c;
                    let exact = (disc >= 0.0).then(|| (-b - disc.sqrt()) / a);
                    // Rays within 1e-6 of grazing are ambiguous at any resolution.
                    if disc.abs() < 1e-6 {
                        continue;
                    }
                    let h = s.intersect(&ray, 0.0, f64::INFINITY);
                    assert_eq!(
                        h.is_some(),
                        exact.is_some(),
                        "{expr} ({method:?}): ray at {x}, {y}: {h:?}, sphere at {exact:?}"
                    );
                    assert_eq!(
                        s.occluded(&ray, 0.0, f64::INFINITY),
                        exact.is_some(),
                        "{expr} ({method:?}): occlusion of the ray at {x}, {y}"
                    );
                    if let (Some(h), Some(t)) = (h, exact) {
                        truth += 1;
                        hits += 1;
                        worst = worst.max((h.t - t).abs() / t);
                    }
                }
            }
            eprintln!(
                "{expr} ({method:?}): {hits} of {truth} hits, max relative t error {worst:e}"
            );
            assert!(truth > 1000);
            assert!(worst < 1e-7, "{expr}: t off by {worst:e} relative");
        }
    }
}
