//! Triangulating one polygon face of a mesh file by ear clipping.
//!
//! A fan from the first vertex is right only for convex faces: on a concave
//! one its triangles leave the polygon and overlap (a 66-sided ring of area
//! 0.245 fans out to 3.22). Ear clipping cuts off, one at a time, a convex
//! corner whose triangle holds no other vertex; every simple polygon has
//! two such ears (Meisters' two-ears theorem), so it ends with n - 2
//! triangles covering the polygon exactly.
//!
//! Faces in files are not quite planar: the polygon is projected onto its
//! best-fit plane, the one normal to Newell's vector (the sum of the
//! edges' cross products, the exact area vector of a planar polygon and a
//! least-squares one of a bent polygon). In that plane's basis the polygon
//! winds counter-clockwise, whatever its winding in space.
//!
//! Faces with a hole arrive as one "keyhole" boundary: outer ring, a bridge
//! edge in, the inner ring, the same bridge edge out, so two vertices occur
//! twice. The ear test therefore ignores vertices lying exactly on the
//! candidate's corners and counts those on its edges as inside (mapbox
//! earcut's rule), and only reflex vertices can block an ear (a convex vertex
//! inside an ear implies a reflex one inside it).
//!
//! A self-intersecting face has no correct triangulation. When a full turn
//! around the remaining ring finds no ear, a collinear corner is cut (a
//! zero-area triangle, dropped by mesh validation), else the first convex
//! one: the result still has n - 2 triangles over the face's vertices, and
//! the loop always ends. The clipping costs O(n^2) vertex tests on simple
//! faces; [`MAX_TESTS`] bounds the worst case of a hostile one.

use crate::math::DVec3;

/// Point-in-ear tests one face may spend before the clipping stops and the
/// face is reported (about a second of work; a simple 10,000-gon takes
/// about 5e7).
pub const MAX_TESTS: u64 = 500_000_000;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("a face of {vertices} vertices needs more than {MAX_TESTS} ear tests to triangulate")]
pub struct TooComplex {
    pub vertices: usize,
}

/// Twice the signed area of the 2D triangle `a b c` (positive when
/// counter-clockwise).
#[inline]
fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Newell's vector: twice the area vector of the polygon.
pub fn newell_normal(points: &[DVec3]) -> DVec3 {
    let mut n = DVec3::ZERO;
    for (i, p) in points.iter().enumerate() {
        let q = points[(i + 1) % points.len()];
        n.x += (p.y - q.y) * (p.z + q.z);
        n.y += (p.z - q.z) * (p.x + q.x);
        n.z += (p.x - q.x) * (p.y + q.y);
    }
    n
}

/// The polygon in the basis of its best-fit plane, counter-clockwise; `None`
/// when it has no area (every vertex on one line).
fn project(points: &[DVec3]) -> Option<Vec<[f64; 2]>> {
    let n = newell_normal(points);
    let len = n.length();
    if !(len > 0.0 && len.is_finite()) {
        return None;
    }
    let n = n / len;
    let (u, v) = n.any_orthonormal_pair();
    // (u, v, n) is right-handed: counter-clockwise about n is
    // counter-clockwise in (u, v).
    let (u, v) = if u.cross(v).dot(n) > 0.0 {
        (u, v)
    } else {
        (v, u)
    };
    Some(points.iter().map(|p| [p.dot(u), p.dot(v)]).collect())
}

/// Triangles (indices into `points`) covering the polygon `points`, in the
/// polygon's winding. Fewer than three points give none.
pub fn triangulate(points: &[DVec3]) -> Result<Vec<[usize; 3]>, TooComplex> {
    let n = points.len();
    if n < 3 {
        return Ok(Vec::new());
    }
    let fan = || (1..n - 1).map(|i| [0, i, i + 1]).collect();
    if n == 3 {
        return Ok(vec![[0, 1, 2]]);
    }
    let Some(q) = project(points) else {
        return Ok(fan());
    };
    let mut next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let corner = |prev: &[usize], next: &[usize], i: usize| cross(q[prev[i]], q[i], q[next[i]]);
    // A convex polygon (no reflex corner) is a fan.
    if (0..n).all(|i| corner(&prev, &next, i) >= 0.0) {
        return Ok(fan());
    }
    let mut tris = Vec::with_capacity(n - 2);
    let mut remaining = n;
    let mut i = 0;
    let mut since_ear = 0;
    let mut tests = 0u64;
    while remaining > 3 {
        let (a, c) = (prev[i], next[i]);
        let ear = corner(&prev, &next, i) > 0.0 && {
            let (qa, qb, qc) = (q[a], q[i], q[c]);
            let lo = [qa[0].min(qb[0]).min(qc[0]), qa[1].min(qb[1]).min(qc[1])];
            let hi = [qa[0].max(qb[0]).max(qc[0]), qa[1].max(qb[1]).max(qc[1])];
            let mut p = next[c];
            let mut clear = true;
            while p != a {
                tests += 1;
                let qp = q[p];
                if qp[0] >= lo[0]
                    && qp[0] <= hi[0]
                    && qp[1] >= lo[1]
                    && qp[1] <= hi[1]
                    && qp != qa
                    && qp != qb
                    && qp != qc
                    && cross(qa, qb, qp) >= 0.0
                    && cross(qb, qc, qp) >= 0.0
                    && cross(qc, qa, qp) >= 0.0
                    && corner(&prev, &next, p) <= 0.0
                {
                    clear = false;
                    break;
                }
                p = next[p];
            }
            clear
        };
        if tests > MAX_TESTS {
            return Err(TooComplex { vertices: n });
        }
        let cut = if ear {
            Some(i)
        } else {
            since_ear += 1;
            (since_ear > remaining).then(|| {
                // No ear in a full turn: a self-intersecting ring.
                let ring: Vec<usize> = std::iter::successors(Some(i), |&k| Some(next[k]))
                    .take(remaining)
                    .collect();
                ring.iter()
                    .copied()
                    .find(|&k| corner(&prev, &next, k) == 0.0)
                    .or_else(|| {
                        ring.iter()
                            .copied()
                            .find(|&k| corner(&prev, &next, k) > 0.0)
                    })
                    .unwrap_or(i)
            })
        };
        match cut {
            Some(k) => {
                let (a, c) = (prev[k], next[k]);
                tris.push([a, k, c]);
                next[a] = c;
                prev[c] = a;
                remaining -= 1;
                since_ear = 0;
                i = c;
            }
            None => i = next[i],
        }
    }
    tris.push([prev[i], i, next[i]]);
    Ok(tris)
}

/// The area of a triangulation of `points` (the sum of its triangles' areas).
pub fn triangulated_area(points: &[DVec3], tris: &[[usize; 3]]) -> f64 {
    tris.iter()
        .map(|t| {
            let [a, b, c] = t.map(|k| points[k]);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(center: DVec3, r: f64, n: usize, start: f64, ccw: bool) -> Vec<DVec3> {
        (0..n)
            .map(|k| {
                let s = if ccw { 1.0 } else { -1.0 };
                let t = start + s * std::f64::consts::TAU * k as f64 / n as f64;
                center + DVec3::new(r * t.cos(), r * t.sin(), 0.0)
            })
            .collect()
    }

    /// A ring as one keyhole boundary: outer ring counter-clockwise from the
    /// bridge vertex back to it, into the inner ring, round it clockwise and
    /// back out, as LightWave writes a face with a hole.
    fn keyhole(outer: usize, inner: usize) -> Vec<DVec3> {
        let mut o = ring(DVec3::ZERO, 1.0, outer, 0.0, true);
        o.push(o[0]);
        let mut i = ring(DVec3::ZERO, 0.5, inner, 0.0, false);
        i.push(i[0]);
        o.extend(i);
        o
    }

    fn polygon_area(n: usize, r: f64) -> f64 {
        0.5 * n as f64 * r * r * (std::f64::consts::TAU / n as f64).sin()
    }

    #[test]
    fn a_keyhole_ring_covers_the_ring_not_the_hole() {
        let pts = keyhole(32, 24);
        let tris = triangulate(&pts).unwrap();
        assert_eq!(tris.len(), pts.len() - 2);
        let want = polygon_area(32, 1.0) - polygon_area(24, 0.5);
        let got = triangulated_area(&pts, &tris);
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        // Nothing lies in the hole: the triangles' centroids are all in the ring.
        for t in &tris {
            let c = (pts[t[0]] + pts[t[1]] + pts[t[2]]) / 3.0;
            assert!(c.length() > 0.5 * (std::f64::consts::PI / 24.0).cos() - 1e-9);
        }
    }

    #[test]
    fn a_star_and_a_comb_keep_their_area_in_any_plane_and_winding() {
        let star: Vec<DVec3> = (0..20)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 20.0;
                let r = if k % 2 == 0 { 1.0 } else { 0.3 };
                DVec3::new(r * t.cos(), r * t.sin(), 0.0)
            })
            .collect();
        // A comb: five teeth of width 1 and height 3 on a base of height 1.
        let mut comb = vec![DVec3::new(0.0, 0.0, 0.0), DVec3::new(9.0, 0.0, 0.0)];
        for k in (0..5).rev() {
            let x = 2.0 * k as f64;
            comb.extend([DVec3::new(x + 1.0, 4.0, 0.0), DVec3::new(x, 4.0, 0.0)]);
            if k > 0 {
                comb.extend([DVec3::new(x, 1.0, 0.0), DVec3::new(x - 1.0, 1.0, 0.0)]);
            }
        }
        let shoelace = |p: &[DVec3]| {
            0.5 * (0..p.len())
                .map(|i| {
                    let (a, b) = (p[i], p[(i + 1) % p.len()]);
                    a.x * b.y - b.x * a.y
                })
                .sum::<f64>()
                .abs()
        };
        let tilt = crate::math::DMat3::from_euler(glam::EulerRot::XYZ, 0.7, -1.1, 0.3);
        for poly in [star, comb] {
            let want = shoelace(&poly);
            for reversed in [false, true] {
                let mut p: Vec<DVec3> = poly.iter().map(|&v| tilt * v).collect();
                if reversed {
                    p.reverse();
                }
                let tris = triangulate(&p).unwrap();
                assert_eq!(tris.len(), p.len() - 2);
                let got = triangulated_area(&p, &tris);
                assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
                // Every triangle winds as the face does.
                let n = newell_normal(&p);
                for t in &tris {
                    let [a, b, c] = t.map(|k| p[k]);
                    assert!((b - a).cross(c - a).dot(n) >= -1e-12);
                }
            }
        }
    }

    #[test]
    fn a_self_intersecting_face_still_ends_with_n_minus_2_triangles() {
        // A bow tie and a pentagram.
        let bow = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        let star: Vec<[f64; 2]> = (0..5)
            .map(|k| {
                let t = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                [t.cos(), t.sin()]
            })
            .collect();
        for poly in [bow.to_vec(), star] {
            let p: Vec<DVec3> = poly.iter().map(|c| DVec3::new(c[0], c[1], 0.0)).collect();
            assert_eq!(triangulate(&p).unwrap().len(), p.len() - 2);
        }
        // Collinear and degenerate input.
        let line: Vec<DVec3> = (0..6).map(|k| DVec3::new(k as f64, 0.0, 0.0)).collect();
        assert_eq!(triangulate(&line).unwrap().len(), 4);
    }
}
