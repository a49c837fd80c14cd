//! Shadow rays: every shape whose `occluded` skips the hit (normal, error
//! bound) must answer exactly `intersect(..).is_some()`, on rays that hit,
//! miss, graze, start inside and end before, at or after the surface.
//! (The shapes share their root search between the two, so this guards
//! the hit-free path against drifting from `intersect`.)

mod polysurf;

use polysurf::Rng;
use rootray::implicit::superellipsoid::Superellipsoid;
use rootray::math::{Aabb, DVec3, Ray};
use rootray::poly::Solver;
use rootray::shapes::algebraic::{parse::parse, Algebraic, NormalMethod};
use rootray::shapes::quadric::{Quadric, QuadricForm};
use rootray::shapes::ratioquadric::RatioEllipsoid;
use rootray::shapes::sphere::Sphere;
use rootray::shapes::torus::Torus;
use rootray::shapes::Shape;

fn shapes() -> Vec<Box<dyn Shape>> {
    let z = Some((-0.5, 0.7));
    let tangle = parse("x^4 - 5*x^2 + y^4 - 5*y^2 + z^4 - 5*z^2 + 11.8", &[]).unwrap();
    vec![
        Box::new(Sphere::new(DVec3::new(0.1, -0.2, 0.05), 1.0)),
        Box::new(
            Quadric::named(QuadricForm::Ellipsoid, DVec3::ZERO, DVec3::ONE, None, None).unwrap(),
        ),
        Box::new(Quadric::named(QuadricForm::Cylinder, DVec3::ZERO, DVec3::ONE, None, z).unwrap()),
        Box::new(
            Quadric::named(QuadricForm::Hyperboloid, DVec3::ZERO, DVec3::ONE, None, z).unwrap(),
        ),
        Box::new(Torus::new(1.0, 0.3, Solver::Auto)),
        Box::new(Torus::new(1.0, 0.3, Solver::Sturm)),
        Box::new(Algebraic::new(
            tangle,
            Aabb::new(DVec3::splat(-3.0), DVec3::splat(3.0)),
            None,
            Solver::Auto,
            NormalMethod::Gradient,
        )),
        Box::new(RatioEllipsoid::new(
            DVec3::new(1.0, 0.8, 1.2),
            DVec3::splat(3.0),
        )),
        // The dedicated superellipsoid: convex (boxy), concave (a star with
        // cusps), and Barr's form.
        Box::new(Superellipsoid::new(
            DVec3::new(1.0, 0.8, 1.2),
            DVec3::new(6.0, 3.0, 2.5),
        )),
        Box::new(Superellipsoid::new(
            DVec3::new(1.0, 0.8, 1.2),
            DVec3::splat(0.8),
        )),
        Box::new(Superellipsoid::barr(DVec3::new(1.0, 0.8, 1.2), 0.3, 1.0)),
    ]
}

/// `occluded` against `intersect(..).is_some()` on one shadow segment.
fn check(shape: &dyn Shape, ray: &Ray, t_min: f64, t_max: f64) -> bool {
    let hit = shape.intersect(ray, t_min, t_max).is_some();
    assert_eq!(
        shape.occluded(ray, t_min, t_max),
        hit,
        "{} ray {ray:?} on [{t_min}, {t_max}]",
        shape.kind()
    );
    hit
}

#[test]
fn occluded_answers_exactly_whether_intersect_hits() {
    let mut rng = Rng::new(17);
    for shape in shapes() {
        let shape = shape.as_ref();
        let (mut hits, mut misses, mut grazing) = (0, 0, 0);
        for i in 0..4000 {
            // Outside, aimed at the object or past it; every fourth ray
            // starts inside the box (rays leaving the surface).
            let ray = if i % 4 == 3 {
                let r = rng.range(0.0, 1.5);
                Ray::new(rng.unit_vector() * r, rng.unit_vector())
            } else {
                let dist = rng.range(2.0, 8.0);
                rng.ray_at(dist, 1.6)
            };
            // Shadow segments: the whole ray, or cut short anywhere, or
            // empty (`t_max < t_min`).
            let t_min = if i % 3 == 0 {
                0.0
            } else {
                rng.range(0.0, 1e-3)
            };
            let t_max = match i % 5 {
                0 | 2 => f64::INFINITY,
                4 => -1.0,
                _ => rng.range(0.0, 1.2),
            };
            if check(shape, &ray, t_min, t_max) {
                hits += 1;
            } else {
                misses += 1;
            }
            let Some(h) = shape.intersect(&ray, 0.0, f64::INFINITY) else {
                continue;
            };
            // Segments ending exactly at the hit (inclusive) and one ulp
            // before it.
            check(shape, &ray, 0.0, h.t);
            check(shape, &ray, 0.0, f64::from_bits(h.t.to_bits() - 1));
            // Grazing rays: through the hit point moved off the surface
            // by 0 to 1e-6 along the normal, tangent to the surface there.
            let n = h.normal.normalize();
            let tangent = n.cross(rng.unit_vector()).normalize();
            let p = ray.at(h.t);
            for off in [0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-6, -1e-6] {
                let graze = Ray::new(p + off * n - 3.0 * tangent, tangent);
                grazing += check(shape, &graze, 0.0, f64::INFINITY) as usize;
            }
        }
        // Both answers occur often, so the comparison covers both.
        assert!(
            hits > 400 && misses > 400 && grazing > 400,
            "{}: {hits} hits, {misses} misses, {grazing} grazing hits",
            shape.kind()
        );
    }
}
