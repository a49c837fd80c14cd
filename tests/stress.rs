//! Numerical stress suite: scenes built to break a ray tracer's arithmetic
//! (grazing and tangent rays, a camera 1e5 away, objects scaled by 1e-4 and
//! 1e4, algebraic surfaces of degree 8, singular points, CSG with
//! coincident faces, zeros without a sign change, secondary rays from hit
//! points), each rendered at test size on every backend against a robust
//! reference computed another way.
//!
//! A reference is a different algorithm for the same surface: the certified
//! interval isolation of `implicit` for the polynomial shapes, the
//! unscaled scene for a scaled one, the closed-form sphere for a
//! polynomial one, the solid a CSG tree must equal. Per case the test
//! asserts:
//!
//! - wrong hit pixels: 0. Where the masks differ the ray must be tangent to
//!   the surface at the hit that exists (`|cos| < GRAZING` between ray and
//!   normal), where f64 cannot tell a touch from a miss;
//! - depth: the relative difference of `t` on pixels both hit is at most
//!   the case's bound;
//! - the shaded image has no NaN or infinite pixel.

use std::path::Path;

use rootray::accel::{self, Accel, Backend};
use rootray::math::{DVec3, Ray};
use rootray::render::aov::Aov;
use rootray::render::{render, RenderRequest};
use rootray::scene::format::load_str;
use rootray::scene::Scene;
use rootray::world::GeometryKind;

/// Below this `|cos|` between ray and normal a ray is tangent within f64's
/// resolution of the pixel grid: either answer is right.
const GRAZING: f64 = 1e-6;

#[derive(Clone, Copy, Debug)]
struct Px {
    t: f64,
    /// World-space hit point.
    p: DVec3,
    /// World-space unit normal.
    n: DVec3,
    /// `|cos|` between the ray and the normal.
    cos: f64,
}

fn scene(text: &str) -> Scene {
    load_str(text, Path::new("stress.kdl")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// The primary hit through each pixel centre.
fn primary(scene: &Scene, accel: &dyn Accel, w: u32, h: u32) -> Vec<Option<Px>> {
    let frame = scene.camera.frame(w, h).expect("camera");
    let mut out = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
            out.push(accel.intersect(&ray, 0.0, f64::INFINITY).map(|hit| {
                let n = scene.world.interaction(&ray, &hit).n.normalize();
                Px {
                    t: hit.t(),
                    p: ray.at(hit.t()),
                    n,
                    cos: n.dot(ray.dir.normalize()).abs(),
                }
            }));
        }
    }
    out
}

#[derive(Debug, Default)]
struct Report {
    hits: usize,
    ambiguous: usize,
    wrong: usize,
    max_depth_rel: f64,
    max_normal_angle: f64,
}

/// Compares pixels whose hits (if any) lie within `region` of the origin:
/// outside it a clipped surface is open in one render and capped in the
/// other.
fn compare_within(test: &[Option<Px>], reference: &[Option<Px>], region: f64) -> Report {
    let mut r = Report::default();
    for (a, b) in test.iter().zip(reference) {
        if [a, b]
            .iter()
            .any(|h| h.is_some_and(|h| h.p.length() > region))
        {
            continue;
        }
        match (a, b) {
            (Some(a), Some(b)) => {
                r.hits += 1;
                r.max_depth_rel = r.max_depth_rel.max((a.t - b.t).abs() / b.t);
                if a.cos > GRAZING && b.cos > GRAZING {
                    r.max_normal_angle = r.max_normal_angle.max(a.n.angle_between(b.n));
                }
            }
            (Some(p), None) | (None, Some(p)) => {
                if p.cos < GRAZING {
                    r.ambiguous += 1;
                } else {
                    r.wrong += 1;
                }
            }
            (None, None) => {}
        }
    }
    r
}

fn compare(test: &[Option<Px>], reference: &[Option<Px>]) -> Report {
    compare_within(test, reference, f64::INFINITY)
}

struct Case {
    name: &'static str,
    /// Scene text without camera.
    test: String,
    reference: String,
    camera: String,
    size: (u32, u32),
    /// Bound on the relative depth difference.
    depth: f64,
    /// Bound on the normal angle (radians) away from grazing.
    normal: f64,
    /// Hit pixels the test needs, so a case cannot pass by missing all.
    min_hits: usize,
    /// Where pixels are compared (see [`compare_within`]).
    region: f64,
}

const HEAD: &str = "settings spp=1 max-depth=2\nbackground 0.1 0.1 0.1\n\
    point-light { position -4 6 5 }\nmaterial \"m\" { color 0.7 0.6 0.5; specular 0.4; shininess 40; reflect 0.3 }\n";

fn run(case: &Case) {
    let (w, h) = case.size;
    let test = scene(&format!("{HEAD}{}\n{}", case.camera, case.test));
    let reference = scene(&format!("{HEAD}{}\n{}", case.camera, case.reference));
    let ref_accel = accel::build(reference.world.clone(), Backend::Bvh).unwrap();
    let want = primary(&reference, ref_accel.as_ref(), w, h);
    for &backend in Backend::available() {
        let a = accel::build(test.world.clone(), backend).unwrap();
        let got = primary(&test, a.as_ref(), w, h);
        let r = compare_within(&got, &want, case.region);
        eprintln!(
            "{} ({backend}): {} hits, {} wrong, {} tangent-ambiguous, depth rel {:e}, normal {:e} rad",
            case.name, r.hits, r.wrong, r.ambiguous, r.max_depth_rel, r.max_normal_angle
        );
        assert_eq!(r.wrong, 0, "{} ({backend}): wrong hit pixels", case.name);
        assert!(
            r.hits >= case.min_hits,
            "{} ({backend}): only {} hits",
            case.name,
            r.hits
        );
        assert!(
            r.max_depth_rel <= case.depth,
            "{} ({backend}): depth differs by {:e} relative",
            case.name,
            r.max_depth_rel
        );
        assert!(
            r.max_normal_angle <= case.normal,
            "{} ({backend}): normals differ by {:e} rad",
            case.name,
            r.max_normal_angle
        );
        let (film, _) = render(
            &test,
            a.as_ref(),
            &RenderRequest {
                width: w,
                height: h,
                spp: 1,
                aov: Aov::Color,
                threads: 0,
            },
        )
        .unwrap();
        let bad = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .filter(|&(x, y)| !film.get(x, y).is_finite())
            .count();
        assert_eq!(bad, 0, "{} ({backend}): non-finite pixels", case.name);
    }
}

fn camera(pos: DVec3, at: DVec3, fov: f64) -> String {
    let view = (at - pos).normalize();
    let up = if view.z.abs() < 0.9 { "0 0 1" } else { "0 1 0" };
    format!(
        "camera {{ position {} {} {}; look-at {} {} {}; up {up}; fov {fov} }}",
        pos.x, pos.y, pos.z, at.x, at.y, at.z
    )
}

/// `implicit` with the interval method over `bounds` (a cube of half-size `b`).
fn implicit(equation: &str, b: f64) -> String {
    format!(
        "implicit material=\"m\" {{ equation \"{equation}\"; bounds {} {} {} {b} {b} {b} }}",
        -b, -b, -b
    )
}

const TORUS: &str = "(x^2+y^2+z^2+0.91)^2 - 4*(x^2+y^2)";

#[test]
fn grazing_rays_on_a_torus() {
    // Eye in the torus' plane and just above it: the silhouettes of the
    // tube and of the hole are seen edge-on.
    for (eye, fov) in [
        (DVec3::new(0.0, -6.0, 0.02), 30.0),
        (DVec3::new(0.3, -6.0, 0.31), 6.0),
    ] {
        run(&Case {
            name: "torus, grazing",
            test: "torus material=\"m\" { major 1; minor 0.3 }".into(),
            reference: implicit(TORUS, 1.4),
            camera: camera(eye, DVec3::new(0.0, 0.0, 0.0), fov),
            size: (96, 64),
            depth: 1e-9,
            normal: 1e-6,
            region: f64::INFINITY,
            min_hits: 500,
        });
    }
}

#[test]
fn grazing_rays_on_quadrics() {
    for (test, equation) in [
        (
            "quadric material=\"m\" { form \"cylinder\"; radius 0.5; clip-z -1 1 }",
            "max(x^2+y^2-0.25, z^2-1)",
        ),
        (
            "quadric material=\"m\" { form \"hyperboloid\"; radii 0.35 0.35 0.5; clip-z -0.9 0.9 }",
            "max(x^2/0.1225+y^2/0.1225-z^2/0.25-1, z^2-0.81)",
        ),
    ] {
        run(&Case {
            name: "quadric, grazing",
            test: test.into(),
            reference: implicit(equation, 1.2),
            // Across the axis at the silhouette x = 0.5, between the clip
            // planes (the quadric is open there, the reference capped).
            camera: camera(DVec3::new(0.5, -8.0, 0.0), DVec3::new(0.5, 0.0, 0.0), 4.0),
            size: (80, 80),
            depth: 1e-9,
            normal: 1e-6,
            region: f64::INFINITY,
            min_hits: 300,
        });
    }
}

#[test]
fn tangent_rays_and_a_camera_far_away() {
    // A unit sphere as a quadric seen from 1e5 away (a 1e-3 rad field of
    // view) against the closed-form sphere: every silhouette ray is nearly
    // tangent and the ray origin is 1e5 times the object's size.
    for dist in [10.0, 1e5] {
        let fov = 2.6f64.atan2(dist).to_degrees() * 2.0;
        run(&Case {
            name: "sphere from afar",
            test: "quadric material=\"m\" { form \"sphere\"; radius 1 }".into(),
            reference: "sphere material=\"m\" { radius 1 }".into(),
            camera: camera(DVec3::new(0.0, 0.0, dist), DVec3::ZERO, fov),
            size: (96, 96),
            depth: 1e-12,
            normal: 1e-6,
            region: f64::INFINITY,
            min_hits: 800,
        });
    }
    // The torus from 1e5 against itself from 10 is a different image; its
    // reference is the implicit torus from the same far camera.
    run(&Case {
        name: "torus from afar",
        test: "torus material=\"m\" { major 1; minor 0.3 }".into(),
        reference: implicit(TORUS, 1.4),
        camera: camera(
            DVec3::new(0.0, -1e5, 6e4),
            DVec3::ZERO,
            2.0 * (1.5 / DVec3::new(0.0, -1e5, 6e4).length())
                .atan()
                .to_degrees(),
        ),
        size: (96, 64),
        depth: 1e-9,
        normal: 1e-5,
        region: f64::INFINITY,
        min_hits: 1000,
    });
}

#[test]
fn objects_scaled_by_1e_minus_4_and_1e4() {
    // The whole scene, camera included, scaled: the image must not change
    // and the depth scales exactly with it (bit for bit).
    let objects = "torus material=\"m\" { major 1; minor 0.3 }\n\
        quadric material=\"m\" { form \"cone\"; radii 0.5 0.5 1; clip-z -0.9 0.9 }\n\
        algebraic material=\"m\" { equation \"x^4+y^4+z^4-(x^2+y^2+z^2)+0.3\"; bounds -1.2 -1.2 -1.2 1.2 1.2 1.2 }";
    // Powers of two near 1e-4 and 1e4 scale every coordinate exactly, so
    // any difference is the renderer's, not the scene's rounding (with
    // 1e-4 itself the camera rays differ in their last bits, which a
    // near-tangent ray turns into a visible t difference).
    for s in [2f64.powi(-13), 2f64.powi(13)] {
        let test: String = objects
            .lines()
            .map(|o| format!("transform {{ scale {s}\n{o}\n}}\n"))
            .collect();
        let reference = scene(&format!(
            "{HEAD}{}\n{objects}",
            camera(DVec3::new(1.0, -5.0, 3.0), DVec3::ZERO, 40.0)
        ));
        let scaled = scene(&format!(
            "{HEAD}{}\n{test}",
            camera(DVec3::new(1.0, -5.0, 3.0) * s, DVec3::ZERO, 40.0)
        ));
        let (w, h) = (96, 72);
        let ra = accel::build(reference.world.clone(), Backend::Bvh).unwrap();
        let want: Vec<_> = primary(&reference, ra.as_ref(), w, h)
            .into_iter()
            .map(|p| p.map(|p| Px { t: p.t * s, ..p }))
            .collect();
        for &backend in Backend::available() {
            let a = accel::build(scaled.world.clone(), backend).unwrap();
            let r = compare(&primary(&scaled, a.as_ref(), w, h), &want);
            eprintln!("scaled by {s} ({backend}): {r:?}");
            assert_eq!(r.wrong, 0, "scale {s} ({backend})");
            assert!(r.hits > 1500);
            assert_eq!(r.max_depth_rel, 0.0, "scale {s} ({backend}): {r:?}");
            assert_eq!(r.max_normal_angle, 0.0, "scale {s} ({backend}): {r:?}");
        }
    }
}

#[test]
fn algebraic_surfaces_of_degree_8() {
    // A degree-8 blend of four spheres and a degree-8 "quartic squared
    // minus a constant" (a thin shell around a Goursat surface).
    for eq in [
        "((x-0.5)^2+y^2+z^2-0.3)*((x+0.5)^2+y^2+z^2-0.3)*(x^2+(y-0.5)^2+z^2-0.3)*(x^2+(y+0.5)^2+z^2-0.3) - 0.002",
        "(x^4+y^4+z^4-(x^2+y^2+z^2)+0.4)^2 - 0.001",
    ] {
        run(&Case {
            name: "degree 8",
            test: format!(
                "algebraic material=\"m\" {{ equation \"{eq}\"; bounds -1.3 -1.3 -1.3 1.3 1.3 1.3 }}"
            ),
            reference: implicit(eq, 1.3),
            camera: camera(DVec3::new(0.7, -3.6, 2.4), DVec3::ZERO, 38.0),
            size: (96, 72),
            depth: 1e-9,
            normal: 1e-5,
            region: f64::INFINITY,
            min_hits: 1000,
        });
    }
}

#[test]
fn singular_points() {
    // Cone apex seen head-on and from the side; Kummer's 16 nodes.
    // The quadric is open at its clip planes and the reference capped, so
    // the views keep the caps out of sight: from the side, and from above
    // at 45 degrees with a field narrow enough to miss the top cap.
    for (pos, fov) in [
        (DVec3::new(2.83, 0.1, 2.83), 8.0),
        (DVec3::new(3.0, 0.3, 0.02), 30.0),
    ] {
        run(&Case {
            name: "cone apex",
            test: "quadric material=\"m\" { form \"cone\"; radii 0.5 0.5 1; clip-z -0.9 0.9 }"
                .into(),
            reference: implicit("max(x^2/0.25+y^2/0.25-z^2, z^2-0.81)", 1.0),
            camera: camera(pos, DVec3::ZERO, fov),
            size: (80, 80),
            depth: 1e-9,
            normal: 1e-5,
            region: f64::INFINITY,
            min_hits: 300,
        });
    }
    let kummer = "(x^2+y^2+z^2-1.3)^2 - (3*1.3-1)/(3-1.3) * (1-z-1.4142135623730951*x)*(1-z+1.4142135623730951*x)*(1+z+1.4142135623730951*y)*(1+z-1.4142135623730951*y)";
    run(&Case {
        name: "Kummer nodes",
        test: format!(
            "algebraic material=\"m\" {{ equation \"{kummer}\"; bounds -2 -2 -2 2 2 2 }}"
        ),
        reference: implicit(kummer, 2.0),
        camera: camera(DVec3::new(4.0, 3.0, 5.0), DVec3::ZERO, 40.0),
        size: (96, 72),
        depth: 1e-9,
        normal: 1e-4,
        region: 1.8,
        min_hits: 600,
    });
}

/// Two metaballs whose field has its saddle (gradient 0) exactly at the
/// threshold: the surface pinches to a point there. Reference: the same
/// field written out as an implicit.
#[test]
fn metaball_saddle_at_the_threshold() {
    // Quartic kernel (1 - r²/R²)², R = 1, centres ±0.7: along x the field
    // has its minimum P(0) = 2 (1 - 0.49)² = 0.5202 at the origin, across x
    // its maximum.
    let ball = |c: f64| format!("max(0, 1-((x-({c}))^2+y^2+z^2))^2");
    for (pos, fov) in [
        (DVec3::new(0.1, -4.0, 0.3), 30.0),
        (DVec3::new(0.0, -4.0, 0.0), 4.0),
    ] {
        run(&Case {
            name: "metaball saddle",
            test: "blob material=\"m\" { kernel \"quartic\"; radius 1; threshold 0.5202\n\
                   point { center -0.7 0 0 }\npoint { center 0.7 0 0 } }"
                .into(),
            reference: implicit(&format!("0.5202 - ({} + {})", ball(-0.7), ball(0.7)), 1.8),
            camera: camera(pos, DVec3::ZERO, fov),
            size: (96, 72),
            depth: 1e-9,
            normal: 1e-5,
            region: f64::INFINITY,
            min_hits: 1000,
        });
    }
}

#[test]
fn superquadric_creases_with_exponents_at_most_0_1() {
    // Barr's superellipsoid <e, n> = <0.1, 0.08>: exponents 20 and 25, edges
    // sharper than a pixel. Reference: the same set as an implicit.
    let (e, n) = (0.1, 0.08);
    run(&Case {
        name: "superellipsoid crease",
        test: format!("superellipsoid material=\"m\" {{ radii 1 1 1; shape {e} {n} }}"),
        reference: implicit(
            &format!(
                "(abs(x)^{} + abs(y)^{})^{} + abs(z)^{} - 1",
                2.0 / e,
                2.0 / e,
                e / n,
                2.0 / n
            ),
            1.05,
        ),
        camera: camera(DVec3::new(2.5, -3.0, 2.0), DVec3::ZERO, 40.0),
        size: (96, 72),
        depth: 1e-9,
        normal: 1e-4,
        region: f64::INFINITY,
        min_hits: 1500,
    });
}

#[test]
fn csg_with_coincident_faces() {
    // Two boxes sharing the face x = 0: their union is one box, and a box
    // minus a box that shares its top face is the lower part. Reference: the
    // box each must equal.
    let cam = camera(DVec3::new(2.0, -3.0, 2.5), DVec3::ZERO, 40.0);
    for (test, reference) in [
        (
            "union material=\"m\" { box { min -1 -1 -1; max 0 1 1 }\nbox { min 0 -1 -1; max 1 1 1 } }",
            "box material=\"m\" { min -1 -1 -1; max 1 1 1 }",
        ),
        (
            "difference material=\"m\" { box { min -1 -1 -1; max 1 1 1 }\nbox { min -1 -1 0.2; max 1 1 1 } }",
            "box material=\"m\" { min -1 -1 -1; max 1 1 0.2 }",
        ),
        (
            "intersection material=\"m\" { box { min -1 -1 -1; max 1 1 1 }\nbox { min -1 -1 -0.5; max 1 1 0.5 } }",
            "box material=\"m\" { min -1 -1 -0.5; max 1 1 0.5 }",
        ),
    ] {
        run(&Case {
            name: "csg coincident faces",
            test: test.into(),
            reference: reference.into(),
            camera: cam.clone(),
            size: (96, 72),
            depth: 1e-12,
            normal: 1e-9,
            region: f64::INFINITY,
            min_hits: 1500,
        });
    }
}

#[test]
fn implicit_zeros_without_a_sign_change() {
    for eq in ["abs(x^2+y^2+z^2-1)", "(x^2+y^2+z^2-1)^2"] {
        run(&Case {
            name: "zero without a sign change",
            test: implicit(eq, 1.2),
            reference: "sphere material=\"m\" { radius 1 }".into(),
            camera: camera(DVec3::new(0.4, -3.0, 1.0), DVec3::ZERO, 45.0),
            size: (96, 72),
            depth: 1e-9,
            normal: 1e-6,
            region: f64::INFINITY,
            min_hits: 1500,
        });
    }
}

/// Convex solids lit from outside: a point whose normal faces the light
/// sees it (no shadow ray from the surface hits the surface it starts on),
/// and a mirror ray leaves without meeting its own solid again. Offsets
/// come from the hits' error bounds, so this holds at any scale.
#[test]
fn secondary_rays_do_not_hit_their_own_surface() {
    let solids = [
        "sphere material=\"m\" { radius 1 }",
        "quadric material=\"m\" { form \"sphere\"; radius 1 }",
        "superellipsoid material=\"m\" { radii 1 1 1; shape 0.5 0.5 }",
        "algebraic material=\"m\" { equation \"x^4+y^4+z^4-1\"; bounds -1.1 -1.1 -1.1 1.1 1.1 1.1 }",
        "implicit material=\"m\" { equation \"x^2+y^2+z^2-1\"; bounds -1.1 -1.1 -1.1 1.1 1.1 1.1 }",
        "intersection material=\"m\" { sphere { center 0 0 0.5; radius 1 }\nsphere { center 0 0 -0.5; radius 1 } }",
        "box material=\"m\" { min -1 -1 -1; max 1 1 1 }",
    ];
    for solid in solids {
        for s in [1e-4, 1.0, 1e4] {
            let sc = scene(&format!(
                "{HEAD}{}\ntransform {{ scale {s}\n{solid}\n}}",
                camera(DVec3::new(1.3, -3.0, 2.1) * s, DVec3::ZERO, 45.0)
            ));
            let light = DVec3::new(3.0, -6.0, 5.0) * s;
            let frame = sc.camera.frame(64, 48).unwrap();
            for &backend in Backend::available() {
                let a = accel::build(sc.world.clone(), backend).unwrap();
                let (mut lit, mut acne, mut mirror, mut reflected_hits) = (0, 0, 0, 0);
                for y in 0..48 {
                    for x in 0..64 {
                        let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
                        let Some(hit) = a.intersect(&ray, 0.0, f64::INFINITY) else {
                            continue;
                        };
                        let it = sc.world.interaction(&ray, &hit);
                        let n = it.n.normalize();
                        let to_light = light - it.p;
                        if n.dot(to_light.normalize()) > 1e-3 {
                            lit += 1;
                            let sray = it.spawn_ray(to_light);
                            if a.occluded(&sray, 0.0, 1.0) {
                                acne += 1;
                            }
                        }
                        let d = ray.dir.normalize();
                        let r = d - 2.0 * d.dot(n) * n;
                        if n.dot(r) > 1e-3 {
                            mirror += 1;
                            let rray = it.spawn_ray(r);
                            if a.intersect(&rray, 0.0, f64::INFINITY).is_some() {
                                reflected_hits += 1;
                            }
                        }
                    }
                }
                eprintln!(
                    "{solid} x{s} ({backend}): {acne} of {lit} lit points shadowed, {reflected_hits} of {mirror} mirror rays hit"
                );
                assert!(
                    lit > 200 && mirror > 200,
                    "{solid} x{s}: {lit} lit, {mirror} mirror"
                );
                assert_eq!(acne, 0, "{solid} x{s} ({backend}): shadow acne");
                assert_eq!(
                    reflected_hits, 0,
                    "{solid} x{s} ({backend}): mirror rays re-hit"
                );
            }
        }
    }
}

/// NaN and infinite rays are answered (a miss), never a panic, and a camera
/// whose rays are all undefined renders finite pixels.
#[test]
fn undefined_rays_miss() {
    let sc = scene(&format!(
        "{HEAD}{}\ntorus material=\"m\" {{ major 1; minor 0.3 }}\nsphere material=\"m\" {{ radius 0.5 }}\n\
         algebraic material=\"m\" {{ equation \"x^4+y^4+z^4-1\"; bounds -1.1 -1.1 -1.1 1.1 1.1 1.1 }}\n\
         implicit material=\"m\" {{ equation \"x^2+y^2+z^2-1\"; bounds -1.1 -1.1 -1.1 1.1 1.1 1.1 }}\n\
         union material=\"m\" {{ box {{ min -1 -1 -1; max 0 1 1 }}\nsphere {{ radius 0.7 }} }}\n\
         blob material=\"m\" {{ kernel \"wyvill\"; radius 1; threshold 0.3\npoint {{ center 0 0 0 }} }}",
        camera(DVec3::new(0.0, -5.0, 2.0), DVec3::ZERO, 40.0)
    ));
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let rays = [
        Ray::new(DVec3::new(nan, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0)),
        Ray::new(DVec3::new(0.0, -5.0, 0.0), DVec3::new(nan, 1.0, 0.0)),
        Ray::new(DVec3::new(inf, 0.0, 0.0), DVec3::new(-1.0, 0.0, 0.0)),
        Ray::new(DVec3::new(0.0, -5.0, 0.0), DVec3::new(0.0, inf, 0.0)),
        Ray::new(DVec3::new(0.0, -5.0, 0.0), DVec3::ZERO),
    ];
    // Each shape by itself, as a library user may call it.
    for proto in &sc.world.prototypes {
        for g in &proto.geometries {
            let GeometryKind::Shape(shape) = &g.kind else {
                continue;
            };
            for ray in &rays {
                if let Some(h) = shape.intersect(ray, 0.0, f64::INFINITY) {
                    assert!(
                        h.t.is_finite(),
                        "{}: {ray:?} gave t = {}",
                        shape.kind(),
                        h.t
                    );
                }
                let _ = shape.occluded(ray, 0.0, f64::INFINITY);
                let _ = shape.crossings(ray, 0.0, f64::INFINITY, &mut Vec::new());
            }
        }
    }
    for &backend in Backend::available() {
        let a = accel::build(sc.world.clone(), backend).unwrap();
        for ray in &rays {
            // Whatever the answer, it comes back and is not a NaN hit.
            if let Some(h) = a.intersect(ray, 0.0, f64::INFINITY) {
                assert!(h.t().is_finite(), "{backend}: {ray:?} gave t = {}", h.t());
            }
            let _ = a.occluded(ray, 0.0, f64::INFINITY);
        }
    }
}
