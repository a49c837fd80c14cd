//! Torus about the z axis with major radius `c` (center of the tube) and
//! minor radius `a` (the tube): `(c - sqrt(x² + y²))² + z² = a²`, squared
//! into the quartic
//!
//! `F = (|p|² + c² - a²)² - 4c² (x² + y²)`, `F < 0` inside the tube.
//!
//! The coefficients are formed from the *conditioned* ray (origin at the
//! bounding-box entry, `s in [0, 1]` across the box, [`RaySegment`]): from a
//! far eye the raw quartic has `|c0| ~ |o|⁴` and loses every digit of the
//! roots to cancellation; conditioned, the coefficients are O(size⁴). The
//! quartic goes to the root finder chosen per object (default `Auto`).
//!
//! Hit points are reprojected onto the torus (nearest point on the tube
//! circle, then out by `a`), which gives the exact normal; the error bound
//! is that of the unprojected point `ray.at(t)`, which is what shading uses.

use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::poly::{Poly, Solver};
use crate::shapes::raypoly::{self, Clip, Eval, PolynomialSurface, RaySegment};
use crate::shapes::SurfaceHit;

#[derive(Clone, Debug, PartialEq)]
pub struct Torus {
    /// Major radius `c`.
    pub major: f64,
    /// Minor radius `a`.
    pub minor: f64,
    pub solver: Solver,
}

impl Torus {
    /// `major, minor > 0` (the loader checks it; `minor > major` gives a
    /// self-intersecting spindle torus, which is still a valid quartic).
    pub fn new(major: f64, minor: f64, solver: Solver) -> Self {
        Self {
            major,
            minor,
            solver,
        }
    }

    /// `F(p)`, its running error bound and its gradient
    /// `4 (|p|² + c² - a²) p - 8c² (x, y, 0)`.
    pub fn eval(&self, p: DVec3) -> Eval {
        let (c, a) = (self.major, self.minor);
        let k = (c - a) * (c + a);
        let q = p.length_squared() + k;
        let r2 = p.x * p.x + p.y * p.y;
        let f = q * q - 4.0 * c * c * r2;
        let qa = p.length_squared() + k.abs();
        let f_bound = gamma(10) * (qa * qa + 4.0 * c * c * r2);
        let grad = 4.0 * q * p - 8.0 * c * c * DVec3::new(p.x, p.y, 0.0);
        Eval { f, f_bound, grad }
    }

    /// The quartic in `s` on the conditioned segment; with
    /// `Q(s) = |o + s d|² + c² - a² = dd s² + 2 od s + k`:
    /// `F = Q² - 4c² ((ox + s dx)² + (oy + s dy)²)`.
    #[inline]
    pub fn ray_poly(&self, o: DVec3, d: DVec3) -> Poly {
        let (c, a) = (self.major, self.minor);
        let dd = d.length_squared();
        let od = o.dot(d);
        let k = o.length_squared() + (c - a) * (c + a);
        let c4 = 4.0 * c * c;
        let dxy = d.x * d.x + d.y * d.y;
        let oxy_d = o.x * d.x + o.y * d.y;
        let oxy = o.x * o.x + o.y * o.y;
        Poly::new(&[
            k * k - c4 * oxy,
            4.0 * od * k - 2.0 * c4 * oxy_d,
            4.0 * od * od + 2.0 * dd * k - c4 * dxy,
            4.0 * dd * od,
            dd * dd,
        ])
    }
}

impl PolynomialSurface for Torus {
    const KIND: &'static str = "torus";

    #[inline]
    fn bounds(&self) -> Aabb {
        let r = self.major + self.minor;
        let a = self.minor;
        Aabb::new(DVec3::new(-r, -r, -a), DVec3::new(r, r, a))
    }

    #[inline(always)]
    fn segment_poly(&self, seg: &RaySegment) -> Poly {
        self.ray_poly(seg.o, seg.d)
    }

    #[inline]
    fn solver(&self) -> Solver {
        self.solver
    }

    fn clip(&self) -> Option<Clip> {
        None
    }

    fn hit_at(&self, ray: &Ray, t: f64) -> SurfaceHit {
        let p = ray.at(t);
        let e = self.eval(p);
        let error = raypoly::hit_error(
            &e,
            ray,
            t,
            PolynomialSurface::bounds(self).diagonal().length(),
        );
        let rxy = p.x.hypot(p.y);
        // Nearest point of the tube's center circle; on the axis every
        // direction is as near, take +x.
        let ring = if rxy > 0.0 {
            DVec3::new(p.x, p.y, 0.0) * (self.major / rxy)
        } else {
            DVec3::new(self.major, 0.0, 0.0)
        };
        let n = (p - ring)
            .try_normalize()
            .unwrap_or_else(|| e.grad.normalize_or_zero());
        // Same side as the gradient (which points outward).
        let n = if n.dot(e.grad) < 0.0 { -n } else { n };
        SurfaceHit::new(t, n, error)
    }

    fn contains(&self, p: DVec3) -> bool {
        self.eval(p).f <= 0.0
    }
}
