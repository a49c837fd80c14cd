//! Where a terrain's heights come from: a generator and its parameters, or
//! a DEM file. [`HeightSource::grid`] is a pure function of them.

use std::path::PathBuf;

use super::diamond_square::diamond_square;
use super::noise::{fbm, Noise};
use super::{HeightGrid, TerrainError, MAX_RESOLUTION};

#[derive(Clone, Debug, PartialEq)]
pub enum HeightSource {
    /// Midpoint displacement; `resolution` cells per side, a power of two.
    DiamondSquare {
        resolution: u32,
        seed: u64,
        roughness: f64,
    },
    /// fBm of `noise` with `octaves`, the first of `frequency` lattice cells
    /// across the grid.
    Fbm {
        noise: Noise,
        resolution: u32,
        seed: u64,
        roughness: f64,
        octaves: u32,
        frequency: f64,
    },
    /// A grayscale PNG, one sample per vertex.
    Png(PathBuf),
}

impl HeightSource {
    /// The grid of this source, `extent` wide in x, heights scaled to
    /// `[-height, height]` (generators, about) or `[0, height]` (a DEM).
    pub fn grid(&self, extent: f64, height: f64) -> Result<HeightGrid, TerrainError> {
        let square = |n: u32, h: Vec<f64>| {
            let side = n as usize + 1;
            HeightGrid::new(
                side,
                side,
                h.into_iter().map(|v| v as f32).collect(),
                extent,
            )
        };
        match *self {
            HeightSource::DiamondSquare {
                resolution,
                seed,
                roughness,
            } => square(
                resolution,
                diamond_square(resolution, seed, roughness, height)?,
            ),
            HeightSource::Fbm {
                noise,
                resolution,
                seed,
                roughness,
                octaves,
                frequency,
            } => {
                if resolution == 0 || resolution > MAX_RESOLUTION {
                    return Err(TerrainError::Resolution(resolution));
                }
                let side = resolution as usize + 1;
                // Lattice units per cell; the product with the index is one
                // rounding, the same everywhere.
                let step = frequency / resolution as f64;
                let mut h = Vec::with_capacity(side * side);
                for j in 0..side {
                    for i in 0..side {
                        let (x, z) = (i as f64 * step, j as f64 * step);
                        h.push(height * fbm(noise, seed, octaves, roughness, x, z));
                    }
                }
                square(resolution, h)
            }
            HeightSource::Png(ref path) => super::dem::read_png(path, extent, height),
        }
    }
}
