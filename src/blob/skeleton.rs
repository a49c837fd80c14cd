//! Skeleton primitives and their distance functions.
//!
//! A component's field is `a F(q)` with `q = d(x)² / R²` (see
//! [`super::kernel`]), so a skeleton provides `d²` and its gradient, a
//! Lipschitz constant of `d` (`lip`: 1 for Euclidean distances), the support
//! region `{ d <= R }` as a box and as a ray interval, and, where `d²` is a
//! quadratic along any ray (points, ellipsoids), that quadratic, which makes
//! polynomial kernels exactly solvable per span.
//!
//! Distances to points, segments and convex planar polygons are Euclidean
//! distances to convex sets: 1-Lipschitz, and `d²` has a gradient that is
//! 2-Lipschitz (its Hessian lies between 0 and 2I). The ellipsoid skeleton is
//! a point with an anisotropic metric, `d(x) = |Rᵀ(x - c) ⊘ radii|`
//! (dimensionless: a kernel of radius 1 reaches zero exactly on the ellipsoid
//! with those semi-axes); its `d` is `1/min(radii)`-Lipschitz and the Hessian
//! of `d²` is at most `2/min(radii)²`.

use crate::blob::chord::{sphere_interval, Chord};
use crate::math::{Aabb, DMat3, DVec3, Ray};

#[derive(Clone, Debug, PartialEq)]
pub enum Skeleton {
    Point(DVec3),
    Segment(DVec3, DVec3),
    /// A convex planar polygon, fan-triangulated from its first vertex
    /// (a triangle is a polygon of three vertices).
    Polygon(Vec<DVec3>),
    /// Center, rotation (columns: the local axes in world space), semi-axes.
    Ellipsoid {
        center: DVec3,
        axes: DMat3,
        radii: DVec3,
    },
}

/// A similarity transform `x -> scale * rot * x + translate` (blob node
/// transforms are baked into skeletons, so they keep distances Euclidean).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Similarity {
    pub rot: DMat3,
    pub scale: f64,
    pub translate: DVec3,
}

impl Similarity {
    pub const IDENTITY: Similarity = Similarity {
        rot: DMat3::IDENTITY,
        scale: 1.0,
        translate: DVec3::ZERO,
    };

    pub fn point(&self, p: DVec3) -> DVec3 {
        self.scale * (self.rot * p) + self.translate
    }

    /// `self ∘ inner` (inner applied first).
    pub fn then(&self, inner: &Similarity) -> Similarity {
        Similarity {
            rot: self.rot * inner.rot,
            scale: self.scale * inner.scale,
            translate: self.point(inner.translate),
        }
    }
}

/// Closest point to `p` on segment `ab`.
fn closest_on_segment(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return a;
    }
    let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    a + t * ab
}

/// Closest point to `p` on triangle `abc` (Ericson, Real-Time Collision
/// Detection 5.1.5: Voronoi regions, no division until the face case).
fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + (d1 / (d1 - d3)) * ab;
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + (d2 / (d2 - d6)) * ac;
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

impl Skeleton {
    /// `(d(x)², ∇ d²)`.
    #[inline]
    pub fn dist2(&self, x: DVec3) -> (f64, DVec3) {
        let v = match self {
            Skeleton::Point(c) => x - *c,
            Skeleton::Segment(a, b) => x - closest_on_segment(x, *a, *b),
            Skeleton::Polygon(v) => {
                let mut best = DVec3::splat(f64::INFINITY);
                let mut best2 = f64::INFINITY;
                for i in 1..v.len() - 1 {
                    let e = x - closest_on_triangle(x, v[0], v[i], v[i + 1]);
                    let e2 = e.length_squared();
                    if e2 < best2 {
                        (best, best2) = (e, e2);
                    }
                }
                best
            }
            Skeleton::Ellipsoid {
                center,
                axes,
                radii,
            } => {
                let y = (axes.transpose() * (x - *center)) / *radii;
                // ∇|y|² = 2 Aᵀ y with A = diag(1/radii) Rᵀ.
                return (y.length_squared(), 2.0 * (*axes * (y / *radii)));
            }
        };
        (v.length_squared(), 2.0 * v)
    }

    /// Lipschitz constant of `d`; the Hessian of `d²` is at most `2 lip²`.
    pub fn lip(&self) -> f64 {
        match self {
            Skeleton::Ellipsoid { radii, .. } => 1.0 / radii.min_element(),
            _ => 1.0,
        }
    }

    /// Box of the support `{ d <= radius }`.
    pub fn support_box(&self, radius: f64) -> Aabb {
        let r = DVec3::splat(radius);
        match self {
            Skeleton::Point(c) => Aabb::new(*c - r, *c + r),
            Skeleton::Segment(a, b) => Aabb::new(a.min(*b) - r, a.max(*b) + r),
            Skeleton::Polygon(v) => {
                let b = Aabb::from_points(v.iter().copied());
                Aabb::new(b.min - r, b.max + r)
            }
            Skeleton::Ellipsoid {
                center,
                axes,
                radii,
            } => {
                // Half extent along world axis i: R |row_i(axes · diag(radii))|.
                let m = *axes * DMat3::from_diagonal(*radii);
                let h =
                    DVec3::new(m.row(0).length(), m.row(1).length(), m.row(2).length()) * radius;
                Aabb::new(*center - h, *center + h)
            }
        }
    }

    /// A sphere containing the support (for a tight conservative interval).
    fn bounding_sphere(&self, radius: f64) -> (DVec3, f64) {
        match self {
            Skeleton::Point(c) => (*c, radius),
            Skeleton::Segment(a, b) => (0.5 * (*a + *b), 0.5 * (*b - *a).length() + radius),
            Skeleton::Polygon(v) => {
                let c = v.iter().copied().sum::<DVec3>() / v.len() as f64;
                let r = v.iter().map(|p| (*p - c).length()).fold(0.0, f64::max);
                (c, r + radius)
            }
            Skeleton::Ellipsoid { center, radii, .. } => (*center, radii.max_element() * radius),
        }
    }

    /// A ray interval containing the ray's part in the support: exact for
    /// points and ellipsoids; for segments and polygons the overlap of the
    /// support box and a bounding sphere (the field is exactly zero on the
    /// extra part, and C¹ across the true boundary, so that is harmless).
    pub fn support_interval(&self, ray: &Ray, radius: f64) -> Option<(f64, f64)> {
        self.support(ray, radius).map(|(_, e, x)| (e, x))
    }

    /// [`Skeleton::support_interval`], with the [`Chord`] of
    /// `q = d² / radius²` along the ray for points and ellipsoids.
    #[inline(always)]
    pub fn support(&self, ray: &Ray, radius: f64) -> Option<(Option<Chord>, f64, f64)> {
        let chord = |(c, e, x)| (Some(c), e, x);
        match self {
            Skeleton::Point(c) => Chord::sphere(ray, *c, radius).map(chord),
            Skeleton::Ellipsoid {
                center,
                axes,
                radii,
            } => {
                // In local coordinates scaled by radius·radii the support is
                // the unit sphere, and `q` is the squared local distance.
                let s = *radii * radius;
                let o = (axes.transpose() * (ray.origin - *center)) / s;
                let d = (axes.transpose() * ray.dir) / s;
                let local = Ray { origin: o, dir: d };
                Chord::sphere(&local, DVec3::ZERO, 1.0).map(chord)
            }
            _ => {
                let (c, r) = self.bounding_sphere(radius);
                let (s0, s1) = sphere_interval(ray, c, r)?;
                let (e, x) = self.support_box(radius).ray_range(ray, s0, s1)?;
                Some((None, e, x))
            }
        }
    }

    /// Coefficients `[c0, c1, c2]` of `d(o + s v)²` for skeletons where it
    /// is a quadratic in `s`.
    #[inline]
    pub fn quadratic(&self, o: DVec3, v: DVec3) -> Option<[f64; 3]> {
        match self {
            Skeleton::Point(c) => {
                let y = o - *c;
                Some([y.length_squared(), 2.0 * y.dot(v), v.length_squared()])
            }
            Skeleton::Ellipsoid {
                center,
                axes,
                radii,
            } => {
                let y = (axes.transpose() * (o - *center)) / *radii;
                let w = (axes.transpose() * v) / *radii;
                Some([y.length_squared(), 2.0 * y.dot(w), w.length_squared()])
            }
            _ => None,
        }
    }

    pub fn transformed(&self, t: &Similarity) -> Skeleton {
        match self {
            Skeleton::Point(c) => Skeleton::Point(t.point(*c)),
            Skeleton::Segment(a, b) => Skeleton::Segment(t.point(*a), t.point(*b)),
            Skeleton::Polygon(v) => Skeleton::Polygon(v.iter().map(|p| t.point(*p)).collect()),
            Skeleton::Ellipsoid {
                center,
                axes,
                radii,
            } => Skeleton::Ellipsoid {
                center: t.point(*center),
                axes: t.rot * *axes,
                radii: *radii * t.scale,
            },
        }
    }

    /// Whether distances of this skeleton scale with a similarity (all but
    /// the dimensionless ellipsoid metric, whose kernel radius stays put).
    pub fn metric_scales(&self) -> bool {
        !matches!(self, Skeleton::Ellipsoid { .. })
    }
}

/// Checks a polygon: at least 3 vertices, planar, convex, non-degenerate.
pub fn check_polygon(v: &[DVec3]) -> Result<(), &'static str> {
    if v.len() < 3 {
        return Err("a polygon needs at least 3 vertices");
    }
    let mut n = DVec3::ZERO;
    for i in 0..v.len() {
        n += v[i].cross(v[(i + 1) % v.len()]);
    }
    let scale = v.iter().map(|p| (*p - v[0]).length()).fold(0.0, f64::max);
    if n.length() <= 1e-12 * scale * scale {
        return Err("the polygon is degenerate (zero area)");
    }
    let n = n.normalize();
    for p in v {
        if (*p - v[0]).dot(n).abs() > 1e-9 * scale {
            return Err("the polygon is not planar");
        }
    }
    for i in 0..v.len() {
        let (a, b, c) = (v[i], v[(i + 1) % v.len()], v[(i + 2) % v.len()]);
        if (b - a).cross(c - b).dot(n) < -1e-12 * scale * scale {
            return Err("the polygon is not convex (or its vertices are not in order)");
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_distance_matches_brute_force() {
        let (a, b, c) = (
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(0.5, 1.5, 0.3),
        );
        let s = Skeleton::Polygon(vec![a, b, c]);
        let mut rng = crate::bench::suites::Rng::new(12345);
        let mut rnd = || rng.range(-1.5, 2.5);
        for _ in 0..200 {
            let p = DVec3::new(rnd(), rnd(), rnd());
            let (d2, _) = s.dist2(p);
            let mut best = f64::INFINITY;
            for i in 0..=100 {
                for j in 0..=(100 - i) {
                    let (u, v) = (i as f64 / 100.0, j as f64 / 100.0);
                    let q = a + u * (b - a) + v * (c - a);
                    best = best.min((p - q).length_squared());
                }
            }
            assert!(
                d2 <= best + 1e-12 && best.sqrt() - d2.sqrt() < 0.03,
                "{p:?}: {d2} vs {best}"
            );
        }
    }

    #[test]
    fn ellipsoid_support_box_and_interval() {
        let axes = DMat3::from_axis_angle(DVec3::new(1.0, 1.0, 0.0).normalize(), 0.7);
        let s = Skeleton::Ellipsoid {
            center: DVec3::new(1.0, 2.0, 3.0),
            axes,
            radii: DVec3::new(2.0, 1.0, 0.5),
        };
        let b = s.support_box(1.5);
        let ray = Ray::new(DVec3::new(-10.0, 2.1, 3.0), DVec3::X);
        let (t0, t1) = s.support_interval(&ray, 1.5).unwrap();
        for t in [t0, t1] {
            let (d2, _) = s.dist2(ray.at(t));
            assert!((d2.sqrt() - 1.5).abs() < 1e-9);
            assert!(b.padded(1e-9, 1e-9).contains(ray.at(t)));
        }
    }

    #[test]
    fn polygon_checks() {
        let sq = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
        assert!(check_polygon(&sq).is_ok());
        let bow = [DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0), DVec3::X, DVec3::Y];
        assert!(check_polygon(&bow).is_err());
    }
}
