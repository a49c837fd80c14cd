//! Torus: known hits and crossings, rays through the hole, grazing rays,
//! hit points on the surface for every solver, crossings vs `contains`, and
//! tori scaled by 1e-3, 1 and 1e3 seen from 1e4 away rendered against a
//! double-double + Sturm reference (no holes, no speckles).

mod polysurf;

use polysurf::{check_crossings_vs_contains, Rng};
use rootray::math::{DVec3, Ray};
use rootray::poly::{DoubleDouble as DD, Poly, SolveMode, Solver};
use rootray::shapes::raypoly::RaySegment;
use rootray::shapes::torus::Torus;
use rootray::shapes::Shape;

const SOLVERS: [Solver; 5] = Solver::ALL;

#[test]
fn known_ray_hits_and_crosses_four_times() {
    for solver in SOLVERS {
        let t = Torus::new(1.0, 0.25, solver);
        let ray = Ray::new(DVec3::new(5.0, 0.0, 0.0), DVec3::new(-1.0, 0.0, 0.0));
        let h = t.intersect(&ray, 0.0, f64::INFINITY).unwrap();
        assert!((h.t - 3.75).abs() < 1e-12, "{solver}: {}", h.t);
        assert!(
            (h.normal - DVec3::X).length() < 1e-12,
            "{solver}: {:?}",
            h.normal
        );
        let mut out = Vec::new();
        t.crossings(&ray, 0.0, f64::INFINITY, &mut out).unwrap();
        let got: Vec<(f64, bool)> = out.iter().map(|c| (c.hit.t, c.entering)).collect();
        let want = [(3.75, true), (4.25, false), (5.75, true), (6.25, false)];
        assert_eq!(got.len(), 4, "{solver}: {got:?}");
        for (g, w) in got.iter().zip(want) {
            assert!((g.0 - w.0).abs() < 1e-12 && g.1 == w.1, "{solver}: {got:?}");
        }
        // t_min past the first crossing: the next one.
        let h = t.intersect(&ray, 4.0, f64::INFINITY).unwrap();
        assert!((h.t - 4.25).abs() < 1e-12, "{solver}");
    }
}

#[test]
fn rays_through_the_hole_miss_and_the_tube_is_hit() {
    for solver in SOLVERS {
        let t = Torus::new(1.0, 0.25, solver);
        for &dist in &[3.0, 1e4] {
            let down = |rho: f64| Ray::new(DVec3::new(rho, 0.0, dist), DVec3::new(0.0, 0.0, -1.0));
            for rho in [0.0, 0.3, 0.7, 0.75 - 1e-6] {
                assert!(
                    t.intersect(&down(rho), 0.0, f64::INFINITY).is_none(),
                    "{solver}: rho {rho} at {dist}"
                );
            }
            for rho in [0.75 + 1e-6, 0.8, 1.0, 1.2, 1.25 - 1e-6] {
                let h = t.intersect(&down(rho), 0.0, f64::INFINITY);
                let h = h.unwrap_or_else(|| panic!("{solver}: rho {rho} at {dist} misses"));
                let z = (0.0625 - (rho - 1.0f64).powi(2)).sqrt();
                assert!(
                    (h.t - (dist - z)).abs() < 1e-9 * dist,
                    "{solver}: t {} want {}",
                    h.t,
                    dist - z
                );
            }
            assert!(
                t.intersect(&down(1.25 + 1e-6), 0.0, f64::INFINITY)
                    .is_none(),
                "{solver}"
            );
        }
        // A slanted ray through the hole at 45 degrees misses (it passes the
        // axis at z = 0 and clears the tube).
        let r = Ray::new(DVec3::new(-3.0, 0.0, 3.0), DVec3::new(1.0, 0.0, -1.0));
        assert!(t.intersect(&r, 0.0, f64::INFINITY).is_none(), "{solver}");
    }
}

#[test]
fn grazing_rays_over_the_top_of_the_tube() {
    for solver in SOLVERS {
        let t = Torus::new(1.0, 0.25, solver);
        let along = |z: f64| Ray::new(DVec3::new(-4.0, 0.0, z), DVec3::X);
        for z in [0.25 * (1.0 - 1e-6), 0.25 * (1.0 - 1e-9)] {
            let h = t.intersect(&along(z), 0.0, f64::INFINITY);
            let h = h.unwrap_or_else(|| panic!("{solver}: z {z} misses"));
            assert!((h.t - 3.0).abs() < 1e-3, "{solver}: t {}", h.t);
        }
        // Exactly tangent to the top circle: reported (double root at x = -1).
        let h = t
            .intersect(&along(0.25), 0.0, f64::INFINITY)
            .unwrap_or_else(|| panic!("{solver}: tangent misses"));
        assert!((h.t - 3.0).abs() < 1e-6, "{solver}: tangent t {}", h.t);
        assert!(
            t.intersect(&along(0.25 * (1.0 + 1e-6)), 0.0, f64::INFINITY)
                .is_none(),
            "{solver}"
        );
    }
}

#[test]
fn hit_points_lie_on_the_surface_for_every_solver() {
    for solver in SOLVERS {
        for &(c, a) in &[(1.0, 0.25), (1.0, 0.6), (2.0, 0.05)] {
            let t = Torus::new(c, a, solver);
            let mut rng = Rng::new(5);
            let mut hits = 0;
            for _ in 0..3000 {
                let dist = rng.range(2.0, 1e3) * c;
                let ray = rng.ray_at(dist, 1.2 * c);
                if let Some(h) = t.intersect(&ray, 0.0, f64::INFINITY) {
                    hits += 1;
                    let e = t.eval(ray.at(h.t));
                    let dist = e.f.abs() / e.grad.length();
                    assert!(
                        dist <= 1e-11 * ray.origin.length(),
                        "{solver} c={c} a={a}: {dist:e}"
                    );
                    assert!(
                        dist <= h.error,
                        "{solver}: error bound {:e} < {dist:e}",
                        h.error
                    );
                }
            }
            assert!(hits > 100, "{solver}: {hits}");
        }
    }
}

#[test]
fn crossings_agree_with_contains() {
    let mut rng = Rng::new(9);
    for solver in SOLVERS {
        let t = Torus::new(1.0, 0.35, solver);
        let rays: Vec<Ray> = (0..2000).map(|_| rng.ray_at(4.0, 1.3)).collect();
        assert!(check_crossings_vs_contains(&t, &rays) > 500, "{solver}");
    }
}

/// The torus quartic on the conditioned segment with the conditioned ray
/// and the coefficients formed in double-double, rounded once.
fn reference_poly(t: &Torus, seg: &RaySegment, ray: &Ray) -> Poly {
    let dd = |x: f64| DD::new(x);
    let (lo, w) = (dd(seg.lo), dd(seg.hi) - dd(seg.lo));
    let o: Vec<DD> = (0..3)
        .map(|i| dd(ray.origin[i]) + lo * dd(ray.dir[i]))
        .collect();
    let d: Vec<DD> = (0..3).map(|i| w * dd(ray.dir[i])).collect();
    let (c, a) = (dd(t.major), dd(t.minor));
    let dot = |u: &[DD], v: &[DD]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let (ddd, od, oo) = (dot(&d, &d), dot(&o, &d), dot(&o, &o));
    let k = oo + c * c - a * a;
    let c4 = dd(4.0) * c * c;
    let dxy = d[0] * d[0] + d[1] * d[1];
    let oxyd = o[0] * d[0] + o[1] * d[1];
    let oxy = o[0] * o[0] + o[1] * o[1];
    let two = dd(2.0);
    let four = dd(4.0);
    let cs = [
        k * k - c4 * oxy,
        four * od * k - two * c4 * oxyd,
        four * od * od + two * ddd * k - c4 * dxy,
        four * ddd * od,
        ddd * ddd,
    ];
    Poly::new(&cs.map(|v| v.to_f64()))
}

/// Hit masks of a `w x h` view of a torus of size `scale` from `dist` away:
/// per solver, the reference and the unconditioned control.
fn far_view(scale: f64, dist: f64, solver: Solver) -> (usize, usize, usize, usize) {
    let t = Torus::new(1.0 * scale, 0.3 * scale, solver);
    let (w, h) = (128usize, 96usize);
    let eye = DVec3::new(0.0, -0.64, 0.77).normalize() * dist;
    let fwd = (-eye).normalize();
    let right = fwd.cross(DVec3::Z).normalize();
    let up = right.cross(fwd);
    let half = 1.5 * 1.3 * scale / dist; // tan of the half field of view
    let (mut refs, mut diff, mut control_diff) = (0, 0, 0);
    for y in 0..h {
        for x in 0..w {
            let u = (2.0 * (x as f64 + 0.5) / w as f64 - 1.0) * half * w as f64 / h as f64;
            let v = (1.0 - 2.0 * (y as f64 + 0.5) / h as f64) * half;
            let ray = Ray::new(eye, fwd + u * right + v * up);
            let got = t.intersect(&ray, 0.0, f64::INFINITY).is_some();
            let (want, control) = match RaySegment::new(&t.bounds(), &ray, 0.0, f64::INFINITY) {
                None => (false, false),
                Some(seg) => {
                    let p = reference_poly(&t, &seg, &ray);
                    let want = !Solver::Sturm
                        .solve(&p, 0.0, 1.0, SolveMode::First)
                        .is_empty();
                    // Control: the same quartic formed from the raw ray.
                    let raw = t.ray_poly(ray.origin, ray.dir);
                    let control = !solver
                        .solve(&raw, seg.lo, seg.hi, SolveMode::First)
                        .is_empty();
                    (want, control)
                }
            };
            refs += want as usize;
            diff += (got != want) as usize;
            control_diff += (control != want) as usize;
        }
    }
    (refs, diff, control_diff, w * h)
}

#[test]
fn scaled_tori_seen_from_afar_have_no_holes_or_speckles() {
    for scale in [1e-3, 1.0, 1e3] {
        for solver in SOLVERS {
            let (refs, diff, control, n) = far_view(scale, 1e4, solver);
            eprintln!("scale {scale:e} {solver}: {refs}/{n} reference hits, {diff} differ, unconditioned control {control} differ");
            assert!(refs > n / 8, "scale {scale}: {refs} hits");
            // Measured: 0 for every solver and scale.
            assert!(diff == 0, "scale {scale:e} {solver}: {diff} pixels differ");
            // The test can fail: without conditioning the tiny torus breaks up.
            if scale == 1e-3 {
                assert!(
                    control > 100,
                    "scale {scale:e} {solver}: control differs in only {control}"
                );
            }
        }
    }
}
