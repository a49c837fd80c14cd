//! Recursive fractal objects: the traversal gives the same hits as the
//! explicit expansion (bit for bit, since node frames are composed the same
//! way), and as the expansion placed as instances of a unit primitive
//! through both backends (within the instance transform's rounding); any-hit
//! agrees with the closest hit; the level of detail only cuts sub-pixel
//! subtrees; memory does not grow with depth.

use std::sync::Arc;

use rootray::accel::{self, Backend};
use rootray::bench::suites::Rng;
use rootray::fractal::recursive::Primitive;
use rootray::fractal::{RecursiveFractal, Rule};
use rootray::math::{DVec3, Ray, Transform};
use rootray::shapes::cuboid::Cuboid;
use rootray::shapes::sphere::Sphere;
use rootray::shapes::tetrahedron::Tetrahedron;
use rootray::shapes::Shape;
use rootray::world::{Geometry, GeometryKind, Instance, Prototype, World};

fn rays(g: &mut Rng, n: usize, reach: f64) -> Vec<Ray> {
    (0..n)
        .map(|_| {
            let eye = g.unit_vector() * 6.0;
            let target = g.in_cube(reach);
            Ray::new(eye, target - eye)
        })
        .collect()
}

fn nearest(prims: &[(u32, Primitive)], ray: &Ray) -> Option<f64> {
    prims
        .iter()
        .filter_map(|(_, p)| {
            let s: &dyn Shape = match p {
                Primitive::Sphere(s) => s,
                Primitive::Cube(c) => c,
                Primitive::Tetrahedron(t) => t,
            };
            s.intersect(ray, 0.0, f64::INFINITY).map(|h| h.t)
        })
        .min_by(f64::total_cmp)
}

#[test]
fn traversal_equals_the_explicit_expansion() {
    let mut g = Rng::new(7);
    for rule in Rule::ALL {
        for depth in 0..=3 {
            let f = RecursiveFractal::new(rule, depth, DVec3::new(0.2, -0.1, 0.3), 1.1);
            let prims = f.expand();
            assert_eq!(prims.len() as u64, rule.primitive_count(depth), "{rule:?}");
            let (mut hits, mut n) = (0, 0);
            for ray in rays(&mut g, 3000, 1.6) {
                let got = f.intersect(&ray, 0.0, f64::INFINITY);
                let want = nearest(&prims, &ray);
                assert_eq!(got.map(|h| h.t), want, "{rule:?} depth {depth}: {ray:?}");
                assert_eq!(f.occluded(&ray, 0.0, f64::INFINITY), want.is_some());
                if let (Some(h), Some(t)) = (got, want) {
                    hits += 1;
                    // Segments ending just before / after the hit.
                    assert!(!f.occluded(&ray, 0.0, t * (1.0 - 1e-9)));
                    assert!(f.occluded(&ray, 0.0, t * (1.0 + 1e-9)));
                    assert!(h.part <= depth);
                }
                n += 1;
            }
            assert!(hits > n / 10, "{rule:?} depth {depth}: {hits} of {n}");
        }
    }
}

/// The expansion as instances of one unit primitive, each placed by a
/// transform (translate, rotate, scale), rendered by the backends.
#[test]
fn traversal_equals_the_expansion_as_instances_on_both_backends() {
    let mut g = Rng::new(11);
    for rule in Rule::ALL {
        let depth = 2;
        let f = RecursiveFractal::new(rule, depth, DVec3::ZERO, 1.0);
        let unit: Arc<dyn Shape> = match rule {
            Rule::Sphereflake => Arc::new(Sphere::new(DVec3::ZERO, 1.0)),
            Rule::Menger => Arc::new(Cuboid::new(DVec3::splat(-1.0), DVec3::splat(1.0))),
            Rule::Sierpinski => Arc::new(Tetrahedron::new(DVec3::ZERO, 1.0)),
        };
        let instances: Vec<Instance> = f
            .expand()
            .into_iter()
            .map(|(_, p)| {
                let (c, s) = match p {
                    Primitive::Sphere(s) => (s.center, s.radius),
                    Primitive::Cube(c) => (0.5 * (c.min + c.max), 0.5 * (c.max.x - c.min.x)),
                    Primitive::Tetrahedron(t) => (t.center, t.size),
                };
                Instance {
                    prototype: 0,
                    transform: Transform::translate(c)
                        .then(&Transform::scale(DVec3::splat(s)).unwrap()),
                    material: None,
                }
            })
            .collect();
        let world = Arc::new(World {
            prototypes: vec![Prototype {
                name: "unit".into(),
                geometries: vec![Geometry {
                    kind: GeometryKind::Shape(unit),
                    material: 0,
                }],
            }],
            instances: instances.into(),
        });
        for &backend in Backend::available() {
            let a = accel::build(world.clone(), backend).unwrap();
            let (mut worst, mut hits) = (0.0f64, 0);
            for ray in rays(&mut g, 2000, 1.4) {
                let want = f.intersect(&ray, 0.0, f64::INFINITY);
                let got = a.intersect(&ray, 0.0, f64::INFINITY);
                match (want, got) {
                    (Some(w), Some(h)) => {
                        hits += 1;
                        worst = worst.max((w.t - h.t()).abs() / w.t);
                    }
                    (None, None) => {}
                    (w, h) => {
                        // Only a ray grazing a primitive may differ.
                        let t = w.map(|w| w.t).or(h.map(|h| h.t())).unwrap();
                        let grazing = [w.map(|w| w.normal)]
                            .into_iter()
                            .flatten()
                            .chain(h.map(|h| h.surface.normal))
                            .any(|n| n.normalize().dot(ray.dir.normalize()).abs() < 1e-6);
                        assert!(
                            grazing,
                            "{rule:?} {backend}: {ray:?} at {t}: {w:?} vs {h:?}"
                        );
                    }
                }
            }
            eprintln!("{rule:?} depth {depth} ({backend}): {hits} hits, max relative t difference {worst:e}");
            assert!(hits > 200);
            assert!(worst < 1e-12, "{rule:?} {backend}: {worst:e}");
        }
    }
}

/// With a pixel angle the sphereflake cuts subtrees that look smaller than
/// a pixel: a cut only removes spheres (every node is drawn), so a hit can
/// only move back or vanish. The sponge's cut draws whole cubes: hits only
/// move forward or appear. Most rays do not change.
#[test]
fn level_of_detail_cuts_only_subpixel_subtrees() {
    let mut g = Rng::new(3);
    // From 6 away, the sphereflake is cut below level 4 (bound radius
    // 2 * 3^-4 = 0.025 < 0.01 * 6) and the sponge below level 3.
    let angle = 1e-2;
    for (rule, depth) in [(Rule::Sphereflake, 6), (Rule::Menger, 4)] {
        let full = RecursiveFractal::new(rule, depth, DVec3::ZERO, 1.0);
        let lod = full.clone().with_pixel_angle(angle);
        let (mut same, mut n) = (0, 0);
        for ray in rays(&mut g, 1500, 1.5) {
            let a = full.intersect(&ray, 0.0, f64::INFINITY).map(|h| h.t);
            let b = lod.intersect(&ray, 0.0, f64::INFINITY).map(|h| h.t);
            n += 1;
            if a == b {
                same += 1;
                continue;
            }
            match (rule, a, b) {
                (Rule::Sphereflake, Some(a), b) => {
                    if let Some(b) = b {
                        assert!(b > a, "{ray:?}");
                    }
                }
                (Rule::Menger, a, Some(b)) => {
                    if let Some(a) = a {
                        assert!(b < a, "{ray:?}");
                    }
                    assert!(b > 0.0);
                }
                _ => panic!("{rule:?}: {ray:?}: full {a:?}, cut {b:?}"),
            }
        }
        eprintln!("{rule:?} depth {depth}, pixel angle {angle}: {same} of {n} rays hit the same t");
        assert!(same < n, "{rule:?}: the cut changed nothing");
        assert!(same * 10 > n * 7, "{rule:?}: only {same} of {n} unchanged");
    }
}

#[test]
fn memory_does_not_grow_with_depth() {
    for rule in Rule::ALL {
        let small = RecursiveFractal::new(rule, 1, DVec3::ZERO, 1.0).memory_bytes();
        let deep = RecursiveFractal::new(rule, rule.max_depth(), DVec3::ZERO, 1.0).memory_bytes();
        assert_eq!(small, deep, "{rule:?}");
        assert!(deep < 4096, "{rule:?}: {deep} bytes");
    }
    // Depth 8 of the sphereflake (4.8e7 spheres) and 6 of the sponge (6.4e7
    // cubes) trace at full depth, with nothing allocated per primitive.
    assert_eq!(Rule::Sphereflake.primitive_count(8), 48_427_561);
    assert_eq!(Rule::Menger.primitive_count(6), 64_000_000);
    let mut g = Rng::new(5);
    for (rule, depth) in [(Rule::Sphereflake, 8), (Rule::Menger, 6)] {
        let f = RecursiveFractal::new(rule, depth, DVec3::ZERO, 1.0);
        let hits = rays(&mut g, 200, 1.2)
            .iter()
            .filter(|r| f.intersect(r, 0.0, f64::INFINITY).is_some())
            .count();
        assert!(hits > 20, "{rule:?}: {hits}");
    }
}

/// The quaternion Julia set of `q²` (c = 0) after N iterations is a ball:
/// `|q|^(2^N) <= 2` (the orbit stays within 2 for N steps), radius
/// `2^(2^-N)`. Sphere tracing with the
/// final bisection hits it where the closed-form sphere does, to the
/// bisection's width, and misses where it misses (no band of tolerance
/// around the silhouette); normals by AD are radial.
#[test]
fn julia_of_q_squared_is_the_ball_it_should_be() {
    use rootray::fractal::distance::DistanceEstimated;
    use rootray::fractal::escape::QuaternionJulia;
    let n = 8;
    let radius = 2f64.powf(0.5f64.powi(n as i32));
    let set = QuaternionJulia {
        c: [0.0; 4],
        iterations: n,
        slice: 0.0,
    };
    let de = DistanceEstimated::new(set, 1e-4).with_pixel_angle(2e-3);
    let ball = Sphere::new(DVec3::ZERO, radius);
    let mut g = Rng::new(13);
    let (mut hits, mut worst_t, mut worst_n) = (0, 0.0f64, 0.0f64);
    for ray in rays(&mut g, 3000, 1.2) {
        let a = de.intersect(&ray, 0.0, f64::INFINITY);
        let b = Shape::intersect(&ball, &ray, 0.0, f64::INFINITY);
        assert_eq!(de.occluded(&ray, 0.0, f64::INFINITY), a.is_some());
        match (a, b) {
            (Some(a), Some(b)) => {
                hits += 1;
                worst_t = worst_t.max((a.t - b.t).abs() / b.t);
                worst_n = worst_n.max(a.normal.normalize().angle_between(b.normal));
            }
            (None, None) => {}
            (a, b) => {
                // Only within an ulp-level band of tangency.
                let n = b.map(|b| b.normal).or(a.map(|a| a.normal)).unwrap();
                assert!(
                    n.normalize().dot(ray.dir.normalize()).abs() < 1e-6,
                    "{ray:?}: de {a:?} vs ball {b:?}"
                );
            }
        }
    }
    eprintln!("julia c=0, {n} iterations: {hits} hits, t within {worst_t:e}, normals within {worst_n:e} rad");
    assert!(hits > 1000);
    assert!(worst_t < 1e-12, "{worst_t:e}");
    // 2.1e-8 rad is the resolution of `angle_between` (an acos) near 0.
    assert!(worst_n < 1e-7, "{worst_n:e}");
}

/// On the Mandelbulb and a Julia set: every hit point escapes (it is the
/// outside end of the final bracket), and no point before it (sampled)
/// lies in the set, except in pieces thinner than the tolerance the march
/// may step over.
#[test]
fn distance_estimated_hits_lie_on_the_escape_boundary() {
    use rootray::fractal::distance::DistanceEstimated;
    use rootray::fractal::escape::{EscapeSet, Mandelbulb, QuaternionJulia};
    fn check<S: EscapeSet>(set: S) {
        let tol = 1e-5;
        let de = DistanceEstimated::new(set, tol);
        let set = de.set();
        let mut g = Rng::new(17);
        let (mut hits, mut skipped) = (0, 0);
        for ray in rays(&mut g, 400, 1.0) {
            let Some(h) = de.intersect(&ray, 0.0, f64::INFINITY) else {
                continue;
            };
            hits += 1;
            let p = ray.at(h.t);
            assert!(
                set.distance(p).is_some(),
                "{}: the hit is inside",
                set.name()
            );
            // Samples before the hit: a point in the set there must be in a
            // piece the march could step over (within tolerance of leaving).
            let len = ray.dir.length();
            for i in 0..400 {
                let t = h.t * i as f64 / 400.0;
                if set.distance(ray.at(t)).is_none() {
                    let thin = [-1.0, 1.0]
                        .iter()
                        .any(|s| set.distance(ray.at(t + s * tol / len)).is_some());
                    assert!(
                        thin,
                        "{}: in the set at t = {t} before the hit {}",
                        set.name(),
                        h.t
                    );
                    skipped += 1;
                }
            }
        }
        eprintln!(
            "{}: {hits} hits, {skipped} thin pieces stepped over",
            set.name()
        );
        assert!(hits > 50, "{}: {hits}", set.name());
    }
    check(Mandelbulb {
        power: 8.0,
        iterations: 6,
    });
    check(QuaternionJulia {
        c: [-0.2, 0.8, 0.0, 0.0],
        iterations: 10,
        slice: 0.0,
    });
}

/// The escape test the final bisection uses stops at the escape; it must
/// say "inside" exactly where the distance estimate says so, near the
/// boundary too (points along rays through the set, where both answers
/// occur).
#[test]
fn escape_test_agrees_with_the_distance_estimate() {
    use rootray::fractal::escape::{EscapeSet, Mandelbulb, QuaternionJulia};
    fn check<S: EscapeSet>(set: S) {
        let mut g = Rng::new(29);
        let (mut inside, mut outside) = (0, 0);
        for ray in rays(&mut g, 300, 1.0) {
            for i in 0..=400 {
                let p = ray.at(0.5 + i as f64 * 0.02);
                let by_distance = set.distance(p).is_none();
                assert_eq!(set.contains(p), by_distance, "{} at {p:?}", set.name());
                if by_distance {
                    inside += 1;
                } else {
                    outside += 1;
                }
            }
        }
        assert!(inside > 300 && outside > 1000, "{inside} {outside}");
    }
    check(Mandelbulb {
        power: 8.0,
        iterations: 6,
    });
    check(QuaternionJulia {
        c: [-0.083, 0.0, 0.83, -0.025],
        iterations: 8,
        slice: 0.0,
    });
    check(QuaternionJulia {
        c: [-0.2, 0.8, 0.0, 0.0],
        iterations: 10,
        slice: 0.0,
    });
}
