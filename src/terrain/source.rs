//! Where a terrain's heights come from: a generator and its parameters, or
//! a DEM file. [`HeightSource::grid`] is a pure function of them.

use std::path::PathBuf;

use rayon::prelude::*;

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
        let square = |n: u32, h: Vec<f32>| {
            let side = n as usize + 1;
            HeightGrid::new(side, side, h, extent)
        };
        match *self {
            HeightSource::DiamondSquare {
                resolution,
                seed,
                roughness,
            } => {
                let h = diamond_square(resolution, seed, roughness, height)?;
                square(resolution, h.into_iter().map(|v| v as f32).collect())
            }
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
                // Rows in parallel: each height is a function of its point
                // alone, so the threads cannot change a bit of it.
                let mut h = vec![0.0f32; side * side];
                h.par_chunks_mut(side).enumerate().for_each(|(j, row)| {
                    for (i, out) in row.iter_mut().enumerate() {
                        let (x, z) = (i as f64 * step, j as f64 * step);
                        *out = (height * fbm(noise, seed, octaves, roughness, x, z)) as f32;
                    }
                });
                square(resolution, h)
            }
            HeightSource::Png(ref path) => super::dem::read_png(path, extent, height),
        }
    }
}
