//! Decoders of the fractal objects: `sphereflake`, `menger-sponge`,
//! `sierpinski`, `mandelbulb`, `julia` (rows in `primitives::PRIMITIVES`;
//! keys in `docs/scene-format.md`).

use std::sync::Arc;

use super::fields::Fields;
use super::primitives::{Context, ShapeDesc};
use super::Result;
use crate::fractal::distance::DistanceEstimated;
use crate::fractal::escape::{EscapeSet, Mandelbulb, QuaternionJulia};
use crate::fractal::{RecursiveFractal, Rule};
use crate::math::DVec3;

fn recursive(rule: Rule, f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let depth = f.integer("depth", 0, rule.max_depth())?.unwrap_or(3);
    let center = f.vec3("center")?.unwrap_or(DVec3::ZERO);
    let size = f.number("size")?.unwrap_or(1.0);
    f.check("size", size > 0.0, "positive")?;
    let full_depth = f.boolean("full-depth")?.unwrap_or(false);
    let levels = match f.strings("level-materials")? {
        None => Vec::new(),
        Some(names) => names
            .into_iter()
            .map(|name| {
                cx.materials.get(name).map(Some).ok_or_else(|| {
                    f.error(
                        "level-materials",
                        format!("unknown material `{name}` in `level-materials`"),
                    )
                })
            })
            .collect::<Result<Vec<_>>>()?,
    };
    let mut shape = RecursiveFractal::new(rule, depth, center, size).with_level_materials(levels);
    if !full_depth {
        shape = shape.with_pixel_angle(cx.pixel_angle);
    }
    Ok(ShapeDesc::Shape(Arc::new(shape)))
}

pub fn sphereflake(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    recursive(Rule::Sphereflake, f, cx)
}

pub fn menger_sponge(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    recursive(Rule::Menger, f, cx)
}

pub fn sierpinski(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    recursive(Rule::Sierpinski, f, cx)
}

/// Most iterations of an escape-time set.
pub const MAX_ITERATIONS: u32 = 64;

fn distance_estimated<S: EscapeSet + 'static>(
    set: S,
    f: &Fields,
    cx: &Context,
) -> Result<ShapeDesc> {
    let tolerance = f.number("tolerance")?.unwrap_or(1e-5);
    f.check("tolerance", tolerance > 0.0 && tolerance < 1.0, "in (0, 1)")?;
    let mut shape = DistanceEstimated::new(set, tolerance);
    if !f.boolean("full-detail")?.unwrap_or(false) {
        shape = shape.with_pixel_angle(cx.pixel_angle);
    }
    Ok(ShapeDesc::Shape(Arc::new(shape)))
}

pub fn mandelbulb(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let power = f.number("power")?.unwrap_or(8.0);
    f.check("power", (2.0..=16.0).contains(&power), "in [2, 16]")?;
    let iterations = f.integer("iterations", 1, MAX_ITERATIONS)?.unwrap_or(12);
    distance_estimated(Mandelbulb { power, iterations }, f, cx)
}

pub fn julia(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let c = f.array::<4>("c")?.unwrap_or([-0.2, 0.8, 0.0, 0.0]);
    f.check(
        "c",
        c.iter().map(|v| v * v).sum::<f64>() <= 16.0,
        "of length at most 4",
    )?;
    let iterations = f.integer("iterations", 1, MAX_ITERATIONS)?.unwrap_or(12);
    let slice = f.number("slice")?.unwrap_or(0.0);
    f.check("slice", slice.abs() <= 2.0, "in [-2, 2]")?;
    distance_estimated(
        QuaternionJulia {
            c,
            iterations,
            slice,
        },
        f,
        cx,
    )
}
