//! Point and directional lights (hard shadows) and area lights (soft
//! shadows from stratified samples).

use crate::math::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// Radiant intensity `color` at `position`, falling off with 1/r² when
    /// `falloff` is set.
    Point {
        position: DVec3,
        color: DVec3,
        falloff: bool,
    },
    /// Light travelling along `direction` (from the light toward the scene).
    Directional { direction: DVec3, color: DVec3 },
    /// A light of total intensity `color` spread over a sphere or a
    /// rectangle, seen from each shaded point as `samples` point lights.
    Area(AreaLight),
}

#[derive(Clone, Debug, PartialEq)]
pub struct AreaLight {
    pub shape: AreaShape,
    pub color: DVec3,
    pub falloff: bool,
    /// Shadow rays per shaded point: a k x k grid of strata, `k² = samples`.
    pub samples: u32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AreaShape {
    /// Seen from a point, a sphere is the disk through its center facing
    /// the point: that disk is sampled.
    Sphere { center: DVec3, radius: f64 },
    /// The parallelogram `center + s edge_u + t edge_v`, `s, t` in
    /// `[-1/2, 1/2]` (POV-Ray's `area_light <u>, <v>`).
    Rect {
        center: DVec3,
        edge_u: DVec3,
        edge_v: DVec3,
    },
}

impl AreaLight {
    /// The strata per side.
    pub fn grid(&self) -> u32 {
        (self.samples as f64).sqrt().round().max(1.0) as u32
    }

    /// The point of the light for the sample `(a, b)` in `[0, 1)²`, seen
    /// from `p`.
    pub fn point(&self, p: DVec3, a: f64, b: f64) -> DVec3 {
        match self.shape {
            AreaShape::Rect {
                center,
                edge_u,
                edge_v,
            } => center + (a - 0.5) * edge_u + (b - 0.5) * edge_v,
            AreaShape::Sphere { center, radius } => {
                let Some(w) = (center - p).try_normalize() else {
                    return center;
                };
                let (u, v) = w.any_orthonormal_pair();
                let (x, y) = concentric_disk(a, b);
                center + radius * (x * u + y * v)
            }
        }
    }
}

/// Shirley & Chiu's concentric map of `[0, 1)²` onto the unit disk: it
/// keeps strata compact, so a stratified square gives a stratified disk.
pub fn concentric_disk(a: f64, b: f64) -> (f64, f64) {
    let (x, y) = (2.0 * a - 1.0, 2.0 * b - 1.0);
    if x == 0.0 && y == 0.0 {
        return (0.0, 0.0);
    }
    let q = std::f64::consts::FRAC_PI_4;
    let (r, theta) = if x.abs() > y.abs() {
        (x, q * (y / x))
    } else {
        (y, 2.0 * q - q * (x / y))
    };
    (r * theta.cos(), r * theta.sin())
}
