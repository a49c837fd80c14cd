//! Superquadrics and ratioquadrics: hit masks against a much finer reference
//! (no holes, no speckles, no stray pixels at cusps and creases), points on
//! the surface, caps of the clipped super-hyperboloid, the ratio-ellipsoid's
//! polynomial path against the generic tape.

mod polysurf;

use std::collections::HashMap;

use polysurf::barr_shapes;
use rootray::implicit::superellipsoid::Superellipsoid;
use rootray::implicit::superquadric::{self, Supertoroid};
use rootray::implicit::{compile, ImplicitSurface};
use rootray::math::{DVec3, Ray};
use rootray::shapes::ratioquadric::RatioEllipsoid;
use rootray::shapes::Shape;

const N: usize = 64;

/// Rays from a tilted eye over a grid covering the shape.
fn grid_rays() -> Vec<Ray> {
    let eye = DVec3::new(3.1, 2.3, 4.0);
    let fwd = (-eye).normalize();
    let right = fwd.cross(DVec3::Y).normalize();
    let up = right.cross(fwd);
    let mut out = Vec::new();
    for j in 0..N {
        for i in 0..N {
            let (u, v) = (
                (i as f64 + 0.5) / N as f64 * 2.0 - 1.0,
                (j as f64 + 0.5) / N as f64 * 2.0 - 1.0,
            );
            out.push(Ray::new(eye, fwd + 0.3 * (u * right + v * up)));
        }
    }
    out
}

/// Reference: sign changes at 8000 steps over the box, then the exact
/// implicit value decides (much finer than any pixel).
fn reference(s: &ImplicitSurface, ray: &Ray) -> bool {
    marched(s, ray, 8000)
}

/// Whether `F` changes sign between any two of `steps + 1` equally spaced
/// points of the ray's piece inside the box.
fn marched(s: &ImplicitSurface, ray: &Ray, steps: u32) -> bool {
    let Some((t0, t1)) = s.bounds().ray_range(ray, 0.0, f64::INFINITY) else {
        return false;
    };
    let dt = (t1 - t0) / steps as f64;
    let mut prev = s.value(ray.at(t0)) < 0.0;
    for i in 1..=steps {
        let cur = s.value(ray.at(t0 + i as f64 * dt)) < 0.0;
        if cur != prev {
            return true;
        }
        prev = cur;
    }
    false
}

fn check_mask(name: &str, s: &ImplicitSurface) {
    assert!(check_mask_of(name, s, s) > 0);
}

/// The mask of `shape` (the tape's surface, or the dedicated superellipsoid
/// of the same formula) against the march over the tape `s`; returns the
/// number of hits.
fn check_mask_of(name: &str, s: &ImplicitSurface, shape: &dyn Shape) -> usize {
    let rays = grid_rays();
    let ours: Vec<bool> = rays
        .iter()
        .map(|r| shape.intersect(r, 0.0, f64::INFINITY).is_some())
        .collect();
    let refm: Vec<bool> = rays.iter().map(|r| reference(s, r)).collect();
    let (a, b) = (
        ours.iter().filter(|&&h| h).count(),
        refm.iter().filter(|&&h| h).count(),
    );
    let mut differ = 0;
    let mut stray = 0;
    for j in 0..N {
        for i in 0..N {
            let k = j * N + i;
            // The reference can only miss (it steps); ours must contain it.
            assert!(
                ours[k] || !refm[k],
                "{name}: pixel {i},{j} is a hole (the reference hits)"
            );
            if ours[k] != refm[k] {
                differ += 1;
                // Where only ours hits, the hit must be genuine: F changes
                // sign across it (a spike thinner than the reference's step).
                let ray = &rays[k];
                let h = shape.intersect(ray, 0.0, f64::INFINITY).unwrap();
                let d = ray.dir.normalize() * (2.0 * h.error + 1e-14);
                let p = ray.at(h.t);
                // Or the point lies on a coordinate plane (to its error)
                // where the solid is a plate thinner than any step: an
                // exponent of 0.01 keeps `|z|^0.01 < 1/2` only for
                // `|z| < 1e-30`, and the plate's inside shows with the
                // coordinate set to exactly 0.
                let zeroed = DVec3::from_array(p.to_array().map(|c| {
                    if c.abs() <= 2.0 * h.error + 1e-14 {
                        0.0
                    } else {
                        c
                    }
                }));
                let plate = s.value(zeroed) < 0.0;
                assert!(
                    plate || (s.value(p - d) < 0.0) != (s.value(p + d) < 0.0),
                    "{name}: pixel {i},{j}: no sign change at {p:?}"
                );
                // A stray pixel: differs while every neighbour agrees with
                // the reference and is a miss (an isolated speck).
                let nb = [(0i32, 1i32), (1, 0), (0, -1), (-1, 0)];
                let isolated = nb.iter().all(|&(di, dj)| {
                    let (x, y) = (i as i32 + di, j as i32 + dj);
                    if x < 0 || y < 0 || x >= N as i32 || y >= N as i32 {
                        return true;
                    }
                    let q = y as usize * N + x as usize;
                    !ours[q] && !refm[q]
                });
                // An isolated speck must be a feature thinner than the
                // reference's step (a spike's tip), which a march 64 times
                // finer finds; otherwise it is a stray pixel.
                if isolated && !plate && !marched(s, ray, 64 * 8000) {
                    stray += 1;
                }
            }
        }
    }
    eprintln!("{name}: {a} hits, reference {b}, {differ} differ (thin parts the reference steps over), {stray} stray");
    assert_eq!(
        stray, 0,
        "{name}: {stray} stray pixels (isolated hits no finer march confirms)"
    );
    // Isolated extra pixels are allowed only because each was just verified
    // to be a genuine crossing (a spike tip thinner than the reference step).
    a
}

#[test]
fn superellipsoid_hit_masks_match_a_fine_reference() {
    for (e, n) in [
        (0.05, 0.05),
        (0.5, 0.5),
        (1.0, 1.0),
        (2.0, 2.0),
        (3.0, 3.0),
        (4.0, 4.0),
        (0.1, 2.5),
    ] {
        let s = superquadric::superellipsoid_en(DVec3::ONE, e, n);
        check_mask(&format!("superellipsoid <{e}, {n}>"), &s);
    }
    for p in [0.3, 0.8, 2.0, 10.0] {
        let s = superquadric::superellipsoid(DVec3::new(1.0, 0.7, 0.9), DVec3::new(p, p, 1.5));
        check_mask(&format!("superellipsoid p={p}"), &s);
    }
    let t = Supertoroid {
        radii: DVec3::ONE,
        m: 4.0,
        n: 4.0,
        q: 0.25,
        r: 0.7,
        p: 0.7,
        d: 1.0,
        e: 0.6,
    };
    check_mask("pinched supertoroid", &superquadric::supertoroid(&t));
}

/// The dedicated intersector (`Superellipsoid`), on the same masks and at
/// the extreme exponents allowed; the tape's `F` is the march's reference.
#[test]
fn dedicated_superellipsoid_hit_masks_match_a_fine_reference() {
    let (lo, hi) = (superquadric::MIN_EXPONENT, superquadric::MAX_EXPONENT);
    // The sharp cube of `scenes/superellipsoids.kdl` too.
    for (e, n) in barr_shapes().into_iter().chain([(0.05, 0.05)]) {
        let s = superquadric::superellipsoid_en(DVec3::ONE, e, n);
        let d = Superellipsoid::barr(DVec3::ONE, e, n);
        assert!(d.is_dedicated() || (e - 2.0) * (n - 2.0) < 0.0);
        let hits = check_mask_of(&format!("dedicated superellipsoid <{e}, {n}>"), &s, &d);
        // Exponents 0.01 leave needles no pixel ray meets.
        assert!(hits > 0 || e == 2.0 / lo);
    }
    for p in [lo, 0.3, 0.8, 1.0, 2.0, 10.0, hi] {
        let r = DVec3::new(1.0, 0.7, 0.9);
        let p = DVec3::new(p, p, if p < 1.0 { 0.9 } else { 1.5 });
        let s = superquadric::superellipsoid(r, p);
        let d = Superellipsoid::new(r, p);
        let hits = check_mask_of(&format!("dedicated superellipsoid p={p}"), &s, &d);
        assert!(hits > 0 || p.x == lo);
    }
}

#[test]
fn hits_lie_on_superquadric_surfaces() {
    let shapes = [
        superquadric::superellipsoid_en(DVec3::ONE, 3.0, 3.0),
        superquadric::superellipsoid(DVec3::ONE, DVec3::new(0.3, 0.3, 6.0)),
        superquadric::supertoroid(&Supertoroid {
            radii: DVec3::ONE,
            m: 8.0,
            n: 8.0,
            q: 0.125,
            r: 2.0,
            p: 2.0,
            d: 1.0,
            e: 0.35,
        }),
    ];
    for s in &shapes {
        let mut hits = 0;
        for ray in grid_rays() {
            if let Some(h) = s.intersect(&ray, 0.0, f64::INFINITY) {
                let p = ray.at(h.t);
                // The sign of F changes within the reported error of p.
                let d = ray.dir.normalize() * (h.error + 1e-12);
                let (a, b) = (s.value(p - d), s.value(p + d));
                assert!(
                    (a >= 0.0) != (b >= 0.0) || s.value(p).abs() < 1e-12,
                    "{p:?}: {a} {b}"
                );
                hits += 1;
            }
        }
        assert!(hits > 100);
    }
}

#[test]
fn clipped_superhyperboloid_has_caps() {
    let clip = rootray::math::Aabb::new(DVec3::new(-2.0, -2.0, -1.0), DVec3::new(2.0, 2.0, 1.0));
    let s = superquadric::superhyperboloid(DVec3::splat(0.5), DVec3::new(2.0, 2.0, 2.0), clip);
    // Down the axis: enters through the top cap.
    let ray = Ray::new(DVec3::new(0.1, 0.0, 5.0), DVec3::new(0.0, 0.0, -1.0));
    let h = s.intersect(&ray, 0.0, f64::INFINITY).unwrap();
    assert!((h.t - 4.0).abs() < 1e-12 && h.normal == DVec3::Z, "{h:?}");
    let mut cr = Vec::new();
    s.crossings(&ray, 0.0, f64::INFINITY, &mut cr).unwrap();
    assert_eq!(cr.len(), 2);
    assert!(cr[0].entering && !cr[1].entering);
    assert!((cr[1].hit.t - 6.0).abs() < 1e-12 && cr[1].hit.normal == -DVec3::Z);
    // Across the waist: two walls, at |x| = 0.5.
    let ray = Ray::new(DVec3::new(-5.0, 0.0, 0.0), DVec3::X);
    let h = s.intersect(&ray, 0.0, f64::INFINITY).unwrap();
    assert!((h.t - 4.5).abs() < 1e-9, "{h:?}");
}

#[test]
fn ratio_ellipsoid_polynomial_matches_the_tape() {
    for p in [0.6, 2.0, 3.0, 8.0] {
        let r = RatioEllipsoid::new(DVec3::new(1.0, 0.8, 1.2), DVec3::splat(p));
        let k = p / 2.0;
        let g = |v: &str, a: f64| format!("(({v}/{a})^2 / ({k} + (1 - {k})*({v}/{a})^2))");
        let expr = format!("{} + {} + {} - 1", g("x", 1.0), g("y", 0.8), g("z", 1.2));
        let tape = compile(&expr, &HashMap::new()).unwrap();
        let t = ImplicitSurface::new("implicit", tape, r.bounds());
        let (mut n, mut worst) = (0, 0.0f64);
        for ray in grid_rays() {
            let (a, b) = (
                r.intersect(&ray, 0.0, f64::INFINITY),
                t.intersect(&ray, 0.0, f64::INFINITY),
            );
            match (a, b) {
                (Some(a), Some(b)) => {
                    n += 1;
                    worst = worst.max((a.t - b.t).abs() / a.t);
                    let (na, nb) = (a.normal.normalize(), b.normal.normalize());
                    assert!(na.dot(nb) > 1.0 - 1e-9, "normals {na:?} {nb:?}");
                }
                (None, None) => {}
                (a, b) => {
                    // Only a grazing ray may disagree.
                    let h = a.or(b).unwrap();
                    assert!(
                        h.normal.normalize().dot(ray.dir.normalize()).abs() < 1e-3,
                        "p={p}: {a:?} vs {b:?}"
                    );
                }
            }
        }
        eprintln!("ratio-ellipsoid p={p}: {n} hits, max relative t difference vs tape {worst:e}");
        assert!(n > 300 && worst < 1e-9, "{n} {worst}");
    }
}
