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
        let instances = f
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
            instances,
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
