//! A regular tetrahedron, solid: the corners `c + s v` of the cube
//! `c ± s` with an even number of minus signs, `v ∈ {(1,1,1), (1,-1,-1),
//! (-1,1,-1), (-1,-1,1)}`. It is the intersection of the four half-spaces
//! `-v_k · (p - c) <= s` (the face opposite corner `k`, whose outward
//! normal is `-v_k`), so a ray is clipped against four planes like a box
//! against its slabs. Each entry/exit t is a dot product, a subtraction and
//! a division: relative error a few ulps, and the hit point is projected
//! back onto its face plane.

use crate::math::float::gamma;
use crate::math::{Aabb, DVec3, Ray};
use crate::shapes::convex::Chord;
use crate::shapes::{Crossing, NotSolid, Shape, SurfaceHit};

/// The corners of the unit tetrahedron (half-edge of the cube 1).
pub const CORNERS: [DVec3; 4] = [
    DVec3::new(1.0, 1.0, 1.0),
    DVec3::new(1.0, -1.0, -1.0),
    DVec3::new(-1.0, 1.0, -1.0),
    DVec3::new(-1.0, -1.0, 1.0),
];

#[derive(Clone, Debug, PartialEq)]
pub struct Tetrahedron {
    pub center: DVec3,
    /// Half the edge of the cube whose corners it takes (`s > 0`).
    pub size: f64,
}

impl Tetrahedron {
    pub fn new(center: DVec3, size: f64) -> Self {
        Self { center, size }
    }

    /// Entry and exit (t, face) along the whole line, if it meets the solid.
    #[inline]
    fn faces(&self, ray: &Ray) -> Option<Chord<usize>> {
        let o = ray.origin - self.center;
        let (mut near, mut far) = ((f64::NEG_INFINITY, 0), (f64::INFINITY, 0));
        for (k, v) in CORNERS.iter().enumerate() {
            // Half-space -v·p <= s along p = o + t d: a t + b <= s.
            let a = -v.dot(ray.dir);
            let b = -v.dot(o);
            if a == 0.0 {
                if b > self.size {
                    return None;
                }
                continue;
            }
            let t = (self.size - b) / a;
            if a < 0.0 {
                if t > near.0 {
                    near = (t, k);
                }
            } else if t < far.0 {
                far = (t, k);
            }
        }
        (near.0 <= far.0 && near.0.is_finite() && far.0.is_finite()).then_some(Chord { near, far })
    }

    fn hit(&self, ray: &Ray, (t, face): (f64, usize)) -> SurfaceHit {
        let v = CORNERS[face];
        // Outward normal of the face opposite corner `face`.
        let n = -v / 3f64.sqrt();
        let p = ray.at(t) - self.center;
        // Project onto the face plane n·p = s/√3.
        let p = p - (n.dot(p) - self.size / 3f64.sqrt()) * n;
        SurfaceHit::new(t, n, gamma(6) * (p.abs() + self.center.abs()).max_element())
    }
}

impl Shape for Tetrahedron {
    fn kind(&self) -> &'static str {
        "tetrahedron"
    }

    fn bounds(&self) -> Aabb {
        let s = DVec3::splat(self.size);
        Aabb::new(self.center - s, self.center + s)
    }

    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let end = self.faces(ray)?.first_in(t_min, t_max)?;
        Some(self.hit(ray, end))
    }

    fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.faces(ray).is_some_and(|c| c.meets(t_min, t_max))
    }

    fn crossings(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        out: &mut Vec<Crossing>,
    ) -> Result<(), NotSolid> {
        if let Some(c) = self.faces(ray) {
            c.crossings(t_min, t_max, |e| self.hit(ray, e), out);
        }
        Ok(())
    }

    fn contains(&self, p: DVec3) -> Option<bool> {
        let q = p - self.center;
        Some(CORNERS.iter().all(|v| -v.dot(q) <= self.size))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_are_inside_and_the_centroid_of_a_face_is_on_it() {
        let t = Tetrahedron::new(DVec3::new(0.5, -1.0, 2.0), 0.75);
        for v in CORNERS {
            assert_eq!(t.contains(t.center + 0.999 * t.size * v), Some(true));
            assert_eq!(t.contains(t.center + 1.001 * t.size * v), Some(false));
        }
        // A ray from far along -v0 toward the centre enters through the face
        // opposite corner 0 at distance s/√3 from the centre.
        let ray = Ray::new(t.center - 10.0 * CORNERS[0], CORNERS[0]);
        let h = t.intersect(&ray, 0.0, f64::INFINITY).unwrap();
        let p = ray.at(h.t) - t.center;
        assert!((p.length() - t.size / 3f64.sqrt()).abs() < 1e-12);
        assert!((h.normal - (-CORNERS[0] / 3f64.sqrt())).length() < 1e-12);
        assert!(!t.occluded(&ray, 0.0, h.t * 0.99));
        assert!(t.occluded(&ray, 0.0, h.t * 1.01));
    }
}
