//! The film: a linear-RGB pixel buffer, its 8-bit sRGB encoding and an
//! atomic PNG writer (a temp file in the target directory, renamed into place,
//! so an output file is never left half-written).

use std::io::BufWriter;
use std::path::Path;

use image::codecs::png::PngEncoder;
use image::{ExtendedColorType, ImageEncoder};

use crate::math::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    /// Row-major, top row first.
    pub pixels: Vec<DVec3>,
    /// Whether `pixels` are linear radiance (encoded to sRGB on output) or
    /// already display values (AOVs).
    pub linear: bool,
}

/// The sRGB transfer function (IEC 61966-2-1).
pub fn linear_to_srgb(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

#[derive(Debug, thiserror::Error)]
pub enum FilmError {
    #[error("cannot write {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("cannot encode {path}: {source}")]
    Encode {
        path: String,
        source: image::ImageError,
    },
}

impl Film {
    pub fn new(width: u32, height: u32, linear: bool) -> Self {
        Self {
            width,
            height,
            pixels: vec![DVec3::ZERO; width as usize * height as usize],
            linear,
        }
    }

    pub fn get(&self, x: u32, y: u32) -> DVec3 {
        self.pixels[(y * self.width + x) as usize]
    }

    /// 8-bit RGB bytes, sRGB-encoded if the film is linear.
    pub fn to_rgb8(&self) -> Vec<u8> {
        let encode = |v: f64| -> u8 {
            let v = if self.linear {
                linear_to_srgb(v)
            } else {
                v.clamp(0.0, 1.0)
            };
            (v * 255.0 + 0.5) as u8
        };
        self.pixels
            .iter()
            .flat_map(|p| [encode(p.x), encode(p.y), encode(p.z)])
            .collect()
    }

    /// Writes a PNG atomically: encode into a temporary file beside the
    /// target, then rename it over the target.
    pub fn write_png(&self, path: &Path) -> Result<(), FilmError> {
        let shown = path.display().to_string();
        let io = |source| FilmError::Io {
            path: shown.clone(),
            source,
        };
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let tmp = tempfile::Builder::new()
            .prefix(".rootray-")
            .suffix(".png.tmp")
            .tempfile_in(dir)
            .map_err(io)?;
        {
            let mut w = BufWriter::new(tmp.as_file());
            PngEncoder::new(&mut w)
                .write_image(
                    &self.to_rgb8(),
                    self.width,
                    self.height,
                    ExtendedColorType::Rgb8,
                )
                .map_err(|source| FilmError::Encode {
                    path: shown.clone(),
                    source,
                })?;
            std::io::Write::flush(&mut w).map_err(io)?;
        }
        tmp.as_file().sync_all().map_err(io)?;
        tmp.persist(path).map_err(|e| io(e.error))?;
        Ok(())
    }
}
