//! Ratio-ellipsoid (Blanc & Schlick 1996): a superellipsoid whose power
//! functions are replaced by Schlick's rational pseudo-power
//! `g_k(u) = u / (k + (1 - k) u)` (≈ `u^k` on [0, 1], `g(0) = 0`,
//! `g(1) = 1`). The lecture writes it `x^p / (p + (1-p) x)`; we take the
//! rational form — it is what makes the model cheap and smooth — and apply
//! it to `u = (x/a)²` with `k = p/2`, so a ratio-ellipsoid with exponents
//! `p q r` approximates the superellipsoid with the same exponents and is
//! C∞ everywhere (the superellipsoid has cusps at the axes for `p <= 1`):
//!
//! `F = g_{p/2}((x/a)²) + g_{q/2}((y/b)²) + g_{r/2}((z/c)²) - 1`.
//!
//! Structure used for the intersection: along a ray each `u_i(t)` is a
//! quadratic, each term a ratio of quadratics `N_i / D_i`, and inside the box
//! (`u_i <= 1`) every `D_i = k + (1 - k) u_i >= min(k, 1) > 0`. Multiplying
//! by `D_x D_y D_z` keeps the sign, so the surface is the zero set of the
//! degree-6 polynomial `Σ N_i Π_{j≠i} D_j - Π D_j`, solved exactly by the
//! polynomial engine on the conditioned ray (origin at the box entry, `t`
//! scaled to [0, 1]).

use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::poly::{Poly, RayConditioning, Roots, SolveMode, Solver};
use crate::shapes::{Crossing, RootSurface, SurfaceHit};

#[derive(Clone, Debug, PartialEq)]
pub struct RatioEllipsoid {
    pub radii: DVec3,
    /// The superellipsoid exponents it approximates; `k = p / 2`.
    pub exponents: DVec3,
    bounds: Aabb,
}

impl RatioEllipsoid {
    pub fn new(radii: DVec3, exponents: DVec3) -> Self {
        Self {
            radii,
            exponents,
            bounds: Aabb::new(-radii, radii).padded(1e-9, 0.0),
        }
    }

    fn k(&self) -> DVec3 {
        0.5 * self.exponents
    }

    pub fn value(&self, p: DVec3) -> f64 {
        let u = (p / self.radii).powf(2.0);
        let k = self.k();
        let g = |u: f64, k: f64| u / (k + (1.0 - k) * u);
        g(u.x, k.x) + g(u.y, k.y) + g(u.z, k.z) - 1.0
    }

    pub fn gradient(&self, p: DVec3) -> DVec3 {
        // d/dx g(u) = g'(u) 2x/a², g'(u) = k / (k + (1-k) u)².
        let u = (p / self.radii).powf(2.0);
        let k = self.k();
        let dg = |u: f64, k: f64| k / (k + (1.0 - k) * u).powi(2);
        DVec3::new(dg(u.x, k.x), dg(u.y, k.y), dg(u.z, k.z)) * 2.0 * p / (self.radii * self.radii)
    }

    /// Roots in `[t0, t1]` (inside the box).
    fn roots(&self, ray: &Ray, t_min: f64, t_max: f64, mode: SolveMode) -> Roots {
        let Some((t0, t1)) = self.bounds.ray_range(ray, t_min, t_max) else {
            return Roots::new();
        };
        let cond = RayConditioning::from_interval(t0, t1);
        let (o, d) = cond.ray(ray.origin.to_array(), ray.dir.to_array());
        let k = self.k().to_array();
        let r = self.radii.to_array();
        let mut n = [Poly::zero(); 3];
        let mut den = [Poly::zero(); 3];
        for i in 0..3 {
            let (oi, di) = (o[i] / r[i], d[i] / r[i]);
            // u = (oi + s di)², D = k + (1-k) u.
            n[i] = Poly::new(&[oi * oi, 2.0 * oi * di, di * di]);
            den[i] = Poly::new(&[
                k[i] + (1.0 - k[i]) * oi * oi,
                (1.0 - k[i]) * 2.0 * oi * di,
                (1.0 - k[i]) * di * di,
            ]);
        }
        let mul = |a: &Poly, b: &Poly| a.mul(b).unwrap_or_default();
        let d01 = mul(&den[0], &den[1]);
        let all = mul(&d01, &den[2]);
        let p = mul(&n[0], &mul(&den[1], &den[2]))
            .add(&mul(&n[1], &mul(&den[0], &den[2])))
            .add(&mul(&n[2], &d01))
            .add(&all.scale(-1.0));
        let (s0, s1) = cond.s_interval(t0, t1);
        let mut roots = Solver::Auto.solve(&p, s0.max(0.0), s1.min(1.0), mode);
        for r in roots.iter_mut() {
            *r = cond.to_t(*r).clamp(t0, t1);
        }
        roots
    }
}

impl RootSurface for RatioEllipsoid {
    const KIND: &'static str = "ratioellipsoid";

    #[inline]
    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn nearest_root(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        self.roots(ray, t_min, t_max, SolveMode::First)
            .first()
            .copied()
    }

    fn hit_at(&self, ray: &Ray, t: f64) -> SurfaceHit {
        let p = ray.at(t);
        let n = self.gradient(p);
        let n = if n.is_finite() && n != DVec3::ZERO {
            n
        } else {
            p
        };
        SurfaceHit {
            t,
            normal: n,
            shading_normal: n,
            // The root is accurate to a few ulps of the conditioned interval.
            error: gamma(16) * (p.abs().max_element() + self.radii.max_element()),
            part: 0,
        }
    }

    fn crossings(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<Crossing>) {
        for &t in self.roots(ray, t_min, t_max, SolveMode::All).iter() {
            let hit = self.hit_at(ray, t);
            let slope = hit.normal.dot(ray.dir);
            if slope != 0.0 {
                out.push(Crossing {
                    hit,
                    entering: slope < 0.0,
                });
            }
        }
    }

    fn contains(&self, p: DVec3) -> bool {
        self.bounds.contains(p) && self.value(p) < 0.0
    }
}
