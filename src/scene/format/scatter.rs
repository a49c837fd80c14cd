//! `scatter "object" { on "ground"; count n; spacing d; ... }`: instances of
//! an object standing on the surface of another (a terrain, or any shape),
//! at a seeded Poisson-disk set of positions.
//!
//! Candidates are drawn uniformly over the area (dart throwing, `count × 30`
//! darts at most) and kept when no kept one lies within `spacing` (a grid of
//! cells `spacing / √2` wide holds at most one point each, so a check looks
//! at 5×5 cells). A candidate stands where a vertical ray from above the
//! ground's box meets the ground first; it is kept only where the ground's
//! slope (the normal's angle from +y) is at most `max-slope` and the height
//! lies in `altitude`. Positions are in the frame `scatter` is written in,
//! the same as the ground's when both are at the top level or in one
//! object. The darts come from SplitMix64 of the seed and the dart's index,
//! so a seed gives the same forest on every machine.

use std::sync::Arc;

use super::fields::Fields;
use super::instance::{placement, ArrayDesc, MAX_ARRAY};
use super::materials::Materials;
use super::source::Source;
use super::Result;
use crate::math::hash::{signed_unit, splitmix64};
use crate::math::{Aabb, DVec3, Ray, Transform};
use crate::scene::kdl::Node;
use crate::shapes::Shape;
use crate::world::Affine32;

/// Darts thrown per requested instance before giving up on filling it.
const DARTS_PER_INSTANCE: u64 = 30;

/// Most grid cells the spacing may ask for over the area.
const MAX_CELLS: f64 = 1e8;

/// The ground a scatter stands on: its shapes and their box.
pub struct Ground {
    pub shapes: Vec<Arc<dyn Shape>>,
    pub bounds: Aabb,
}

pub fn decode<'a>(
    src: &'a Source<'a>,
    materials: &Materials,
    node: &'a Node<'a>,
    ground: &dyn Fn(&str) -> std::result::Result<Ground, String>,
) -> Result<ArrayDesc<'a>> {
    Fields::decode(src, node, |f| {
        let base = placement(f, materials)?;
        let on = f.required("on", f.string("on")?)?;
        let ground = ground(on).map_err(|e| f.error("on", e))?;
        let count = f.integer("count", 1, MAX_ARRAY as u32)?;
        let count = f.required("count", count)? as u64;
        let spacing = f.required("spacing", f.number("spacing")?)?;
        f.check("spacing", spacing > 0.0, "positive")?;
        let seed = f.integer("seed", 0, u32::MAX)?.unwrap_or(0) as u64;
        let b = ground.bounds;
        let [x0, z0, x1, z1] = f
            .array::<4>("area")?
            .unwrap_or([b.min.x, b.min.z, b.max.x, b.max.z]);
        f.check(
            "area",
            x0 < x1 && z0 < z1,
            "x0 z0 x1 z1 with x0 < x1 and z0 < z1",
        )?;
        let max_slope = f.number("max-slope")?.unwrap_or(90.0);
        f.check(
            "max-slope",
            (0.0..=90.0).contains(&max_slope),
            "in [0, 90] degrees",
        )?;
        let [lo, hi] = f
            .array::<2>("altitude")?
            .unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
        f.check("altitude", lo <= hi, "two numbers, low <= high")?;
        let [s0, s1] = f.array::<2>("scale-range")?.unwrap_or([1.0, 1.0]);
        f.check(
            "scale-range",
            s0 > 0.0 && s0 <= s1,
            "two numbers, 0 < low <= high",
        )?;
        let spin = f.boolean("random-rotate-y")?.unwrap_or(false);
        let cell = spacing / 2f64.sqrt();
        let (nx, nz) = (((x1 - x0) / cell).ceil(), ((z1 - z0) / cell).ceil());
        if nx * nz > MAX_CELLS {
            return Err(f.error(
                "spacing",
                format!("`spacing` {spacing} over the area needs {:e} grid cells; at most {MAX_CELLS:e}", nx * nz),
            ));
        }
        let (nx, nz) = (nx as usize, nz as usize);
        let mut grid: Vec<Option<DVec3>> = vec![None; nx * nz];
        let cos_max = max_slope.to_radians().cos();
        let top = b.max.y + 1.0 + b.max.y.abs() * 1e-9;
        let mut transforms = Vec::new();
        for dart in 0..count * DARTS_PER_INSTANCE {
            if transforms.len() as u64 == count {
                break;
            }
            let h = splitmix64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ splitmix64(dart));
            let u = 0.5 * (signed_unit(h) + 1.0);
            let v = 0.5 * (signed_unit(splitmix64(h ^ 1)) + 1.0);
            let (x, z) = (x0 + u * (x1 - x0), z0 + v * (z1 - z0));
            let (ci, cj) = (
                (((x - x0) / cell) as usize).min(nx - 1),
                (((z - z0) / cell) as usize).min(nz - 1),
            );
            let crowded = (ci.saturating_sub(2)..=(ci + 2).min(nx - 1)).any(|i| {
                (cj.saturating_sub(2)..=(cj + 2).min(nz - 1))
                    .any(|j| grid[j * nx + i].is_some_and(|p| (p.x - x).hypot(p.z - z) < spacing))
            });
            if crowded {
                continue;
            }
            let ray = Ray::new(DVec3::new(x, top, z), DVec3::NEG_Y);
            let Some(hit) = ground
                .shapes
                .iter()
                .filter_map(|s| s.intersect(&ray, 0.0, f64::INFINITY))
                .min_by(|a, b| a.t.total_cmp(&b.t))
            else {
                continue;
            };
            let p = ray.at(hit.t);
            let n = hit.normal.normalize();
            let steep = n.y.is_nan() || n.y.abs() < cos_max - 1e-12;
            if steep || p.y < lo || p.y > hi {
                continue;
            }
            grid[cj * nx + ci] = Some(p);
            let mut t = base.transform;
            let s = s0 + (s1 - s0) * 0.5 * (signed_unit(splitmix64(h ^ 2)) + 1.0);
            if s != 1.0 {
                t = Transform::scale(DVec3::splat(s))
                    .unwrap_or_default()
                    .then(&t);
            }
            if spin {
                let deg = 180.0 * signed_unit(splitmix64(h ^ 3));
                t = Transform::rotate(DVec3::Y, deg)
                    .unwrap_or_default()
                    .then(&t);
            }
            transforms.push(Transform::translate(p).then(&t));
        }
        Ok(ArrayDesc {
            object: base.object,
            placements: transforms.iter().map(Affine32::from_transform).collect(),
            material: base.material,
        })
    })
}
