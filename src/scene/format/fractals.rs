//! Decoders of the recursive fractal objects: `sphereflake`,
//! `menger-sponge`, `sierpinski` (rows in `primitives::PRIMITIVES`; keys in
//! `docs/scene-format.md`).

use std::sync::Arc;

use super::fields::Fields;
use super::primitives::{Context, ShapeDesc};
use super::Result;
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
