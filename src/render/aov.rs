//! Arbitrary output variables for comparisons and tests: primary-hit depth,
//! normal, object id, hit mask and work done, from one ray through each
//! pixel center.

use crate::accel::Accel;
use crate::math::DVec3;
use crate::scene::camera::CameraFrame;
use crate::scene::Scene;
use crate::world::Hit;

/// What an image shows; [`Aov::description`] says it for each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Aov {
    Color,
    Depth,
    Normal,
    Position,
    Error,
    Id,
    Hit,
    Cost,
}

impl Aov {
    pub const ALL: [Aov; 8] = [
        Aov::Color,
        Aov::Depth,
        Aov::Normal,
        Aov::Position,
        Aov::Error,
        Aov::Id,
        Aov::Hit,
        Aov::Cost,
    ];

    /// Whether an EXR without `--aov` holds it: every AOV but cost, which
    /// traces each pixel's ray a second time, unculled
    /// ([`crate::render::cost`]).
    pub fn in_default_exr(self) -> bool {
        self != Aov::Cost
    }

    pub fn name(self) -> &'static str {
        match self {
            Aov::Color => "color",
            Aov::Depth => "depth",
            Aov::Normal => "normal",
            Aov::Position => "position",
            Aov::Error => "error",
            Aov::Id => "id",
            Aov::Hit => "hit",
            Aov::Cost => "cost",
        }
    }

    /// One line on what the output shows.
    pub fn description(self) -> &'static str {
        match self {
            Aov::Color => "shaded image (the default)",
            Aov::Depth => {
                "primary-hit distance (in EXR: scene units; in PNG: near = white, far = black)"
            }
            Aov::Normal => "world-space unit normal facing the camera, mapped to n * 0.5 + 0.5",
            Aov::Position => "world-space hit point (EXR only)",
            Aov::Error => {
                "bound on the absolute error of the hit point per component, scene units (EXR only)"
            }
            Aov::Id => "a color per object (instance and geometry)",
            Aov::Hit => "white where a primary ray hits, black elsewhere",
            Aov::Cost => {
                "work along the ray: one unit per primitive whose box it enters plus its root-finder, interval, march and span steps (in EXR: the count; in PNG: heat, black = 0, white = the image's maximum)"
            }
        }
    }
}

impl std::fmt::Display for Aov {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Aov {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Aov::ALL.into_iter().find(|a| a.name() == s).ok_or_else(|| {
            format!("unknown AOV `{s}` (color, depth, normal, position, error, id, hit or cost)")
        })
    }
}

/// The primary hit through the center of pixel (x, y).
pub fn primary_hit(accel: &dyn Accel, frame: &CameraFrame, x: u32, y: u32) -> Option<Hit> {
    let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
    accel.intersect(&ray, 0.0, f64::INFINITY)
}

/// A stable, well-spread color for an id.
pub fn id_color(instance: u32, geometry: u32) -> DVec3 {
    let mut h = (instance as u64) << 32 | geometry as u64;
    h = (h ^ (h >> 33)).wrapping_mul(0xff51_afd7_ed55_8ccd);
    h = (h ^ (h >> 33)).wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    h ^= h >> 33;
    let c = |s: u32| 0.2 + 0.8 * ((h >> s) & 0xff) as f64 / 255.0;
    DVec3::new(c(0), c(8), c(16))
}

/// The display value of a non-color AOV for a pixel. Depth is returned raw
/// (t, or infinity on a miss) and normalised over the image afterwards;
/// position and error are returned raw (they have no display mapping: the
/// command line writes them to EXR only). Color and cost are not values of
/// one hit: the integrator shades the one, [`crate::render::cost`] counts
/// the other (both through [`crate::render::driver::render_window`]).
pub fn aov_value(
    aov: Aov,
    scene: &Scene,
    accel: &dyn Accel,
    frame: &CameraFrame,
    x: u32,
    y: u32,
) -> DVec3 {
    let ray = frame.ray(x as f64 + 0.5, y as f64 + 0.5);
    let hit = accel.intersect(&ray, 0.0, f64::INFINITY);
    match (aov, hit) {
        (Aov::Hit, h) => DVec3::splat(if h.is_some() { 1.0 } else { 0.0 }),
        (Aov::Depth, Some(h)) => DVec3::splat(h.t()),
        (Aov::Depth, None) => DVec3::splat(f64::INFINITY),
        (Aov::Normal, Some(h)) => scene.world.interaction(&ray, &h).n * 0.5 + 0.5,
        (Aov::Position, Some(h)) => scene.world.interaction(&ray, &h).p,
        (Aov::Error, Some(h)) => DVec3::splat(scene.world.interaction(&ray, &h).error),
        (Aov::Id, Some(h)) => id_color(h.prim.instance, h.prim.geometry),
        (_, None) => DVec3::ZERO,
        (Aov::Color, Some(_)) => unreachable!("color is shaded by the integrator"),
        (Aov::Cost, Some(_)) => unreachable!("cost is counted by render::cost"),
    }
}

/// Maps raw depths to [0, 1]: nearest hit white, farthest dark gray, misses black.
pub fn normalize_depth(pixels: &mut [DVec3]) {
    let finite = pixels.iter().map(|p| p.x).filter(|t| t.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| {
        (a.min(t), b.max(t))
    });
    for p in pixels.iter_mut() {
        let t = p.x;
        *p = if t.is_finite() {
            let s = if hi > lo { (t - lo) / (hi - lo) } else { 0.0 };
            DVec3::splat(1.0 - 0.8 * s)
        } else {
            DVec3::ZERO
        };
    }
}
