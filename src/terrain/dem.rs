//! A digital elevation model from a grayscale PNG (16-bit, or 8-bit):
//! sample value `v` of `max` becomes height `v / max * height`, column `i`
//! is x and row `j` is z. The size is read from the header and checked
//! before the pixels are decoded, so a huge file is refused without
//! allocating for it.

use std::path::Path;

use image::{DynamicImage, ImageReader};

use super::{HeightGrid, TerrainError, MAX_RESOLUTION};

pub fn read_png(path: &Path, extent: f64, height: f64) -> Result<HeightGrid, TerrainError> {
    let fail = |e: &dyn std::fmt::Display| TerrainError::Image {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let open = || {
        ImageReader::open(path)
            .map_err(|e| fail(&e))?
            .with_guessed_format()
            .map_err(|e| fail(&e))
    };
    let (width, rows) = open()?.into_dimensions().map_err(|e| fail(&e))?;
    let sides = 2..=MAX_RESOLUTION + 1;
    if !sides.contains(&width) || !sides.contains(&rows) {
        return Err(TerrainError::ImageSize {
            path: path.to_path_buf(),
            width,
            height: rows,
        });
    }
    let image = open()?.decode().map_err(|e| fail(&e))?;
    let samples: Vec<f64> = match image {
        DynamicImage::ImageLuma16(g) => g.into_raw().iter().map(|&v| v as f64 / 65535.0).collect(),
        DynamicImage::ImageLuma8(g) => g.into_raw().iter().map(|&v| v as f64 / 255.0).collect(),
        other => {
            return Err(TerrainError::ImageColor {
                path: path.to_path_buf(),
                color: format!("{:?}", other.color()),
            })
        }
    };
    let heights = samples.iter().map(|&s| (s * height) as f32).collect();
    HeightGrid::new(width as usize, rows as usize, heights, extent)
}
