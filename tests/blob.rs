//! Blobs: no holes against a dense point-membership reference, the field at
//! hit points equals the threshold within the hit's own error bound, the
//! exact (polynomial) and robust (Lipschitz) paths agree, crossings
//! alternate and agree with `contains`, BlobTree blends, and animation
//! frames are deterministic.

mod common;

use std::path::Path;
use std::sync::Arc;

use rootray::blob::tree::{BlendOp, NodeDesc, Operand};
use rootray::blob::{Blob, Component, Kernel, March, Skeleton};
use rootray::math::{DMat3, DVec3, Ray};
use rootray::shapes::Shape;

fn pt(x: f64, y: f64, z: f64) -> Skeleton {
    Skeleton::Point(DVec3::new(x, y, z))
}

fn pair(kernel: Kernel, tau: f64) -> Blob {
    let comps = [pt(-0.55, 0.0, 0.0), pt(0.55, 0.1, 0.0)].map(|s| Component::new(s, kernel, 1.0));
    Blob::from_tree(NodeDesc::sum(comps), tau).unwrap()
}

/// The test blobs: every kernel, every skeleton, a carving weight, a tree.
fn blobs() -> Vec<(&'static str, Blob)> {
    let mut v = vec![
        (
            "inverse-square",
            pair(Kernel::InverseSquare { radius: 2.0 }, 4.0),
        ),
        (
            "gaussian",
            pair(
                Kernel::Gaussian {
                    b: 2.5,
                    cutoff: 0.01,
                },
                0.45,
            ),
        ),
        ("wyvill", pair(Kernel::Wyvill { radius: 1.3 }, 0.42)),
        (
            "soft-object",
            pair(Kernel::SoftObject { radius: 1.3 }, 0.42),
        ),
        (
            "rational",
            pair(
                Kernel::Rational {
                    radius: 1.3,
                    d: 200.0,
                },
                0.02,
            ),
        ),
        ("quartic", pair(Kernel::Quartic { radius: 1.3 }, 0.42)),
    ];
    let k = Kernel::SoftObject { radius: 0.7 };
    let skel = vec![
        Component::new(
            Skeleton::Segment(DVec3::new(-1.0, -0.5, 0.0), DVec3::new(1.0, 0.4, 0.2)),
            k,
            1.0,
        ),
        Component::new(
            Skeleton::Polygon(vec![
                DVec3::new(-1.0, 0.8, -0.5),
                DVec3::new(1.0, 0.8, -0.5),
                DVec3::new(0.0, 1.4, 0.6),
            ]),
            Kernel::Wyvill { radius: 0.6 },
            1.0,
        ),
        Component::new(
            Skeleton::Ellipsoid {
                center: DVec3::new(0.2, -0.9, 0.3),
                axes: DMat3::from_axis_angle(DVec3::new(0.3, 1.0, 0.2).normalize(), 0.8),
                radii: DVec3::new(1.0, 0.4, 0.5),
            },
            Kernel::Gaussian {
                b: 1.0,
                cutoff: 0.01,
            },
            1.0,
        ),
        Component::new(
            pt(0.0, 0.0, 0.0),
            Kernel::Rational {
                radius: 0.9,
                d: 30.0,
            },
            -0.5,
        ),
    ];
    v.push((
        "skeletons",
        Blob::from_tree(NodeDesc::sum(skel), 0.3).unwrap(),
    ));
    let ring: Vec<Component> = (0..8)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 8.0;
            Component::new(
                pt(a.cos(), 0.0, a.sin()),
                Kernel::SoftObject { radius: 1.1 },
                1.0,
            )
        })
        .chain([Component::new(
            pt(0.0, 0.0, 0.0),
            Kernel::SoftObject { radius: 1.2 },
            -1.5,
        )])
        .collect();
    v.push(("hole", Blob::from_tree(NodeDesc::sum(ring), 0.35).unwrap()));
    v.push(("tree", tree()));
    v
}

fn tree() -> Blob {
    let k = Kernel::SoftObject { radius: 1.0 };
    let c = |x: f64, y: f64, r: f64| {
        Operand::Component(Component::new(
            pt(x, y, 0.0),
            Kernel::SoftObject { radius: r },
            1.0,
        ))
    };
    let sum = |ops: Vec<Operand>| {
        Operand::Node(NodeDesc {
            op: BlendOp::Sum,
            weight: 1.0,
            operands: ops,
        })
    };
    let node = |op, ops| {
        Operand::Node(NodeDesc {
            op,
            weight: 1.0,
            operands: ops,
        })
    };
    let root = NodeDesc {
        op: BlendOp::Sum,
        weight: 1.0,
        operands: vec![
            node(
                BlendOp::Max,
                vec![
                    sum(vec![c(-1.6, 0.0, 1.0), c(-1.0, 0.0, 1.0)]),
                    sum(vec![c(-1.3, 0.5, 1.0)]),
                ],
            ),
            node(
                BlendOp::Min,
                vec![
                    sum(vec![Operand::Component(Component::new(
                        Skeleton::Segment(DVec3::new(-0.5, 0.0, 0.0), DVec3::new(0.9, 0.0, 0.0)),
                        k,
                        1.0,
                    ))]),
                    sum(vec![c(0.2, 0.0, 1.6)]),
                ],
            ),
            node(
                BlendOp::Difference,
                vec![
                    sum(vec![c(1.6, 0.0, 1.2), c(2.1, 0.0, 1.2)]),
                    sum(vec![c(2.0, 0.4, 0.8)]),
                ],
            ),
        ],
    };
    Blob::from_tree(root, 0.4).unwrap()
}

/// Rays from a camera on +z toward the blob's box, `n x m` of them.
fn rays(b: &Blob, n: usize, m: usize) -> Vec<Ray> {
    let bb = b.bounds();
    let c = bb.center();
    let ext = bb.diagonal().max_element();
    let eye = c + DVec3::new(0.3, 0.8, 2.5) * ext;
    let mut out = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let u = (i as f64 + 0.5) / n as f64 - 0.5;
            let v = (j as f64 + 0.5) / m as f64 - 0.5;
            let target = c + DVec3::new(u * bb.diagonal().x * 1.1, v * bb.diagonal().y * 1.1, 0.0);
            out.push(Ray::new(eye, target - eye));
        }
    }
    out
}

/// First t where `contains` holds, sampling `steps` points over the box.
fn reference_hit(b: &Blob, ray: &Ray, steps: usize) -> Option<(f64, f64)> {
    let (lo, hi) = b.bounds().ray_range(ray, 0.0, f64::INFINITY)?;
    let dt = (hi - lo) / steps as f64;
    (0..=steps)
        .map(|k| lo + k as f64 * dt)
        .find(|&t| b.contains(ray.at(t)) == Some(true))
        .map(|t| (t, dt))
}

#[test]
fn no_holes_against_a_dense_membership_reference() {
    for (name, b) in blobs() {
        let (mut hits, mut holes, mut extra) = (0, 0, 0);
        for ray in rays(&b, 96, 72) {
            let got = b.intersect(&ray, 0.0, f64::INFINITY);
            let want = reference_hit(&b, &ray, 3000);
            match (got, want) {
                (Some(h), Some((t, dt))) => {
                    hits += 1;
                    // The reference's first inside sample is after the surface.
                    assert!(
                        h.t <= t + 1e-9 && h.t >= t - dt - 1e-9 || h.t < t,
                        "{name}: t {} vs reference {t} (step {dt})",
                        h.t
                    );
                }
                (None, Some(_)) => holes += 1,
                (Some(_), None) => extra += 1,
                (None, None) => {}
            }
        }
        eprintln!("{name}: {hits} hits, {holes} holes, {extra} extra (reference missed thin grazing parts)");
        assert!(hits > 200, "{name}: only {hits} hits");
        // A hole is a ray the reference finds inside the solid that the
        // solver misses; none are allowed.
        assert_eq!(holes, 0, "{name}: {holes} holes");
        assert!(
            extra * 200 <= hits,
            "{name}: {extra} hits the reference does not see"
        );
    }
}

#[test]
fn field_at_hits_equals_the_threshold_within_the_error_bound() {
    for (name, b) in blobs() {
        let tau = b.threshold();
        let mut worst: f64 = 0.0;
        for ray in rays(&b, 64, 48) {
            let Some(h) = b.intersect(&ray, 0.0, f64::INFINITY) else {
                continue;
            };
            let f = b.field(ray.at(h.t));
            // |P - τ| <= |∇P| * (error of the point) + rounding of the sum.
            let bound = f.grad.length() * h.error + 64.0 * f64::EPSILON * (f.mag + tau);
            let dev = (f.v - tau).abs();
            assert!(
                dev <= bound,
                "{name}: |P - τ| = {dev:e} > {bound:e} at t = {}",
                h.t
            );
            worst = worst.max(dev / tau);
            // The normal is the outward gradient direction.
            assert!(
                h.normal.dot(ray.dir) < 0.0 || h.normal.length() == 0.0,
                "{name}: inward normal"
            );
        }
        eprintln!("{name}: worst |P - τ| / τ = {worst:e}");
    }
}

#[test]
fn crossings_alternate_and_agree_with_contains() {
    for (name, b) in blobs() {
        for ray in rays(&b, 40, 30) {
            let mut cs = Vec::new();
            b.crossings(&ray, 0.0, f64::INFINITY, &mut cs).unwrap();
            for (k, c) in cs.iter().enumerate() {
                assert_eq!(c.entering, k % 2 == 0, "{name}: crossings do not alternate");
            }
            assert!(cs.len() % 2 == 0, "{name}: odd crossing count {}", cs.len());
            for w in cs.windows(2) {
                let mid = 0.5 * (w[0].hit.t + w[1].hit.t);
                if w[1].hit.t - w[0].hit.t > 1e-6 {
                    assert_eq!(
                        b.contains(ray.at(mid)),
                        Some(w[0].entering),
                        "{name}: state between crossings"
                    );
                }
            }
        }
    }
}

/// Shadow segments: `occluded` answers exactly `intersect(..).is_some()`
/// on every test blob, both solvers, for rays from outside aimed at and
/// past the blob, rays leaving hit points (shadow rays proper), and
/// segments ending just before, at and just after a hit.
#[test]
fn occluded_answers_exactly_whether_intersect_hits() {
    let mut rng = rootray::bench::suites::Rng::new(29);
    for march in [March::Auto, March::Robust] {
        for (name, b) in blobs() {
            let (b, solver) = (b.with_march(march), format!("{march:?}"));
            let bb = b.bounds();
            let (c, ext) = (bb.center(), bb.diagonal().max_element());
            let check = |ray: &Ray, t_min: f64, t_max: f64| {
                let hit = b.intersect(ray, t_min, t_max).is_some();
                assert_eq!(
                    b.occluded(ray, t_min, t_max),
                    hit,
                    "{name} ({solver}): {ray:?} on [{t_min}, {t_max}]"
                );
                hit
            };
            let (mut hits, mut misses) = (0, 0);
            for _ in 0..600 {
                let origin = c + rng.in_cube(1.5 * ext);
                let target = c + rng.in_cube(0.25 * ext);
                let ray = Ray::new(origin, (target - origin) * rng.range(0.2, 3.0));
                check(&ray, 0.0, rng.range(0.0, 2.0));
                if check(&ray, 0.0, f64::INFINITY) {
                    hits += 1;
                } else {
                    misses += 1;
                }
                let Some(h) = b.intersect(&ray, 0.0, f64::INFINITY) else {
                    continue;
                };
                // Ending around the first hit.
                for t_max in [
                    h.t.next_down(),
                    h.t,
                    h.t.next_up(),
                    0.999 * h.t,
                    1.001 * h.t,
                ] {
                    check(&ray, 0.0, t_max);
                }
                // Leaving the hit point, as a shadow ray does, to the
                // segment's end or beyond.
                let p = ray.at(h.t);
                let to = c + rng.in_cube(1.5 * ext);
                let shadow = Ray::new(p, to - p);
                let eps = h.error / shadow.dir.length() + 1e-9;
                for t_max in [1.0, f64::INFINITY, rng.range(eps, 1.0)] {
                    check(&shadow, eps, t_max);
                }
                // From inside, just past the hit.
                check(&ray, h.t + 1e-3 * ext / ray.dir.length(), f64::INFINITY);
            }
            assert!(
                hits > 50 && misses > 50,
                "{name} ({solver}): {hits} hits, {misses} misses"
            );
        }
    }
}

#[test]
fn exact_and_robust_paths_agree() {
    // The same soft-object blob as a plain sum (polynomial per span) and
    // under a one-operand max node (which sends it to the Lipschitz path).
    let comps: Vec<Component> = (0..12)
        .map(|i| {
            Component::new(
                pt(
                    (i as f64 * 0.37).sin() * 1.2,
                    (i as f64 * 0.61).cos(),
                    (i as f64 * 0.23).sin() * 0.8,
                ),
                Kernel::SoftObject { radius: 0.9 },
                1.0,
            )
        })
        .collect();
    let exact = Blob::from_tree(NodeDesc::sum(comps.clone()), 0.3).unwrap();
    let robust = Blob::from_tree(
        NodeDesc {
            op: BlendOp::Max,
            weight: 1.0,
            operands: vec![Operand::Node(NodeDesc::sum(comps))],
        },
        0.3,
    )
    .unwrap();
    let (mut n, mut worst) = (0, 0.0f64);
    for ray in rays(&exact, 64, 48) {
        let a = exact.intersect(&ray, 0.0, f64::INFINITY);
        let b = robust.intersect(&ray, 0.0, f64::INFINITY);
        match (a, b) {
            (Some(a), Some(b)) => {
                n += 1;
                worst = worst.max((a.t - b.t).abs() / a.t);
            }
            (None, None) => {}
            (a, b) => panic!("exact {a:?} vs robust {b:?}"),
        }
    }
    eprintln!("{n} hits, worst relative t difference {worst:e}");
    assert!(n > 500 && worst < 1e-9);
}

#[test]
fn blob_tree_blends_follow_their_definitions() {
    let b = tree();
    // Union (max): inside either group; intersection (min): inside both;
    // difference: inside the first, outside the second.
    assert_eq!(b.contains(DVec3::new(-1.3, 0.0, 0.0)), Some(true));
    assert_eq!(b.contains(DVec3::new(0.2, 0.0, 0.0)), Some(true));
    assert_eq!(b.contains(DVec3::new(0.2, 0.0, 1.2)), Some(false));
    assert_eq!(b.contains(DVec3::new(1.6, 0.0, 0.0)), Some(true));
    assert_eq!(b.contains(DVec3::new(2.0, 0.4, 0.0)), Some(false));
    assert_eq!(b.contains(DVec3::new(0.0, 5.0, 0.0)), Some(false));
}

#[test]
fn a_blob_is_a_csg_operand() {
    let text = r#"
        difference {
            blob { kernel "soft-object"; radius 1; threshold 0.3
                point { center -0.4 0 0 }
                point { center 0.4 0 0 } }
            box { min -2 -2 0; max 2 2 2 }
        }
    "#;
    let scene = rootray::scene::format::load_str(text, Path::new("csg-blob.kdl"))
        .unwrap_or_else(|e| panic!("{e}"));
    let accel = rootray::accel::build(scene.world.clone(), rootray::accel::Backend::Bvh).unwrap();
    // From +z the cut face at z = 0 is hit; from -z the blob's back.
    let h = accel
        .intersect(
            &Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, -1.0)),
            0.0,
            f64::INFINITY,
        )
        .unwrap();
    assert!((h.t() - 5.0).abs() < 1e-9, "{}", h.t());
    let h = accel
        .intersect(
            &Ray::new(DVec3::new(0.0, 0.0, -5.0), DVec3::Z),
            0.0,
            f64::INFINITY,
        )
        .unwrap();
    assert!(h.t() > 4.0 && h.t() < 5.0);
}

#[test]
fn scene_keys_are_checked() {
    let bad = [
        (r#"blob { kernel "nope"; point { } }"#, "unknown kernel"),
        (r#"blob { scale 1 2 3; point { } }"#, "similarities"),
        (r#"blob { threshold 0; point { } }"#, "threshold"),
        (
            r#"blob { point { center { key 1 0 0 0; key 0.5 1 1 1 } } }"#,
            "increase",
        ),
        (r#"blob { triangle { vertices 0 0 0 1 0 0 } }"#, "vertices"),
        (
            r#"blob { polygon { vertices 0 0 0 2 0 0 2 2 0 1 0.5 0 } }"#,
            "convex",
        ),
        (r#"blob { threshold 0.5 }"#, "at least"),
    ];
    for (text, want) in bad {
        let e = rootray::scene::format::load_str(text, Path::new("bad.kdl"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(want) && e.contains("bad.kdl:1:"), "{text}: {e}");
    }
}

fn anim_frame(n: u32, threads: usize, w: u32, h: u32) -> Vec<u8> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/blob-anim.kdl");
    let fps = rootray::scene::load(&path).unwrap().options.fps;
    let scene = rootray::scene::format::load_at(&path, n as f64 / fps).unwrap();
    let accel = rootray::accel::build(scene.world.clone(), rootray::accel::Backend::Bvh).unwrap();
    let req = rootray::render::RenderRequest {
        width: w,
        height: h,
        spp: 1,
        aov: rootray::render::aov::Aov::Color,
        threads,
    };
    let (film, _) = rootray::render::render(&scene, accel.as_ref(), &req).unwrap();
    film.to_rgb8()
}

#[test]
fn animation_frames_are_deterministic() {
    let a = anim_frame(10, 1, 160, 120);
    assert_eq!(a, anim_frame(10, 1, 160, 120), "same frame twice");
    assert_eq!(a, anim_frame(10, 2, 160, 120), "1 vs 2 threads");
    assert_ne!(
        a,
        anim_frame(30, 1, 160, 120),
        "frames 10 and 30 should differ"
    );
    // Keyframes are sampled: at t = 1 s (frame 24) the two balls have fused.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/blob-anim.kdl");
    let s = rootray::scene::format::load_at(&path, 1.0).unwrap();
    let g = &s.world.prototypes[0].geometries[0];
    let rootray::world::GeometryKind::Shape(shape) = &g.kind else {
        panic!()
    };
    assert_eq!(shape.contains(DVec3::ZERO), Some(true));
    let s0 = rootray::scene::format::load_at(&path, 0.0).unwrap();
    let rootray::world::GeometryKind::Shape(shape0) = &s0.world.prototypes[0].geometries[0].kind
    else {
        panic!()
    };
    assert_eq!(shape0.contains(DVec3::ZERO), Some(false));
}

#[cfg(feature = "cli")]
#[test]
fn render_frames_writes_numbered_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("anim.png");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/blob-anim.kdl");
    let run = |frames: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_rootray"))
            .args([
                "render",
                scene.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
            ])
            .args([
                "--frames",
                frames,
                "--width",
                "40",
                "--height",
                "30",
                "--quiet",
                "--backend",
                "bvh",
            ])
            .status()
            .unwrap()
    };
    assert!(run("3..4").success());
    let a = std::fs::read(dir.path().join("anim_0003.png")).unwrap();
    let b = std::fs::read(dir.path().join("anim_0004.png")).unwrap();
    assert_ne!(a, b);
    assert!(run("3..3").success());
    assert_eq!(
        a,
        std::fs::read(dir.path().join("anim_0003.png")).unwrap(),
        "frame 3 re-rendered identically"
    );
    assert_eq!(run("4..3").code(), Some(2));
    assert_eq!(run("x").code(), Some(2));
}

fn scene_shape(text: &str) -> (rootray::scene::Scene, Arc<dyn Shape>) {
    let scene = rootray::scene::format::load_str(text, Path::new("in-test.kdl"))
        .unwrap_or_else(|e| panic!("{e}"));
    let rootray::world::GeometryKind::Shape(s) = &scene.world.prototypes[0].geometries[0].kind
    else {
        panic!("not a shape")
    };
    let s = s.clone();
    (scene, s)
}

const TORUS: &str = "(sqrt(x^2+z^2) - R)^2 + y^2 - r^2";

#[test]
fn an_implicit_leaf_alone_is_the_implicit_primitive() {
    // P = τ - F in the box: the same solid as `implicit` (F < 0 in the box),
    // including the flat caps where the box cuts the inside (here at x = 1.2).
    let (_, leaf) = scene_shape(&format!(
        "blob threshold=0.3 {{ rotate-x 20; implicit {{ equation \"{TORUS}\"; params R=1 r=0.35; bounds -1.5 -0.5 -1.5 1.2 0.5 1.5 }} }}"
    ));
    let (_, plain) = scene_shape(&format!(
        "implicit {{ equation \"{TORUS}\"; params R=1 r=0.35; bounds -1.5 -0.5 -1.5 1.2 0.5 1.5 }}"
    ));
    let rot = DMat3::from_rotation_x(20f64.to_radians());
    let (mut n, mut worst, mut caps) = (0, 0.0f64, 0);
    for j in 0..60 {
        for i in 0..80 {
            let target = DVec3::new(i as f64 / 40.0 - 1.0, j as f64 / 30.0 - 1.0, 0.0) * 1.6;
            let eye = DVec3::new(3.5, 1.5, 3.0);
            let ray = Ray::new(eye, target - eye);
            // The primitive in the leaf's local frame.
            let local = Ray::new(rot.transpose() * ray.origin, rot.transpose() * ray.dir);
            let a = leaf.intersect(&ray, 0.0, f64::INFINITY);
            let b = plain.intersect(&local, 0.0, f64::INFINITY);
            match (a, b) {
                (Some(a), Some(b)) => {
                    n += 1;
                    worst = worst.max((a.t - b.t).abs());
                    let nb = rot * b.normal.normalize();
                    assert!(
                        (a.normal.normalize() - nb).length() < 1e-6,
                        "normal {:?} vs {nb:?}",
                        a.normal
                    );
                    caps += (b.normal.normalize().x - 1.0).abs().lt(&1e-12) as u32;
                }
                (None, None) => {}
                (a, b) => panic!("leaf {a:?} vs implicit {b:?} for {ray:?}"),
            }
        }
    }
    eprintln!("{n} hits ({caps} on the cap), worst |dt| {worst:e}");
    assert!(n > 800 && caps > 20 && worst < 1e-9);
}

#[test]
fn implicit_leaves_blend_by_their_definitions() {
    let (_, s) = scene_shape(
        "blob threshold=0.4 { kernel \"soft-object\"; radius 1
            difference {
                max {
                    sum { point { center 0 0 0 } }
                    implicit { equation \"x^2 + y^2 + (z - 1.2)^2 - 0.25\"; bounds -1 -1 0 1 1 2 }
                }
                implicit { equation \"0.3 - x\"; bounds 0 -3 -3 3 3 3 }
            }
        }",
    );
    let ball = |p: DVec3| {
        let q = p.length_squared();
        // The soft-object kernel of radius 1.
        q < 1.0 && 1.0 - 22.0 / 9.0 * q + 17.0 / 9.0 * q * q - 4.0 / 9.0 * q * q * q > 0.4
    };
    let sphere = |p: DVec3| {
        p.z >= 0.0
            && p.z <= 2.0
            && p.x.abs() <= 1.0
            && p.y.abs() <= 1.0
            && p.x * p.x + p.y * p.y + (p.z - 1.2).powi(2) < 0.25
    };
    // `difference` keeps P1 > τ where 2τ - (τ - F) > τ, i.e. F > 0: x < 0.3
    // (and everything outside that leaf's box, x < 0).
    let cut = |p: DVec3| (0.0..=3.0).contains(&p.x) && p.x > 0.3;
    let mut inside = 0;
    for i in 0..40 {
        for j in 0..40 {
            for k in 0..40 {
                let p = DVec3::new(i as f64, j as f64, k as f64) / 40.0 * 3.2 - DVec3::splat(1.6)
                    + DVec3::new(0.0113, 0.0071, 0.0093);
                let want = (ball(p) || sphere(p)) && !cut(p);
                assert_eq!(s.contains(p), Some(want), "{p:?}");
                inside += want as u32;
            }
        }
    }
    assert!(inside > 300, "{inside}");
    // Crossings alternate and agree with contains for rays through both.
    for j in 0..30 {
        let ray = Ray::new(
            DVec3::new(-2.0, j as f64 / 15.0 - 1.0, 0.6),
            DVec3::new(1.0, 0.05, 0.11),
        );
        let mut cr = Vec::new();
        s.crossings(&ray, 0.0, 10.0, &mut cr).unwrap();
        for (k, c) in cr.iter().enumerate() {
            assert_eq!(c.entering, k % 2 == 0);
            let before = s.contains(ray.at(c.hit.t - 1e-6)).unwrap();
            let after = s.contains(ray.at(c.hit.t + 1e-6)).unwrap();
            assert!(!before && after == c.entering || before && !c.entering);
        }
    }
}

#[test]
fn node_and_leaf_materials_apply_where_their_field_dominates() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/blobtree-implicit.kdl");
    let scene = rootray::scene::load(&path).unwrap();
    let g = &scene.world.prototypes[0].geometries[0];
    let rootray::world::GeometryKind::Shape(s) = &g.kind else {
        panic!()
    };
    assert_eq!(s.part_count(), 2);
    let gold = scene
        .materials
        .iter()
        .position(|m| m.color.x > m.color.z + 0.1);
    assert!(gold.is_some());
    let down = DVec3::new(0.0, -1.0, 0.0);
    // Straight down onto the torus (R = 1.5): the torus leaf dominates.
    let h = s
        .intersect(&Ray::new(DVec3::new(1.5, 3.0, 0.1), down), 0.0, 10.0)
        .unwrap();
    assert_eq!(h.part, 1);
    assert_eq!(s.part_material(h.part).map(|m| m as usize), gold);
    // Onto the soft group's cut face (the plane-like leaf decides the
    // `min`): the blob's own material.
    let h = s
        .intersect(&Ray::new(DVec3::new(0.1, 3.0, 0.1), down), 0.0, 10.0)
        .unwrap();
    assert_eq!(h.part, 0);
    assert_ne!(s.part_material(h.part).map(|m| m as usize), gold);
}

/// The hit AOV (1 where a primary ray hits) of `shape` alone, framed from
/// +z, at `w x h`.
fn hit_mask(shape: Arc<dyn Shape>, w: u32, h: u32) -> Vec<bool> {
    use rootray::world::{Geometry, GeometryKind, Instance, Prototype, World};
    let b = shape.bounds();
    let c = b.center();
    let ext = b.diagonal().length();
    let world = World {
        prototypes: vec![Prototype {
            name: "blob".into(),
            geometries: vec![Geometry {
                kind: GeometryKind::Shape(shape),
                material: 0,
            }],
        }],
        instances: vec![Instance {
            prototype: 0,
            transform: rootray::math::Transform::IDENTITY,
            material: None,
        }]
        .into(),
    };
    let mut scene = common::scene_of(world);
    scene.camera = rootray::scene::camera::Camera {
        position: c + DVec3::new(0.15, 0.35, 0.95) * ext,
        look_at: c,
        ..rootray::scene::camera::Camera::default()
    };
    hit_mask_of(&scene, w, h)
}

fn hit_mask_of(scene: &rootray::scene::Scene, w: u32, h: u32) -> Vec<bool> {
    let accel = rootray::accel::build(scene.world.clone(), rootray::accel::Backend::Bvh).unwrap();
    let req = rootray::render::RenderRequest {
        width: w,
        height: h,
        spp: 1,
        aov: rootray::render::aov::Aov::Hit,
        threads: 0,
    };
    let (film, _) = rootray::render::render(scene, accel.as_ref(), &req).unwrap();
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| film.get(x, y).x > 0.5)
        .collect()
}

fn differing(a: &[bool], b: &[bool]) -> usize {
    a.iter().zip(b).filter(|(a, b)| a != b).count()
}

type MakeBlob = Box<dyn Fn() -> Blob>;

#[test]
fn rendered_hit_masks_have_no_holes_against_robust_and_dense_references() {
    let (w, h) = (120, 90);
    let cases: Vec<(&str, MakeBlob)> = vec![
        (
            "soft-object",
            Box::new(|| pair(Kernel::SoftObject { radius: 1.3 }, 0.42)),
        ),
        (
            "rational",
            Box::new(|| {
                pair(
                    Kernel::Rational {
                        radius: 1.3,
                        d: 200.0,
                    },
                    0.02,
                )
            }),
        ),
        ("tree", Box::new(tree)),
    ];
    for (name, make) in &cases {
        let auto = hit_mask(Arc::new(make()), w, h);
        let robust = hit_mask(Arc::new(make().with_march(March::Robust)), w, h);
        let dense = hit_mask(Arc::new(make().with_march(March::Sample(2000))), w, h);
        let coarse = hit_mask(Arc::new(make().with_march(March::Sample(8))), w, h);
        let hits = auto.iter().filter(|&&x| x).count();
        let (dr, dd, dc) = (
            differing(&auto, &robust),
            differing(&auto, &dense),
            differing(&auto, &coarse),
        );
        eprintln!("{name}: {hits} hit pixels; differ from robust {dr}, dense 2000-step {dd}, coarse 8-step {dc}");
        assert!(hits > 1000, "{name}: {hits}");
        assert_eq!(dr, 0, "{name}: default vs robust");
        assert!(dd <= 2, "{name}: default vs dense reference: {dd}");
        // The test can fail: a coarse fixed-step marcher loses pixels.
        assert!(dc > 20, "{name}: coarse marcher differs by only {dc}");
    }
    // Shipped scenes with implicit leaves and trees: default vs `march
    // "robust"` through the scene loader, whole scenes.
    for file in ["blobtree-implicit.kdl", "blobtree.kdl", "blob-hole.kdl"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        let robust_text = text.replace("\nblob ", "\nblob march=\"robust\" ");
        assert_ne!(text, robust_text);
        let a = rootray::scene::format::load_str(&text, &path).unwrap();
        let b = rootray::scene::format::load_str(&robust_text, &path).unwrap();
        let (ma, mb) = (hit_mask_of(&a, 160, 120), hit_mask_of(&b, 160, 120));
        let d = differing(&ma, &mb);
        eprintln!(
            "{file}: {} hit pixels, {d} differ from robust",
            ma.iter().filter(|&&x| x).count()
        );
        assert_eq!(d, 0, "{file}");
    }
}
