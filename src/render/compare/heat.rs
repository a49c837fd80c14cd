//! The false-colour picture of a [`Difference`]: a pixel within the
//! tolerance is the first image's brightness, dimmed to a quarter so the
//! scene stays recognisable without competing; a pixel beyond it is coloured
//! by its error over the largest error, blue (just beyond) through cyan,
//! green and yellow to red (the largest).

use std::path::Path;

use image::codecs::png::PngEncoder;
use image::{ExtendedColorType, ImageEncoder};

use super::{CompareError, Difference, Layer};
use crate::render::output::write_atomic;

/// The ramp's stops, evenly spaced over `[0, 1]`.
const RAMP: [[f64; 3]; 5] = [
    [0.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [0.0, 1.0, 0.0],
    [1.0, 1.0, 0.0],
    [1.0, 0.0, 0.0],
];

fn ramp(t: f64) -> [f64; 3] {
    let x = t.clamp(0.0, 1.0) * (RAMP.len() - 1) as f64;
    let i = (x.floor() as usize).min(RAMP.len() - 2);
    let f = x - i as f64;
    std::array::from_fn(|c| RAMP[i][c] * (1.0 - f) + RAMP[i + 1][c] * f)
}

/// Brightness of a pixel of `layer`: the mean of its first three channels
/// other than alpha, clamped to `[0, 1]` (NaN shown black).
fn brightness(layer: &Layer, pixel: usize) -> f64 {
    let colour: Vec<f64> = layer
        .channels
        .iter()
        .filter(|c| c.name != "A")
        .take(3)
        .map(|c| c.samples[pixel])
        .collect();
    let mean = colour.iter().sum::<f64>() / colour.len().max(1) as f64;
    if mean.is_nan() {
        0.0
    } else {
        mean.clamp(0.0, 1.0)
    }
}

/// The heat picture as 8-bit RGB bytes. `base` is the first image's layer
/// the difference was measured on.
pub fn heat_rgb8(diff: &Difference, base: &Layer) -> Vec<u8> {
    // The colour scale is the largest finite error: an infinite one (NaN
    // against a number) is drawn red without flattening the rest.
    let finite_max = diff
        .pixel_errors
        .iter()
        .copied()
        .filter(|e| e.is_finite() && *e > diff.tolerance)
        .fold(0.0, f64::max);
    let byte = |v: f64| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    diff.pixel_errors
        .iter()
        .enumerate()
        .flat_map(|(p, &e)| {
            let rgb = if e <= diff.tolerance {
                [0.25 * brightness(base, p); 3]
            } else if finite_max > diff.tolerance && e.is_finite() {
                ramp((e - diff.tolerance) / (finite_max - diff.tolerance))
            } else {
                ramp(1.0)
            };
            rgb.map(byte)
        })
        .collect()
}

/// Writes [`heat_rgb8`] as a PNG, atomically.
pub fn heat_png(diff: &Difference, base: &Layer, path: &Path) -> Result<(), CompareError> {
    let mut png = Vec::new();
    PngEncoder::new(&mut png)
        .write_image(
            &heat_rgb8(diff, base),
            diff.width as u32,
            diff.height as u32,
            ExtendedColorType::Rgb8,
        )
        .map_err(|e| CompareError::Encode {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
    write_atomic(path, &png)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{difference, Picture};
    use super::*;

    #[test]
    fn pixels_within_tolerance_are_dimmed_and_the_worst_is_red() {
        let a = Picture::single(Layer::new("", 3, 1, &["Y"], vec![vec![1.0, 1.0, 1.0]]));
        let b = Picture::single(Layer::new("", 3, 1, &["Y"], vec![vec![1.0, 0.9, 0.5]]));
        let d = &difference(&a, &b, 0.01).unwrap()[0];
        let rgb = heat_rgb8(d, &a.layers[0]);
        assert_eq!(&rgb[0..3], &[64, 64, 64]);
        assert_eq!(&rgb[6..9], &[255, 0, 0]);
        // The smaller error is low on the ramp: blue to cyan.
        assert_eq!(rgb[3], 0);
        assert!(rgb[5] == 255);
    }
}
