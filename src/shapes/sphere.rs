//! Sphere of radius `r` about the origin (place it with a transform or a
//! center). The quadratic is solved without cancellation (pbrt-v4, after
//! Hearn & Baker): the discriminant is formed from `|o - (o.d̂)d̂|`, not from
//! `b² - 4ac`, and the two roots from `q = -(b + sign(b) sqrt(disc))/2`, so a
//! far or grazing ray keeps its digits and t never leaves the bounding box.

use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::{Crossing, RootSurface, SurfaceHit};

#[derive(Clone, Debug, PartialEq)]
pub struct Sphere {
    pub center: DVec3,
    pub radius: f64,
}

impl Sphere {
    pub fn new(center: DVec3, radius: f64) -> Self {
        Self { center, radius }
    }

    /// Both roots (t0 <= t1) of |o + t d - c|² = r², if real.
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let o = ray.origin - self.center;
        let d = ray.dir;
        let a = d.length_squared();
        if a == 0.0 || !a.is_finite() {
            return None;
        }
        let b = 2.0 * o.dot(d);
        // disc = 4a (r² - |o - (o·d/|d|²) d|²): the perpendicular distance is
        // formed directly, which avoids the cancellation in b² - 4ac.
        let perp = o - (b / (2.0 * a)) * d;
        let r = self.radius;
        let disc = 4.0 * a * (r + perp.length()) * (r - perp.length());
        if disc < 0.0 {
            return None;
        }
        let root = disc.sqrt();
        let q = if b < 0.0 {
            -0.5 * (b - root)
        } else {
            -0.5 * (b + root)
        };
        let c = o.length_squared() - r * r;
        let (mut t0, mut t1) = (q / a, if q != 0.0 { c / q } else { q / a });
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        Some((t0, t1))
    }
}

impl RootSurface for Sphere {
    const KIND: &'static str = "sphere";

    #[inline]
    fn bounds(&self) -> Aabb {
        let r = DVec3::splat(self.radius);
        Aabb::new(self.center - r, self.center + r)
    }

    #[inline(always)]
    fn nearest_root(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let (t0, t1) = self.roots(ray)?;
        if t0 >= t_min && t0 <= t_max {
            Some(t0)
        } else if t1 >= t_min && t1 <= t_max {
            Some(t1)
        } else {
            None
        }
    }

    fn hit_at(&self, ray: &Ray, t: f64) -> SurfaceHit {
        let mut p = ray.at(t) - self.center;
        // Reproject onto the surface: the error of the point is then a few ulps
        // of its magnitude (pbrt-v4 `gamma(5) |p|`).
        let len = p.length();
        if len > 0.0 {
            p *= self.radius / len;
        }
        let n = p / self.radius;
        SurfaceHit::new(t, n, gamma(5) * (p.abs() + self.center.abs()).max_element())
    }

    fn crossings(&self, ray: &Ray, t_min: f64, t_max: f64, out: &mut Vec<Crossing>) {
        if let Some((t0, t1)) = self.roots(ray) {
            for (t, entering) in [(t0, true), (t1, false)] {
                if t >= t_min && t <= t_max {
                    out.push(Crossing {
                        hit: self.hit_at(ray, t),
                        entering,
                    });
                }
            }
        }
    }

    fn contains(&self, p: DVec3) -> bool {
        (p - self.center).length_squared() <= self.radius * self.radius
    }

    /// Longitude about +y (`u`, 0 at -z, increasing toward +x) and
    /// latitude (`v`, 0 at the south pole -y, 1 at the north pole).
    fn uv(&self, p: DVec3) -> Option<[f64; 2]> {
        let d = (p - self.center).try_normalize()?;
        let u = 0.5 + d.x.atan2(-d.z) / std::f64::consts::TAU;
        let v = 0.5 + d.y.clamp(-1.0, 1.0).asin() / std::f64::consts::PI;
        Some([u, v])
    }
}
