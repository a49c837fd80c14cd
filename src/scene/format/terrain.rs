//! The decoder of `terrain` (row in `primitives::PRIMITIVES`; keys in
//! `docs/scene-format.md`). Heights are generated (or the DEM read) while
//! decoding, like the other shapes' data; `trace "mesh"` hands the grid's
//! triangles to the backend instead of the direct tracer.

use std::sync::Arc;

use super::fields::Fields;
use super::primitives::{Context, ShapeDesc};
use super::Result;
use crate::terrain::noise::Noise;
use crate::terrain::{HeightSource, Terrain, TerrainError, MAX_RESOLUTION};

/// The values of `generator`.
const GENERATORS: &[&str] = &["diamond-square", "value-fbm", "gradient-fbm"];

pub fn terrain(f: &Fields, cx: &Context) -> Result<ShapeDesc> {
    let extent = f.number("extent")?.unwrap_or(10.0);
    f.check("extent", extent > 0.0, "positive")?;
    let height = f.non_negative("height", 1.0)?;
    let source = match f.string("image")? {
        Some(rel) => {
            let dir = cx.src.dir_at(f.node.span.start);
            HeightSource::Png(dir.join(rel))
        }
        None => generator(f)?,
    };
    let mesh = match f.string("trace")?.unwrap_or("dda") {
        "dda" => false,
        "mesh" => true,
        other => {
            return Err(f.error(
                "trace",
                format!("`trace` must be \"dda\" or \"mesh\", found \"{other}\""),
            ))
        }
    };
    let grid = source.grid(extent, height).map_err(|e| {
        let key = match e {
            TerrainError::Resolution(_) | TerrainError::NotPowerOfTwo(_) => "resolution",
            TerrainError::NonFinite(_) => "height",
            _ => "image",
        };
        f.error(key, e.to_string())
    })?;
    Ok(if mesh {
        let mut triangles = grid.to_mesh("terrain");
        triangles
            .validate()
            .map_err(|e| f.error("terrain", format!("cannot mesh the terrain: {e}")))?;
        ShapeDesc::Triangles(Arc::new(triangles))
    } else {
        ShapeDesc::Shape(Arc::new(Terrain::new(grid)))
    })
}

fn generator(f: &Fields) -> Result<HeightSource> {
    let name = f.string("generator")?.unwrap_or("diamond-square");
    let resolution = f.integer("resolution", 1, MAX_RESOLUTION)?.unwrap_or(256);
    let seed = f.integer("seed", 0, u32::MAX)?.unwrap_or(0) as u64;
    let roughness = f.number("roughness")?.unwrap_or(0.8);
    f.check("roughness", (0.0..=2.0).contains(&roughness), "in 0..=2")?;
    let fbm = |noise| -> Result<HeightSource> {
        let octaves = f.integer("octaves", 1, 24)?.unwrap_or(8);
        let frequency = f.number("frequency")?.unwrap_or(4.0);
        f.check(
            "frequency",
            frequency > 0.0 && frequency <= 1e6,
            "in (0, 1e6]",
        )?;
        Ok(HeightSource::Fbm {
            noise,
            resolution,
            seed,
            roughness,
            octaves,
            frequency,
        })
    };
    match name {
        "diamond-square" => Ok(HeightSource::DiamondSquare {
            resolution,
            seed,
            roughness,
        }),
        "value-fbm" => fbm(Noise::Value),
        "gradient-fbm" => fbm(Noise::Gradient),
        other => Err(f.error(
            "generator",
            format!(
                "`generator` must be one of {}, found \"{other}\"",
                GENERATORS
                    .iter()
                    .map(|g| format!("\"{g}\""))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
    }
}
