//! From skeleton to triangles: every axis a tapered tube (rings of vertices
//! joined by quads, closed by a cone at the tip), every leaf a rhombus of
//! two triangles. Wood carries smooth normals (the ring's radial direction);
//! leaves are flat and thin, and shade on both sides.
//!
//! The rings follow the axis by parallel transport (each ring's frame is the
//! previous one with its component along the new tangent removed), so a
//! bent tube does not twist.

use std::fmt::Write as _;

use crate::math::DVec3;

use super::grow::{perpendicular, turn, Skeleton, Tube, GOLDEN_ANGLE};
use super::species::Species;
use super::stream::Stream;

/// Triangles with optional per-vertex normals.
#[derive(Clone, Debug, Default)]
pub struct MeshBuf {
    pub positions: Vec<DVec3>,
    pub normals: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

impl MeshBuf {
    fn vertex(&mut self, p: DVec3, n: Option<DVec3>) -> u32 {
        self.positions.push(p);
        if let Some(n) = n {
            self.normals.push(n);
        }
        (self.positions.len() - 1) as u32
    }

    /// Wavefront OBJ text: positions at 0.1 mm, normals (when every vertex
    /// has one) at 1e-3, 1-based faces. Fixed-point output makes the bytes
    /// a function of the geometry alone.
    pub fn to_obj(&self, name: &str) -> String {
        let with_normals = self.normals.len() == self.positions.len();
        let mut s = String::with_capacity(self.positions.len() * 60 + self.triangles.len() * 30);
        let _ = writeln!(s, "# {name}: {} triangles", self.triangles.len());
        let _ = writeln!(s, "o {name}");
        for p in &self.positions {
            let _ = writeln!(s, "v {:.4} {:.4} {:.4}", p.x, p.y, p.z);
        }
        if with_normals {
            for n in &self.normals {
                let _ = writeln!(s, "vn {:.3} {:.3} {:.3}", n.x, n.y, n.z);
            }
        }
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| i + 1);
            if with_normals {
                let _ = writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}");
            } else {
                let _ = writeln!(s, "f {a} {b} {c}");
            }
        }
        s
    }
}

/// Sides of a tube at `level`: thinner branches get fewer.
fn sides_at(sp: &Species, level: u32) -> u32 {
    sp.sides.saturating_sub(2 * level).max(3)
}

/// Triangles of one tube: two per side per piece, one per side for the tip.
pub fn tube_triangles(sides: u32, pieces: usize) -> u64 {
    sides as u64 * (2 * pieces as u64 + 1)
}

/// The wood of a skeleton.
pub fn wood(sp: &Species, sk: &Skeleton) -> MeshBuf {
    let mut m = MeshBuf::default();
    for tube in &sk.tubes {
        add_tube(&mut m, tube, sides_at(sp, tube.level));
    }
    m
}

fn add_tube(m: &mut MeshBuf, tube: &Tube, sides: u32) {
    let n = tube.points.len();
    let tangent = |k: usize| {
        let a = tube.points[k.saturating_sub(1)];
        let b = tube.points[(k + 1).min(n - 1)];
        (b - a).normalize()
    };
    let mut u = perpendicular(tangent(0));
    let mut rings = Vec::with_capacity(n);
    for k in 0..n {
        let t = tangent(k);
        u = (u - t * u.dot(t)).normalize();
        let v = t.cross(u);
        let first = m.positions.len() as u32;
        for s in 0..sides {
            let a = std::f64::consts::TAU * s as f64 / sides as f64;
            let radial = u * a.cos() + v * a.sin();
            m.vertex(tube.points[k] + radial * tube.radii[k], Some(radial));
        }
        rings.push(first);
    }
    for k in 0..n - 1 {
        let (r0, r1) = (rings[k], rings[k + 1]);
        for s in 0..sides {
            let s1 = (s + 1) % sides;
            m.triangles.push([r0 + s, r0 + s1, r1 + s1]);
            m.triangles.push([r0 + s, r1 + s1, r1 + s]);
        }
    }
    let t = tangent(n - 1);
    let tip = m.vertex(tube.points[n - 1] + t * tube.radii[n - 1] * 2.0, Some(t));
    let last = rings[n - 1];
    for s in 0..sides {
        m.triangles.push([last + s, last + (s + 1) % sides, tip]);
    }
}

/// Wood triangles of a skeleton without building them.
pub fn wood_triangles(sp: &Species, sk: &Skeleton) -> u64 {
    sk.tubes
        .iter()
        .map(|t| tube_triangles(sides_at(sp, t.level), t.points.len() - 1))
        .sum()
}

/// `count` leaves spread evenly by length over the twigs, each a rhombus
/// from its stalk point out along a direction turned `leaf_angle` from the
/// twig (successive leaves stepping round by the golden angle), drooping a
/// little, each up to 1.2 leaf lengths out from the twig.
pub fn leaves(sp: &Species, sk: &Skeleton, count: u64, rng: &mut Stream) -> MeshBuf {
    let mut m = MeshBuf::default();
    let lengths: Vec<f64> = sk.twigs.iter().map(|&i| sk.tubes[i].length()).collect();
    let total: f64 = lengths.iter().sum();
    if count == 0 || total <= 0.0 {
        return m;
    }
    let (mut twig, mut before) = (0, 0.0);
    for k in 0..count {
        let s = total * (k as f64 + rng.range(0.0, 1.0)) / count as f64;
        while twig + 1 < lengths.len() && s > before + lengths[twig] {
            before += lengths[twig];
            twig += 1;
        }
        let tube = &sk.tubes[sk.twigs[twig]];
        let t = ((s - before) / lengths[twig]).clamp(0.0, 1.0);
        let (p, d, _) = tube.at(t);
        // Leaves stand off the twig on short stalks, so a crown is a volume
        // of foliage rather than leaves lined up on sticks.
        let stalk = turn(d, rng.range(0.0, 360.0), 90.0) * (sp.leaf_length * rng.range(0.0, 1.2));
        let p = p + stalk;
        let azimuth = k as f64 * GOLDEN_ANGLE + rng.range(-20.0, 20.0);
        let a =
            (turn(d, azimuth, sp.leaf_angle * rng.range(0.8, 1.2)) - DVec3::Y * 0.25).normalize();
        let side = a.cross(d);
        let side = if side.length_squared() > 1e-8 {
            side.normalize()
        } else {
            perpendicular(a)
        };
        let size = rng.range(0.75, 1.25);
        let (l, w) = (sp.leaf_length * size, 0.5 * sp.leaf_width * size);
        let q = [
            p,
            p + a * (0.4 * l) + side * w,
            p + a * l,
            p + a * (0.4 * l) - side * w,
        ];
        let first = m.positions.len() as u32;
        for v in q {
            m.vertex(v, None);
        }
        m.triangles.push([first, first + 1, first + 2]);
        m.triangles.push([first, first + 2, first + 3]);
    }
    m
}
