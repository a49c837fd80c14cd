//! Algebraic surfaces: known hits up to degree 16, hit points on the surface
//! for the slide surfaces, tangle cube, Kummer and Barth with every solver,
//! the two coefficient-forming methods agreeing, crossings vs `contains`,
//! the central-difference normal's angular error against the exact
//! gradient, and scene errors pointing into the equation string.

mod polysurf;

use std::path::Path;

use polysurf::{check_crossings_vs_contains, Rng};
use rootray::math::{Aabb, DVec3, Ray};
use rootray::poly::Solver;
use rootray::shapes::algebraic::{parse::parse, Algebraic, NestedHorner, NormalMethod};
use rootray::shapes::Shape;

fn surface(
    eq: &str,
    params: &[(&str, f64)],
    half: f64,
    clip: Option<f64>,
    solver: Solver,
) -> Algebraic {
    let params: Vec<(String, f64)> = params.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let f = parse(eq, &params).unwrap_or_else(|e| panic!("{eq}: {e:?}"));
    let b = Aabb::new(DVec3::splat(-half), DVec3::splat(half));
    Algebraic::new(f, b, clip, solver, NormalMethod::Gradient)
}

/// The scenes' surfaces: (name, surface).
fn gallery(solver: Solver) -> Vec<(&'static str, Algebraic)> {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    vec![
        ("slide-1", surface("(x^2+y^2+z^2-a*k^2)^2 - b*((z-k)^2-2*x^2)*((z+k)^2-2*y^2)", &[("a", 0.8), ("b", 0.6), ("k", 1.0)], 2.0, None, solver)),
        ("slide-2", surface("8*x^2 - x*y^2 + x*z^2 + y^2 + z^2 - 8", &[], 3.0, Some(3.0), solver)),
        ("slide-3", surface("(x+y+z)^3 = x^3+y^3+z^3+1", &[], 3.0, Some(2.5), solver)),
        ("tangle", surface("x^4 - 5*x^2 + y^4 - 5*y^2 + z^4 - 5*z^2 + 11.8", &[], 2.4, None, solver)),
        ("kummer", surface(
            "(x^2+y^2+z^2-mu2)^2 - (3*mu2-1)/(3-mu2) * (1-z-r2*x)*(1-z+r2*x)*(1+z+r2*y)*(1+z-r2*y)",
            &[("mu2", 1.3), ("r2", 2f64.sqrt())], 3.0, Some(3.0), solver)),
        ("barth", surface(
            "4*(p^2*x^2-y^2)*(p^2*y^2-z^2)*(p^2*z^2-x^2) - (1+2*p)*(x^2+y^2+z^2-1)^2",
            &[("p", phi)], 1.7, Some(1.7), solver)),
    ]
}

#[test]
fn known_hits_up_to_degree_16() {
    for solver in Solver::ALL {
        // (x²+y²+z²)^n = 4^n is the sphere of radius 2 at every degree 2n.
        // A box of ±3: the degree-16 polynomial's monomial coefficients
        // cancel by ~1e7 across it, and every solver must still find the
        // near root from 1e4 away (session 1 saw Sturm miss it; on
        // 2026-12-16 it passes with either Sturm remainder threshold).
        for n in 1..=8 {
            let s = surface(
                &format!("(x^2+y^2+z^2)^{n} - 4^{n}"),
                &[],
                3.0,
                None,
                solver,
            );
            assert_eq!(s.degree(), 2 * n);
            for &d in &[5.0, 1e4] {
                let ray = Ray::new(DVec3::new(0.3, -0.2, d), DVec3::new(0.0, 0.0, -1.0));
                let h = s
                    .intersect(&ray, 0.0, f64::INFINITY)
                    .unwrap_or_else(|| panic!("{solver} n={n} misses"));
                let want = d - (4.0f64 - 0.13).sqrt();
                assert!(
                    (h.t - want).abs() < 1e-9 * d,
                    "{solver} degree {}: t {} want {want}",
                    2 * n,
                    h.t
                );
                let p = ray.at(h.t);
                assert!((h.normal.normalize() - p / p.length()).length() < 1e-9);
            }
        }
        // Tangle cube along the diagonal plane y = z = 0 at x: x⁴ - 5x² + 11.8
        // has no real root, but at y = z = 1.5 it does.
        let s = surface(
            "x^4 - 5*x^2 + y^4 - 5*y^2 + z^4 - 5*z^2 + 11.8",
            &[],
            2.4,
            None,
            solver,
        );
        let ray = Ray::new(DVec3::new(10.0, 1.5, 1.5), -DVec3::X);
        let h = s.intersect(&ray, 0.0, f64::INFINITY).unwrap();
        // x⁴ - 5x² + (2 (1.5⁴ - 5·1.5²) + 11.8) = 0, largest root.
        let c = 2.0 * (1.5f64.powi(4) - 5.0 * 2.25) + 11.8;
        let x = ((5.0 + (25.0 - 4.0 * c).sqrt()) / 2.0).sqrt();
        assert!(
            (h.t - (10.0 - x)).abs() < 1e-12,
            "{solver}: {} vs {}",
            h.t,
            10.0 - x
        );
    }
}

#[test]
fn hit_points_lie_on_the_surface_for_every_solver() {
    for solver in Solver::ALL {
        for (name, s) in gallery(solver) {
            let mut rng = Rng::new(21);
            let mut hits = 0;
            for _ in 0..1500 {
                let dist = rng.range(4.0, 1e3);
                let ray = rng.ray_at(dist, 1.5);
                if let Some(h) = s.intersect(&ray, 0.0, f64::INFINITY) {
                    hits += 1;
                    let p = ray.at(h.t);
                    assert!(
                        s.bounds().padded(1e-9, 0.0).contains(p),
                        "{name}: outside bounds"
                    );
                    let e = s.eval(p);
                    let g = e.grad.length();
                    // Relative to the surface's scale (1) and the eye distance;
                    // singular points (Kummer's and Barth's nodes) have a tiny
                    // gradient, so they are measured by |F| alone there.
                    let dist = if g > 1e-3 { e.f.abs() / g } else { e.f.abs() };
                    assert!(
                        dist <= 1e-9 * ray.origin.length(),
                        "{solver} {name}: {dist:e} at {p}"
                    );
                    if g > 1e-3 {
                        assert!(
                            dist <= h.error,
                            "{solver} {name}: error {:e} < {dist:e}",
                            h.error
                        );
                    }
                }
            }
            assert!(hits > 100, "{solver} {name}: {hits} hits");
        }
    }
}

#[test]
fn substitution_and_nested_horner_agree() {
    let mut rng = Rng::new(4);
    for (name, s) in gallery(Solver::Auto) {
        let f = s.polynomial();
        let h = NestedHorner::new(f);
        for _ in 0..200 {
            let o = DVec3::new(
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
            );
            let d = rng.unit_vector() * rng.range(0.5, 4.0);
            let (a, b) = (f.ray_poly_naive(o, d), h.ray_poly(o, d));
            assert_eq!(a.degree(), b.degree(), "{name}");
            let scale = a.coeffs().iter().fold(0.0f64, |m, c| m.max(c.abs()));
            for (x, y) in a.coeffs().iter().zip(b.coeffs()) {
                assert!((x - y).abs() <= 1e-12 * scale, "{name}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn crossings_agree_with_contains() {
    let mut rng = Rng::new(13);
    for (name, s) in gallery(Solver::Sturm) {
        let rays: Vec<Ray> = (0..600).map(|_| rng.ray_at(6.0, 1.5)).collect();
        let n = check_crossings_vs_contains(&s, &rays);
        assert!(n > 50, "{name}: {n}");
    }
}

#[test]
fn clipped_solids_cross_at_the_clip_boundary() {
    // The half-space z < 0 cut by a ±2 box and a unit sphere: a ray at
    // z = -0.5 enters and leaves through the sphere, with its normal.
    let s = surface("z", &[], 2.0, Some(1.0), Solver::Auto);
    let ray = Ray::new(DVec3::new(5.0, 0.0, -0.5), -DVec3::X);
    let mut out = Vec::new();
    s.crossings(&ray, 0.0, f64::INFINITY, &mut out).unwrap();
    assert_eq!(out.len(), 2, "{out:?}");
    let x = 0.75f64.sqrt();
    assert!(out[0].entering && !out[1].entering);
    assert!((out[0].hit.t - (5.0 - x)).abs() < 1e-12 && (out[1].hit.t - (5.0 + x)).abs() < 1e-12);
    assert!(
        (out[0].hit.normal - DVec3::new(x, 0.0, -0.5)).length() < 1e-9,
        "{:?}",
        out[0].hit.normal
    );
    assert_eq!(s.contains(DVec3::new(0.0, 0.0, -0.5)), Some(true));
    assert_eq!(s.contains(DVec3::new(0.0, 0.0, 0.5)), Some(false));
    assert_eq!(s.contains(DVec3::new(0.0, 0.0, -1.5)), Some(false));
}

/// The lecture's central-difference normal against the exact gradient on
/// the smooth gallery surfaces: measured max angle 3.0e-8 rad (default
/// step); asserted below 1e-7 rad. A much coarser step shows the
/// bound can fail.
#[test]
fn central_difference_normal_angle_error_is_bounded() {
    let measure = |step: Option<f64>| -> f64 {
        let mut worst = 0.0f64;
        for (name, s) in gallery(Solver::Auto) {
            if name == "kummer" || name == "barth" {
                continue; // nodes: the gradient vanishes, angles are meaningless
            }
            let h = step.unwrap_or_else(|| NormalMethod::default_step(&s.bounds()));
            let cd = s
                .clone()
                .with_normals(NormalMethod::CentralDifference { h });
            let mut rng = Rng::new(8);
            for _ in 0..800 {
                let ray = rng.ray_at(8.0, 1.5);
                let (Some(a), Some(b)) = (
                    s.intersect(&ray, 0.0, f64::INFINITY),
                    cd.intersect(&ray, 0.0, f64::INFINITY),
                ) else {
                    continue;
                };
                if a.normal.length() < 1e-2 {
                    continue;
                }
                let cos = a
                    .normal
                    .normalize()
                    .dot(b.normal.normalize())
                    .clamp(-1.0, 1.0);
                worst = worst.max(cos.acos());
            }
        }
        worst
    };
    let default = measure(None);
    eprintln!("central-difference normal: max angle {default:e} rad (default step)");
    assert!(default < 1e-7, "max angle {default:e}");
    let coarse = measure(Some(0.05));
    eprintln!("central-difference normal: max angle {coarse:e} rad (step 0.05)");
    assert!(coarse > 1e-7, "the test should be able to fail: {coarse:e}");
}

fn load(text: &str) -> Result<rootray::scene::Scene, rootray::scene::SceneError> {
    rootray::scene::format::load_str(text, Path::new("a.kdl"))
}

/// Line and 1-based column of the first occurrence of `needle` in `text`.
fn position_of(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).unwrap();
    let line = text[..at].matches('\n').count() + 1;
    let col = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

#[test]
fn parse_errors_point_into_the_equation() {
    let cases = [
        ("x^2 + sqrt(y) - 1", "sqrt", "functions"),
        ("x^2.5 + y", "2.5", "non-negative integer"),
        ("x^-2 + y", "-2", "non-negative integer"),
        ("x^2 / (y + 1)", "/", "division"),
        ("x^2 + q*y", "q", "unknown name `q`"),
        ("(x^2+y^2)^9", "^9", "degree would be 18"),
        ("x^2 + |y|", "|", "absolute"),
        ("x + 2y", "y", "unexpected"),
    ];
    for (eq, culprit, what) in cases {
        for style in ["child", "prop"] {
            let text = match style {
                "child" => format!("// scene\nalgebraic {{\n    bounds -1 -1 -1 1 1 1\n    equation \"{eq}\"\n}}\n"),
                _ => format!("algebraic equation=\"{eq}\" {{ bounds -1 -1 -1 1 1 1 }}\n"),
            };
            let e = load(&text).unwrap_err();
            // The culprit's position within the equation string.
            let eq_at = text.find(eq).unwrap();
            let (line, col) = position_of(
                &text[..],
                &text[eq_at..][..eq.find(culprit).unwrap() + culprit.len()],
            );
            let want_col = col + eq.find(culprit).unwrap();
            assert_eq!((e.line, e.col), (line, want_col), "{style} `{eq}`: {e}");
            assert_eq!(e.key.as_deref(), Some("equation"), "{e}");
            assert!(e.message.contains(what), "`{eq}`: {e}");
        }
    }
}

#[test]
fn scene_keys_are_checked() {
    let err = |t: &str| load(t).unwrap_err();
    let e = err("algebraic { equation \"x^2+y^2+z^2-1\" }");
    assert_eq!(e.key.as_deref(), Some("bounds"), "{e}");
    let e = err("algebraic { equation \"x^2+y^2+z^2-1\"; bounds 1 -1 -1 -1 1 1 }");
    assert_eq!(e.key.as_deref(), Some("bounds"), "{e}");
    let e =
        err("algebraic { equation \"x^2+y^2+z^2-1\"; bounds -1 -1 -1 1 1 1; solver \"newton\" }");
    assert!(e.message.contains("unknown solver"), "{e}");
    let e =
        err("algebraic { equation \"x^2+y^2+z^2-a\"; bounds -1 -1 -1 1 1 1; params a=\"one\" }");
    assert_eq!(e.key.as_deref(), Some("params"), "{e}");
    let e =
        err("algebraic { equation \"x^2+y^2+z^2-1\"; bounds -1 -1 -1 1 1 1; normal \"sobel\" }");
    assert_eq!(e.key.as_deref(), Some("normal"), "{e}");
    let e = err("algebraic { equation \"3 = 3\"; bounds -1 -1 -1 1 1 1 }");
    assert!(e.message.contains("does not depend"), "{e}");
    load("algebraic { equation \"x^2+y^2+z^2-a\"; params a=0.5; bounds -1 -1 -1 1 1 1; solver \"sturm\"; normal \"central-difference\"; normal-step 1e-5; clip-radius 0.9 }").unwrap();
}
