//! The plant grammar: a parametric, bracketed L-system evaluated directly
//! (Prusinkiewicz & Lindenmayer, "The Algorithmic Beauty of Plants", ch. 2).
//! An axis `A(l, r, k)` of length `l`, base radius `r` and level `k` is
//! drawn as a bent tube and rewrites into children
//! `[+(θ) /(φ_j) A(l·ρ·s(t_j), r(t_j)·ρ_r, k+1)]` at positions `t_j` along
//! it, `φ_j` stepping by the golden angle so children never stack; at the
//! species' depth an axis is a twig and carries leaves instead. Each piece
//! of an axis bends toward ±y by the species' tropism (the book's `T`
//! vector), which makes conifer branches droop and shrub stems turn up.
//!
//! The grammar yields a skeleton (tubes and twigs); [`super::mesh`] turns it
//! into triangles.

use crate::math::{DQuat, DVec3};

use super::species::{Habit, Species};
use super::stream::Stream;

/// The golden angle in degrees: successive children turn by it, the most
/// irrational fraction of a turn (phyllotaxis).
pub const GOLDEN_ANGLE: f64 = 137.507_764_050_037_85;

/// One axis as a polyline with a radius at each point.
#[derive(Clone, Debug)]
pub struct Tube {
    pub points: Vec<DVec3>,
    pub radii: Vec<f64>,
    pub level: u32,
}

impl Tube {
    pub fn length(&self) -> f64 {
        self.points.windows(2).map(|w| w[0].distance(w[1])).sum()
    }

    /// Point and unit direction at the fraction `t` of the length.
    pub fn at(&self, t: f64) -> (DVec3, DVec3, f64) {
        let n = self.points.len() - 1;
        let x = (t.clamp(0.0, 1.0) * n as f64).min(n as f64 - 1e-9);
        let k = x as usize;
        let f = x - k as f64;
        let (a, b) = (self.points[k], self.points[k + 1]);
        let r = self.radii[k] + (self.radii[k + 1] - self.radii[k]) * f;
        (a.lerp(b, f), (b - a).normalize(), r)
    }
}

/// A plant's skeleton: every axis, and which of them carry leaves.
#[derive(Clone, Debug, Default)]
pub struct Skeleton {
    pub tubes: Vec<Tube>,
    pub twigs: Vec<usize>,
}

/// A unit vector perpendicular to `d`.
pub fn perpendicular(d: DVec3) -> DVec3 {
    let other = if d.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    d.cross(other).normalize()
}

/// `d` turned by `angle` degrees away from itself, toward the side at
/// azimuth `azimuth` degrees about it.
pub fn turn(d: DVec3, azimuth: f64, angle: f64) -> DVec3 {
    let side = DQuat::from_axis_angle(d, azimuth.to_radians()) * perpendicular(d);
    let axis = d.cross(side).normalize();
    (DQuat::from_axis_angle(axis, angle.to_radians()) * d).normalize()
}

/// Evaluates the grammar of `sp` with the random choices of `rng`.
pub fn grow(sp: &Species, rng: &mut Stream) -> Skeleton {
    let mut sk = Skeleton::default();
    // The base sits below the ground so that a plant on a slope has no gap
    // under its downhill side.
    let sink = DVec3::new(0.0, -(2.0 * sp.radius + 0.05), 0.0);
    let spin = rng.range(0.0, 360.0);
    for s in 0..sp.stems {
        let azimuth = spin + s as f64 * GOLDEN_ANGLE;
        let angle = sp.stem_angle * rng.range(0.7, 1.0);
        let dir = turn(DVec3::Y, azimuth, angle);
        let length = sp.height * rng.range(0.8, 1.0);
        let base = if sp.stems == 1 { sink } else { sink * 0.3 };
        axis(sp, rng, &mut sk, base, dir, length, sp.radius, 0);
    }
    sk
}

/// Child length along a parent at `t`: conifer whorls shrink toward the
/// top (the cone), other children keep the ratio's length.
fn child_scale(sp: &Species, level: u32, t: f64) -> f64 {
    match (sp.habit, level) {
        (Habit::Conifer, 0) => 1.25 * (1.0 - t) + 0.08,
        _ => 1.0,
    }
}

#[allow(clippy::too_many_arguments)]
fn axis(
    sp: &Species,
    rng: &mut Stream,
    sk: &mut Skeleton,
    base: DVec3,
    dir: DVec3,
    length: f64,
    radius: f64,
    level: u32,
) {
    let segments = sp.segments.max(1) as usize;
    let step = length / segments as f64;
    let mut points = vec![base];
    let mut d = dir;
    for _ in 0..segments {
        // Tropism and a small random wiggle per piece.
        let wiggle = DVec3::new(rng.range(-1.0, 1.0), 0.0, rng.range(-1.0, 1.0)) * 0.06;
        d = (d + DVec3::Y * (sp.tropism * step) + wiggle).normalize();
        points.push(*points.last().unwrap() + d * step);
    }
    // Taper to a third of the base radius at the tip.
    let radii = (0..=segments)
        .map(|k| radius * (1.0 - 0.67 * k as f64 / segments as f64))
        .collect();
    let tube = Tube {
        points,
        radii,
        level,
    };
    let index = sk.tubes.len();
    sk.tubes.push(tube);
    if level >= sp.depth {
        sk.twigs.push(index);
        return;
    }
    let n = sp.children[level as usize];
    let spin = rng.range(0.0, 360.0);
    for j in 0..n {
        let t =
            sp.first_child + (1.0 - sp.first_child) * (j as f64 + rng.range(0.2, 0.8)) / n as f64;
        let (p, pd, r) = sk.tubes[index].at(t);
        let azimuth = spin + j as f64 * GOLDEN_ANGLE;
        let angle = sp.branch_angle * rng.range(0.8, 1.15);
        let cd = turn(pd, azimuth, angle);
        let cl = length * sp.length_ratio * child_scale(sp, level, t) * rng.range(0.85, 1.1);
        let cr = (r * sp.radius_ratio).max(0.002);
        axis(sp, rng, sk, p, cd, cl, cr, level + 1);
    }
}
