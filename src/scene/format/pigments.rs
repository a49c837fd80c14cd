//! The decoder of a material's `pigment "kind" { ... }` (keys in
//! `docs/scene-format.md`).

use std::sync::Arc;

use super::fields::{Field, Fields};
use super::source::Source;
use super::Result;
use crate::implicit::parse;
use crate::math::DVec3;
use crate::scene::kdl::Node;
use crate::scene::pigment::{ColorMap, Image, ImageMap, Pattern, Pigment};

const KINDS: &str = "\"checker\", \"gradient\", \"image\" or \"expression\"";

pub fn decode<'a>(src: &'a Source<'a>, node: &'a Node<'a>) -> Result<Arc<Pigment>> {
    Fields::decode(src, node, |f| {
        let kind = f.argument(0, "kind")?;
        let pattern = match kind {
            "checker" => {
                let a = f.color("color-a")?.unwrap_or(DVec3::ONE);
                let b = f.color("color-b")?.unwrap_or(DVec3::splat(0.1));
                Pattern::Checker([a, b])
            }
            "gradient" => Pattern::Gradient {
                axis: f.direction("direction")?.unwrap_or(DVec3::Y),
                map: color_map(f)?,
            },
            "expression" => {
                let eq = f.string("equation")?;
                let eq = f.required("equation", eq)?;
                let params = f.params()?;
                let tape = parse::compile(eq, &params).map_err(|e| {
                    let at = f.string_start("equation", eq) + e.pos;
                    f.src.error(at, "equation", e.message)
                })?;
                Pattern::Expression {
                    tape,
                    map: color_map(f)?,
                }
            }
            "image" => {
                let file = f.string("file")?;
                let file = f.required("file", file)?;
                let dir = src.path.parent().unwrap_or(std::path::Path::new(""));
                let image = Image::load(&dir.join(file)).map_err(|e| f.error("file", e))?;
                let map = match f.string("map")?.unwrap_or("uv") {
                    "uv" => ImageMap::Uv,
                    "planar" => ImageMap::Planar,
                    "spherical" => ImageMap::Spherical,
                    other => {
                        return Err(f.error(
                            "map",
                            format!(
                            "`map` must be \"uv\", \"planar\" or \"spherical\", found \"{other}\""
                        ),
                        ))
                    }
                };
                Pattern::Image { image, map }
            }
            other => {
                return Err(f.error(
                    "pigment",
                    format!("unknown pigment `{other}`; expected {KINDS}"),
                ))
            }
        };
        let xf = super::instance::compose(f)?;
        let to_pattern = (!xf.is_identity()).then_some(crate::math::Transform {
            m: xf.inv,
            inv: xf.m,
        });
        Ok(Arc::new(Pigment {
            pattern,
            to_pattern,
        }))
    })
}

/// `color-map { stop v r g b; ... }`, stops in increasing `v`; default
/// black at 0 to white at 1.
fn color_map(f: &Fields) -> Result<ColorMap> {
    let Some(field) = f.field("color-map")? else {
        return Ok(ColorMap::default());
    };
    let Field::Child(node) = field else {
        return Err(f.error(
            "color-map",
            "write `color-map { stop 0 r g b; stop 1 r g b }` as a child node",
        ));
    };
    Fields::decode(f.src, node, |m| {
        let mut stops = Vec::new();
        for stop in m.all(["stop"]) {
            let [v, r, g, b] = stop.array::<4>(f.src, "stop")?;
            let at = |what: &str| f.src.error(stop.offset(), "stop", what.to_string());
            if r < 0.0 || g < 0.0 || b < 0.0 {
                return Err(at("`stop v r g b`: the color must be non-negative"));
            }
            if stops.last().is_some_and(|&(last, _)| v <= last) {
                return Err(at("`stop` values must increase"));
            }
            stops.push((v, DVec3::new(r, g, b)));
        }
        if stops.is_empty() {
            return Err(f.error("color-map", "`color-map` needs at least one `stop v r g b`"));
        }
        Ok(ColorMap { stops })
    })
}
