//! The film: a linear-RGB pixel buffer, its 8- and 16-bit sRGB encodings and
//! its PNG and JPEG files, written through [`crate::render::output`]
//! (atomic, and only over a regular file).

use std::path::Path;

use image::codecs::jpeg::JpegEncoder;
use image::{ExtendedColorType, ImageEncoder};

use crate::math::DVec3;
use crate::render::metadata::ImageInfo;
use crate::render::output::{write_atomic, OutputError};
use crate::render::png::{PngError, PngImage};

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
#[inline]
pub fn linear_to_srgb(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// The 8-bit sRGB code of a linear value: `round(255 linear_to_srgb(v))`.
#[inline]
fn srgb8_exact(v: f64) -> u8 {
    (linear_to_srgb(v) * 255.0 + 0.5) as u8
}

/// The smallest f64 at which each 8-bit code `1..=255` of [`srgb8_exact`]
/// begins, computed once by bisection on the f64 bit patterns of `[0, 1]`
/// (the code is a non-decreasing step function of `v`).
fn srgb8_steps() -> &'static [f64; 255] {
    static STEPS: std::sync::OnceLock<[f64; 255]> = std::sync::OnceLock::new();
    STEPS.get_or_init(|| {
        std::array::from_fn(|k| {
            let code = k as u8 + 1;
            let (mut lo, mut hi) = (0u64, 1f64.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if srgb8_exact(f64::from_bits(mid)) >= code {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            f64::from_bits(lo)
        })
    })
}

/// [`srgb8_exact`] without a `pow` per channel: the number of code steps at
/// or below `v` (same bytes, test `srgb_table_matches_the_formula`; NaN
/// compares false everywhere and gets code 0, as the formula gives it).
#[inline]
fn srgb8(v: f64) -> u8 {
    srgb8_steps().partition_point(|&s| s <= v) as u8
}

#[derive(Debug, thiserror::Error)]
pub enum FilmError {
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Format(#[from] crate::render::format::FormatError),
    #[error("cannot encode {path}: {source}")]
    Encode {
        path: String,
        source: image::ImageError,
    },
    #[error("cannot encode {path}: {source}")]
    Png { path: String, source: PngError },
    #[error("cannot encode {path}: {source}")]
    Exr {
        path: String,
        source: crate::render::exr::ExrError,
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

    /// A film of the given row-major pixels (`width * height` of them).
    pub fn from_pixels(width: u32, height: u32, linear: bool, pixels: Vec<DVec3>) -> Self {
        assert_eq!(pixels.len(), width as usize * height as usize);
        Self {
            width,
            height,
            pixels,
            linear,
        }
    }

    pub fn get(&self, x: u32, y: u32) -> DVec3 {
        self.pixels[(y * self.width + x) as usize]
    }

    /// 8-bit RGB bytes, sRGB-encoded if the film is linear.
    pub fn to_rgb8(&self) -> Vec<u8> {
        let encode = |v: f64| -> u8 {
            if self.linear {
                srgb8(v)
            } else {
                (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
            }
        };
        self.pixels
            .iter()
            .flat_map(|p| [encode(p.x), encode(p.y), encode(p.z)])
            .collect()
    }

    /// 16-bit RGB samples, big-endian as PNG stores them, sRGB-encoded if
    /// the film is linear.
    pub fn to_rgb16_be(&self) -> Vec<u8> {
        let encode = |v: f64| -> [u8; 2] {
            let v = if self.linear {
                linear_to_srgb(v)
            } else {
                v.clamp(0.0, 1.0)
            };
            ((v * 65535.0 + 0.5) as u16).to_be_bytes()
        };
        self.pixels
            .iter()
            .flat_map(|p| [encode(p.x), encode(p.y), encode(p.z)])
            .flatten()
            .collect()
    }

    /// The PNG of the film at 8 or 16 `bits`, with `info` as text chunks.
    pub fn png_image(&self, bits: u8, info: Option<&ImageInfo>) -> PngImage {
        PngImage {
            width: self.width,
            height: self.height,
            bits,
            data: if bits == 16 {
                self.to_rgb16_be()
            } else {
                self.to_rgb8()
            },
            text: info.map_or_else(Vec::new, |i| {
                i.entries()
                    .into_iter()
                    .map(|(k, v)| (k.to_string(), v))
                    .collect()
            }),
        }
    }

    /// The PNG file's bytes; `path` names the target in errors.
    pub fn encode_png(
        &self,
        bits: u8,
        info: Option<&ImageInfo>,
        path: &Path,
    ) -> Result<Vec<u8>, FilmError> {
        self.png_image(bits, info)
            .encode()
            .map_err(|source| FilmError::Png {
                path: path.display().to_string(),
                source,
            })
    }

    /// An 8-bit JPEG file's bytes at quality 95.
    pub fn encode_jpeg(&self, path: &Path) -> Result<Vec<u8>, FilmError> {
        let mut out = Vec::new();
        JpegEncoder::new_with_quality(&mut out, 95)
            .write_image(
                &self.to_rgb8(),
                self.width,
                self.height,
                ExtendedColorType::Rgb8,
            )
            .map_err(|source| FilmError::Encode {
                path: path.display().to_string(),
                source,
            })?;
        Ok(out)
    }

    /// Writes an 8-bit PNG without metadata: encoded in memory first, so the
    /// temporary file beside the target lives only for the write (see
    /// [`write_atomic`]).
    pub fn write_png(&self, path: &Path) -> Result<(), FilmError> {
        write_atomic(path, &self.encode_png(8, None, path)?)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table gives the formula's byte at every step and its neighbours,
    /// on a dense sweep of `[0, 1]` and on values outside it.
    #[test]
    fn srgb_table_matches_the_formula() {
        let mut values = vec![
            f64::NAN,
            f64::NEG_INFINITY,
            f64::INFINITY,
            -1.0,
            -0.0,
            0.0,
            f64::MIN_POSITIVE,
            1.0,
            1.0 + f64::EPSILON,
            7.5,
        ];
        values.extend((0..=1_000_000u32).map(|k| k as f64 / 1e6));
        for &s in srgb8_steps() {
            values.extend([s.next_down(), s, s.next_up()]);
        }
        for v in values {
            assert_eq!(srgb8(v), srgb8_exact(v), "{v:e}");
        }
        // Every code occurs, in order.
        assert!(srgb8_steps().windows(2).all(|w| w[0] < w[1]));
    }
}
