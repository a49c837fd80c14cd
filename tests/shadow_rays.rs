//! Shadow rays: every shape whose `occluded` skips the hit (normal, error
//! bound) must answer exactly `intersect(..).is_some()`, on rays that hit,
//! miss, graze, start inside and end before or after the surface.

mod polysurf;

use polysurf::Rng;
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
    ]
}

#[test]
fn occluded_answers_exactly_whether_intersect_hits() {
    let mut rng = Rng(17);
    for shape in shapes() {
        let (mut hits, mut misses) = (0, 0);
        for i in 0..4000 {
            // Outside, aimed at the object or past it; every fourth ray
            // starts inside the box (rays leaving the surface).
            let ray = if i % 4 == 3 {
                let r = rng.range(0.0, 1.5);
                Ray::new(rng.unit() * r, rng.unit())
            } else {
                let dist = rng.range(2.0, 8.0);
                rng.ray_at(dist, 1.6)
            };
            // Shadow segments: the whole ray, or cut short anywhere.
            let t_min = if i % 3 == 0 {
                0.0
            } else {
                rng.range(0.0, 1e-3)
            };
            let t_max = if i % 2 == 0 {
                f64::INFINITY
            } else {
                rng.range(0.0, 1.2)
            };
            let hit = shape.intersect(&ray, t_min, t_max).is_some();
            assert_eq!(
                shape.occluded(&ray, t_min, t_max),
                hit,
                "{} ray {ray:?} on [{t_min}, {t_max}]",
                shape.kind()
            );
            if hit {
                hits += 1;
            } else {
                misses += 1;
            }
        }
        // Both answers occur often, so the comparison covers both.
        assert!(
            hits > 400 && misses > 400,
            "{}: {hits} hits, {misses} misses",
            shape.kind()
        );
    }
}
