//! The dedicated superellipsoid intersector against the generic interval
//! root isolation over the tape (certified, so it is the reference): on
//! random rays, every ray the tape hits must be hit at the same `t` within
//! both error bounds, and where only one of them hits, a march 64 times finer
//! than the mask tests' (and, for a touch, the exact sign of `F` near the
//! point) must side with the dedicated one. Plus CSG crossings against
//! `contains`, and the error bound of the hit point.

mod polysurf;

use polysurf::{barr_shapes, check_crossings_vs_contains, Rng};
use rootray::implicit::superellipsoid::Superellipsoid;
use rootray::implicit::superquadric::{self, MAX_EXPONENT, MIN_EXPONENT};
use rootray::implicit::ImplicitSurface;
use rootray::math::{DVec3, Ray};
use rootray::shapes::Shape;

/// The shapes of the comparison: both forms, convex and concave, the
/// extreme exponents allowed, unequal radii, and mixed exponents (which the
/// dedicated shape hands to the tape itself).
fn cases() -> Vec<(String, Superellipsoid, ImplicitSurface)> {
    let r = DVec3::new(1.0, 0.7, 0.9);
    let mut out = Vec::new();
    for p in [
        DVec3::splat(2.0),
        DVec3::splat(1.0),
        DVec3::new(3.0, 1.5, 8.0),
        DVec3::splat(MAX_EXPONENT),
        DVec3::new(MAX_EXPONENT, 1.0, 20.0),
        DVec3::splat(0.5),
        DVec3::new(0.3, 0.8, 1.0),
        DVec3::splat(MIN_EXPONENT),
        DVec3::new(MIN_EXPONENT, 0.2, 1.0),
        DVec3::new(0.3, 0.3, 6.0),
    ] {
        out.push((
            format!("exponents {p}"),
            Superellipsoid::new(r, p),
            superquadric::superellipsoid(r, p),
        ));
    }
    let e_max = 2.0 / MIN_EXPONENT;
    let extra = [(e_max, 2.0), (2.5, 1.0), (0.1, 2.5)];
    for (e, n) in barr_shapes().into_iter().chain(extra) {
        out.push((
            format!("shape {e} {n}"),
            Superellipsoid::barr(r, e, n),
            superquadric::superellipsoid_en(r, e, n),
        ));
    }
    out
}

/// Exponents this close to 0 leave only plates and needles (see
/// [`crosses_a_plate`]).
fn needles(name: &str) -> bool {
    name.contains("0.01") || name.contains(" 200")
}

/// Rays from outside aimed into the box (a mix of hits and near misses),
/// rays from inside, and rays through the axes (the cusps and creases).
fn rays(rng: &mut Rng, n: usize) -> Vec<Ray> {
    (0..n)
        .map(|i| match i % 8 {
            0 => Ray::new(rng.in_cube(0.9), rng.unit_vector()),
            1 => {
                // Through a point of an axis.
                let mut p = DVec3::ZERO;
                p[rng.below(3)] = rng.range(-1.0, 1.0);
                let d = rng.unit_vector();
                Ray::new(p - 4.0 * d, d)
            }
            _ => {
                let dist = rng.range(2.0, 6.0);
                rng.ray_at(dist, 1.3)
            }
        })
        .collect()
}

/// Whether `F` changes sign between consecutive ones of `steps + 1` points
/// of `[t0, t1]`.
fn sign_change(s: &Superellipsoid, ray: &Ray, t0: f64, t1: f64, steps: u32) -> bool {
    let dt = (t1 - t0) / steps as f64;
    let mut prev = s.value(ray.at(t0)) < 0.0;
    (1..=steps).any(|i| {
        let cur = s.value(ray.at(t0 + i as f64 * dt)) < 0.0;
        std::mem::replace(&mut prev, cur) != cur
    })
}

/// Whether the ray passes inside where it crosses a coordinate plane, with
/// that coordinate exactly 0 (the others, smooth there, to rounding): for
/// an exponent near 0, `|x|^0.01 + ...` is below 1 only in a plate of
/// thickness ~1e-30 or less around the plane, which any march steps over
/// and the exact ray still crosses.
fn crosses_a_plate(s: &Superellipsoid, ray: &Ray) -> bool {
    let r = s.radii();
    (0..3).any(|i| {
        if ray.dir[i] == 0.0 {
            return false;
        }
        let t = -ray.origin[i] / ray.dir[i];
        let mut q = ray.at(t);
        q[i] = 0.0;
        t >= 0.0 && (q / r).abs().max_element() <= 1.0 && s.value(q) < -1e-12
    })
}

/// The high-precision verdict where the two disagree: does the ray meet the
/// surface near `t`? A sign change in a 512,000-step march of the box
/// (64 times the mask tests' 8000), or within `band` of `t` on a
/// 10,000-step march; a plate crossed (above); or `F` at `t`
/// indistinguishable from 0 by more than its rounding.
fn meets_near(s: &Superellipsoid, ray: &Ray, t: f64, band: f64) -> bool {
    let Some((t0, t1)) = s.bounds().ray_range(ray, 0.0, f64::INFINITY) else {
        return false;
    };
    crosses_a_plate(s, ray)
        || s.value(ray.at(t)).abs() <= 1e-15
        || sign_change(s, ray, t - band, t + band, 10_000)
        || sign_change(s, ray, t0, t1, 64 * 8000)
}

#[test]
fn dedicated_intersector_agrees_with_the_tape() {
    let mut rng = Rng::new(7);
    let mut total = (0, 0, 0);
    for (name, new, old) in cases() {
        let rays = rays(&mut rng, 3000);
        let (mut both, mut only_old, mut only_new, mut worst) = (0, 0, 0, 0.0f64);
        for ray in &rays {
            let a = new.intersect(ray, 0.0, f64::INFINITY);
            let b = old.intersect(ray, 0.0, f64::INFINITY);
            let dl = ray.dir.length();
            match (a, b) {
                (Some(a), Some(b)) => {
                    both += 1;
                    // The error bounds are distances from the surface, so
                    // the two points are compared along the normal (a
                    // grazing ray moves far along itself for a small
                    // distance from the surface).
                    let n = a.normal.normalize();
                    let gap = (a.t - b.t).abs() * ray.dir.dot(n).abs();
                    if gap > a.error + b.error {
                        // Different roots: the nearer one must be genuine.
                        let t = a.t.min(b.t);
                        assert!(
                            a.t <= b.t && meets_near(&new, ray, t, 4.0 * (a.error + b.error) / dl),
                            "{name}: new t {} vs tape t {} (errors {:e} {:e}), ray {ray:?}",
                            a.t,
                            b.t,
                            a.error,
                            b.error
                        );
                    }
                    worst = worst.max(gap / (a.error + b.error));
                }
                (None, None) => {}
                (None, Some(b)) => {
                    only_old += 1;
                    let band = 4.0 * b.error / dl;
                    assert!(
                        !meets_near(&new, ray, b.t, band),
                        "{name}: lost hit at t = {} (tape), ray {ray:?}",
                        b.t
                    );
                }
                (Some(a), None) => {
                    only_new += 1;
                    let band = 4.0 * a.error / dl;
                    assert!(
                        meets_near(&new, ray, a.t, band),
                        "{name}: spurious hit at t = {}, ray {ray:?}",
                        a.t
                    );
                }
            }
        }
        eprintln!(
            "{name}: {both} hits in both, {only_old} only tape, {only_new} only new, \
             worst |t difference| / (sum of error bounds) {worst:.3}"
        );
        // Exponents near 0 leave needles of radius ~1e-30 along the axes,
        // met only by the rays built through an axis point.
        assert!(both > 150 || needles(&name), "{name}: {both}");
        total.0 += both;
        total.1 += only_old;
        total.2 += only_new;
    }
    eprintln!(
        "all: {} hits in both, {} only tape, {} only new",
        total.0, total.1, total.2
    );
}

#[test]
fn crossings_agree_with_contains() {
    let mut rng = Rng::new(11);
    for (name, new, _) in cases() {
        if needles(&name) {
            // Plates and needles thinner than any midpoint `contains` can
            // sample (see `crosses_a_plate`): their crossings cancel in
            // pairs, which the midpoints cannot confirm.
            continue;
        }
        let rays = rays(&mut rng, 1500);
        let with = check_crossings_vs_contains(&new, &rays);
        assert!(with > 150, "{name}: {with} rays with crossings");
    }
}

#[test]
fn hit_error_bounds_contain_the_surface() {
    let mut rng = Rng::new(5);
    for (name, new, _) in cases() {
        for ray in rays(&mut rng, 1000) {
            let Some(h) = new.intersect(&ray, 0.0, f64::INFINITY) else {
                continue;
            };
            // The surface is within the error bound along the ray: F takes
            // both signs (up to rounding) among the point and its two ends
            // (a needle thinner than the bound is inside only at the point).
            // Sampled along the ray and along the normal (the bound is a
            // distance from the surface, in any direction).
            let p = ray.at(h.t);
            let (d, n) = (
                ray.dir.normalize() * h.error,
                h.normal.normalize() * h.error,
            );
            let f = [p - d, p, p + d, p - n, p + n].map(|q| new.value(q));
            let (lo, hi) = (
                f.iter().copied().fold(f64::INFINITY, f64::min),
                f.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
            // Or a plate or needle of an exponent near 0 along a
            // coordinate plane within the bound.
            let q = DVec3::from_array(
                p.to_array()
                    .map(|c| if c.abs() <= h.error { 0.0 } else { c }),
            );
            let plate = q != p && new.value(q) <= 1e-12;
            assert!(
                plate || (lo <= 1e-12 && hi >= -1e-12),
                "{name}: {p:?} error {:e}: F {f:?}",
                h.error
            );
        }
    }
}
