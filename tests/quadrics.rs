//! Quadrics: known hits, hit points on the surface, tangent and far rays,
//! crossings agreeing with `contains`, the general matrix form agreeing
//! with the named one, and scene errors for unbounded forms.

mod polysurf;

use std::path::Path;

use polysurf::{check_crossings_vs_contains, Rng};
use rootray::math::{Aabb, DVec3, Ray};
use rootray::shapes::quadric::{Quadric, QuadricForm};
use rootray::shapes::Shape;

fn named(form: QuadricForm, radii: DVec3, clip_z: Option<(f64, f64)>) -> Quadric {
    Quadric::named(form, DVec3::ZERO, radii, None, clip_z).unwrap()
}

fn all_forms() -> Vec<Quadric> {
    let z = Some((-1.5, 1.5));
    vec![
        named(QuadricForm::Ellipsoid, DVec3::new(1.0, 0.7, 1.3), None),
        named(QuadricForm::Cylinder, DVec3::ONE, z),
        named(QuadricForm::Cone, DVec3::new(0.5, 0.5, 1.0), z),
        named(QuadricForm::Paraboloid, DVec3::ONE, Some((0.0, 2.0))),
        named(QuadricForm::Hyperboloid, DVec3::ONE, z),
        named(QuadricForm::Hyperboloid2, DVec3::new(0.6, 0.6, 0.5), z),
        Quadric::from_coefficients(
            [1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0],
            Some(Aabb::new(DVec3::splat(-1.0), DVec3::splat(1.0))),
        )
        .unwrap(),
    ]
}

#[test]
fn known_rays_hit_at_known_t() {
    let down = |x: f64, y: f64| Ray::new(DVec3::new(x, y, 10.0), DVec3::new(0.0, 0.0, -1.0));
    let side = |y: f64, z: f64| Ray::new(DVec3::new(10.0, y, z), DVec3::new(-1.0, 0.0, 0.0));
    let cases: Vec<(Quadric, Ray, f64)> = vec![
        (
            Quadric::named(
                QuadricForm::Ellipsoid,
                DVec3::new(1.0, 2.0, 3.0),
                DVec3::splat(2.0),
                None,
                None,
            )
            .unwrap(),
            Ray::new(DVec3::new(1.0, 2.0, 13.0), DVec3::new(0.0, 0.0, -2.0)),
            4.0,
        ),
        (
            named(QuadricForm::Cylinder, DVec3::ONE, Some((-1.0, 1.0))),
            side(0.0, 0.5),
            9.0,
        ),
        // Cone x² + y² = z²/4 at z = 1: x = 0.5.
        (
            named(
                QuadricForm::Cone,
                DVec3::new(0.5, 0.5, 1.0),
                Some((0.0, 2.0)),
            ),
            side(0.0, 1.0),
            9.5,
        ),
        // Paraboloid x² + y² = z at (0.5, 0): z = 0.25.
        (
            named(QuadricForm::Paraboloid, DVec3::ONE, Some((0.0, 4.0))),
            down(0.5, 0.0),
            9.75,
        ),
        (
            named(QuadricForm::Hyperboloid, DVec3::ONE, Some((-1.0, 1.0))),
            side(0.0, 0.0),
            9.0,
        ),
        // Two sheets: on the axis z = 1 (upper cup).
        (
            named(QuadricForm::Hyperboloid2, DVec3::ONE, Some((-3.0, 3.0))),
            down(0.0, 0.0),
            9.0,
        ),
    ];
    for (q, ray, t) in cases {
        let hit = q
            .intersect(&ray, 0.0, f64::INFINITY)
            .unwrap_or_else(|| panic!("{:?} misses", q.form));
        assert!(
            (hit.t - t).abs() < 1e-12,
            "{:?}: t = {} want {t}",
            q.form,
            hit.t
        );
        // The normal is the outward gradient: against the ray when it comes
        // from outside, along it from inside.
        let inside = q.eval(ray.origin).f < 0.0;
        assert_eq!(hit.normal.dot(ray.dir) > 0.0, inside, "{:?}", q.form);
    }
}

#[test]
fn hit_points_lie_on_the_surface_and_in_the_bounds() {
    let mut rng = Rng::new(7);
    for q in all_forms() {
        let mut hits = 0;
        for _ in 0..4000 {
            let dist = rng.range(3.0, 1e4);
            let ray = rng.ray_at(dist, 1.2);
            if let Some(h) = q.intersect(&ray, 0.0, f64::INFINITY) {
                hits += 1;
                let p = ray.at(h.t);
                let e = q.eval(p);
                let dist = e.f.abs() / e.grad.length();
                // Relative to the scene scale (1) and the eye distance.
                assert!(
                    dist <= 1e-12 * ray.origin.length().max(1.0),
                    "{:?}: |F|/|grad F| = {dist:e}",
                    q.form
                );
                assert!(
                    dist <= h.error,
                    "{:?}: error bound {:e} < {dist:e}",
                    q.form,
                    h.error
                );
                assert!(
                    q.bounds().padded(1e-9, 0.0).contains(p),
                    "{:?}: {p} outside",
                    q.form
                );
            }
        }
        assert!(hits > 400, "{:?}: only {hits} hits", q.form);
    }
}

#[test]
fn tangent_and_near_tangent_rays_on_a_sphere() {
    let s = Quadric::named(
        QuadricForm::Ellipsoid,
        DVec3::ZERO,
        DVec3::splat(1.0),
        None,
        None,
    )
    .unwrap();
    for &dist in &[5.0, 1e3, 1e6] {
        let ray = |y: f64| Ray::new(DVec3::new(0.0, y, dist), DVec3::new(0.0, 0.0, -1.0));
        // Exactly tangent: reported once, at the tangent point.
        let h = s
            .intersect(&ray(1.0), 0.0, f64::INFINITY)
            .expect("tangent ray hits");
        assert!((h.t - dist).abs() <= 1e-6 * dist, "t = {} at {dist}", h.t);
        assert!(s.intersect(&ray(1.0 + 1e-6), 0.0, f64::INFINITY).is_none());
        let h = s
            .intersect(&ray(1.0 - 1e-6), 0.0, f64::INFINITY)
            .expect("just inside hits");
        // Near-tangent entry: z = sqrt(1 - y²) ≈ 1.414e-3.
        let z = (1.0f64 - (1.0 - 1e-6f64).powi(2)).sqrt();
        assert!(
            (h.t - (dist - z)).abs() <= 1e-9 * dist,
            "t = {} want {}",
            h.t,
            dist - z
        );
    }
}

#[test]
fn far_rays_keep_their_digits() {
    // A unit sphere seen from 1e8: t = D - 1 to a few ulps of D.
    let s = Quadric::named(QuadricForm::Ellipsoid, DVec3::ZERO, DVec3::ONE, None, None).unwrap();
    let d = 1e8;
    let h = s
        .intersect(
            &Ray::new(DVec3::new(0.0, 0.0, d), -DVec3::Z),
            0.0,
            f64::INFINITY,
        )
        .unwrap();
    assert!(
        (h.t - (d - 1.0)).abs() <= 4.0 * f64::EPSILON * d,
        "t = {}",
        h.t
    );
}

#[test]
fn general_matrix_equals_the_named_form() {
    // The ellipsoid x²/4 + y² + z²/9 = 1 as a 4x4 matrix, its bounds derived.
    let m = [
        [0.25, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0 / 9.0, 0.0],
        [0.0, 0.0, 0.0, -1.0],
    ];
    let g = Quadric::from_matrix(m, None).unwrap();
    let n = named(QuadricForm::Ellipsoid, DVec3::new(2.0, 1.0, 3.0), None);
    let (gb, nb) = (g.bounds(), n.bounds());
    assert!(
        (gb.min - nb.min).abs().max_element() < 1e-8
            && (gb.max - nb.max).abs().max_element() < 1e-8
    );
    let mut rng = Rng::new(3);
    for _ in 0..2000 {
        let ray = rng.ray_at(10.0, 3.0);
        let (a, b) = (
            g.intersect(&ray, 0.0, f64::INFINITY),
            n.intersect(&ray, 0.0, f64::INFINITY),
        );
        match (a, b) {
            (Some(a), Some(b)) => assert!((a.t - b.t).abs() < 1e-12 * a.t),
            (None, None) => {}
            (a, b) => {
                // Only a grazing ray may differ.
                let h = a.or(b).unwrap();
                assert!(
                    h.normal.normalize().dot(ray.dir.normalize()).abs() < 1e-3,
                    "{a:?} vs {b:?}"
                );
            }
        }
    }
    // Indefinite A without a clip box is refused.
    assert!(
        Quadric::from_coefficients([1.0, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0], None)
            .is_err()
    );
}

#[test]
fn crossings_agree_with_contains() {
    let mut rng = Rng::new(11);
    for q in all_forms() {
        let rays: Vec<Ray> = (0..1500).map(|_| rng.ray_at(6.0, 1.5)).collect();
        let n = check_crossings_vs_contains(&q, &rays);
        assert!(n > 100, "{:?}: {n}", q.form);
    }
    // A ray down the axis of a clipped cylinder enters and leaves through the
    // slab faces (the solid is {F < 0} cut by the bounds).
    let c = named(QuadricForm::Cylinder, DVec3::ONE, Some((-1.0, 1.0)));
    let mut out = Vec::new();
    c.crossings(
        &Ray::new(DVec3::new(0.0, 0.0, 5.0), -DVec3::Z),
        0.0,
        f64::INFINITY,
        &mut out,
    )
    .unwrap();
    assert_eq!(out.len(), 2);
    assert!(out[0].entering && !out[1].entering);
    assert!((out[0].hit.t - 4.0).abs() < 1e-12 && (out[1].hit.t - 6.0).abs() < 1e-12);
    assert_eq!(out[0].hit.normal, DVec3::Z);
    // The same when the interval is exactly the box range, as CSG asks.
    out.clear();
    let axis = Ray::new(DVec3::new(0.0, 0.0, 5.0), -DVec3::Z);
    let (lo, hi) = c
        .bounds()
        .ray_range(&axis, f64::NEG_INFINITY, f64::INFINITY)
        .unwrap();
    c.crossings(&axis, lo, hi, &mut out).unwrap();
    assert_eq!(out.len(), 2, "{out:?}");
    assert!(out[0].entering && !out[1].entering);
}

fn scene_error(text: &str) -> rootray::scene::SceneError {
    rootray::scene::format::load_str(text, Path::new("t.kdl")).unwrap_err()
}

#[test]
fn unbounded_forms_need_a_clip_region() {
    let e = scene_error("quadric { form \"cylinder\" }\n");
    assert_eq!(
        (e.line, e.col, e.key.as_deref()),
        (1, 1, Some("clip")),
        "{e}"
    );
    assert!(e.message.contains("unbounded"), "{e}");
    let e = scene_error("\n  quadric { coefficients 1 1 -1 0 0 0 0 0 0 -1 }\n");
    assert_eq!((e.line, e.col), (2, 3), "{e}");
    let e = scene_error("quadric { form \"cone\"; clip-z 1 0 }\n");
    assert_eq!(e.key.as_deref(), Some("clip-z"), "{e}");
    let e = scene_error("quadric { form \"torus\" }\n");
    assert!(e.message.contains("unknown form"), "{e}");
    // Bounded and clipped ones load.
    for ok in [
        "quadric { form \"cylinder\"; clip-z -1 1 }",
        "quadric { form \"hyperboloid\"; clip -2 -2 -1 2 2 1 }",
        "quadric { form \"ellipsoid\"; radii 1 2 3; center 0 1 0 }",
        "quadric { matrix 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 -1 }",
    ] {
        rootray::scene::format::load_str(ok, Path::new("t.kdl"))
            .unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
}
