//! Image comparison: RMSE, PSNR, the largest error and the pixels that
//! differ beyond a tolerance, per layer, and a false-colour picture of where
//! they differ ([`heat`]). Pictures are read from PNG (8 or 16 bit) and EXR
//! (every layer, every channel) by [`load`](fn@load).
//!
//! Errors are measured in units of full scale: a PNG's codes are divided by
//! their largest value (255 or 65535), so an 8-bit and a 16-bit PNG of the
//! same picture compare equal; EXR samples are taken as they are, and their
//! PSNR is against a peak of 1.0 (the white of a linear image).
//!
//! ```
//! use rootray::render::compare::{difference, Layer, Picture};
//!
//! let a = Picture::single(Layer::new("", 2, 1, &["R"], vec![vec![0.0, 1.0]]));
//! let b = Picture::single(Layer::new("", 2, 1, &["R"], vec![vec![0.0, 0.5]]));
//! let d = &difference(&a, &b, 0.1).unwrap()[0];
//! assert_eq!(d.differing_pixels, 1);
//! assert_eq!(d.max_error, 0.5);
//! assert!(!d.within_tolerance());
//! ```

pub mod heat;
pub mod load;

pub use heat::{heat_png, heat_rgb8};
pub use load::load;

use std::path::PathBuf;

use crate::render::output::OutputError;

/// One layer of a picture: named channels of `width * height` samples,
/// row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// Empty for a file's only or unnamed layer.
    pub name: String,
    pub width: usize,
    pub height: usize,
    pub channels: Vec<Channel>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    pub name: String,
    pub samples: Vec<f64>,
}

impl Layer {
    /// A layer from channel names and their samples, one `Vec` per channel.
    ///
    /// # Panics
    /// If the names and sample lists differ in number, or a list is not
    /// `width * height` long.
    pub fn new(
        name: &str,
        width: usize,
        height: usize,
        names: &[&str],
        samples: Vec<Vec<f64>>,
    ) -> Self {
        assert_eq!(names.len(), samples.len(), "one sample list per channel");
        let channels = names
            .iter()
            .zip(samples)
            .map(|(n, s)| {
                assert_eq!(s.len(), width * height, "channel `{n}`: wrong length");
                Channel {
                    name: n.to_string(),
                    samples: s,
                }
            })
            .collect();
        Self {
            name: name.into(),
            width,
            height,
            channels,
        }
    }

    /// The layer's name as shown: `(main)` for the unnamed one.
    pub fn shown_name(&self) -> &str {
        if self.name.is_empty() {
            "(main)"
        } else {
            &self.name
        }
    }

    fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }
}

/// A picture: one layer for a PNG, one or more for an EXR.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    pub layers: Vec<Layer>,
}

impl Picture {
    pub fn single(layer: Layer) -> Self {
        Self {
            layers: vec![layer],
        }
    }
}

/// How two layers of the same name differ.
#[derive(Clone, Debug, PartialEq)]
pub struct Difference {
    pub layer: String,
    pub width: usize,
    pub height: usize,
    /// Root mean square of the sample differences over every channel.
    pub rmse: f64,
    /// `10 log10(1 / MSE)`: infinite when the layers are equal.
    pub psnr_db: f64,
    /// The largest sample difference.
    pub max_error: f64,
    /// Pixels with some channel differing by more than the tolerance.
    pub differing_pixels: usize,
    pub tolerance: f64,
    /// Per pixel, its largest channel difference (what [`heat`] draws).
    pub pixel_errors: Vec<f64>,
}

impl Difference {
    pub fn pixels(&self) -> usize {
        self.width * self.height
    }

    /// No pixel differs by more than the tolerance.
    pub fn within_tolerance(&self) -> bool {
        self.differing_pixels == 0
    }
}

#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    #[error("{path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: not a PNG or EXR image we can read: {message}")]
    Decode { path: PathBuf, message: String },
    #[error("size mismatch{}: {a_size} against {b_size}", layer_suffix(.layer))]
    SizeMismatch {
        layer: String,
        a_size: String,
        b_size: String,
    },
    #[error("layer `{layer}` is in {present} only")]
    MissingLayer { layer: String, present: String },
    #[error("channels differ{}: {a} against {b}", layer_suffix(.layer))]
    ChannelMismatch { layer: String, a: String, b: String },
    #[error("tolerance {0}: must be a finite number >= 0")]
    Tolerance(f64),
    #[error(transparent)]
    Write(#[from] OutputError),
    #[error("cannot encode {path}: {message}")]
    Encode { path: String, message: String },
}

fn layer_suffix(layer: &str) -> String {
    if layer.is_empty() {
        String::new()
    } else {
        format!(" in layer `{layer}`")
    }
}

/// The difference of two samples: NaN equals NaN (a hole is the same hole),
/// NaN against a number is infinitely wrong, and equal infinities are equal.
fn sample_error(a: f64, b: f64) -> f64 {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => 0.0,
        (false, false) if a == b => 0.0,
        (false, false) => (a - b).abs(),
        _ => f64::INFINITY,
    }
}

/// Every layer of `a` against the layer of the same name in `b`, channels
/// matched by name; a sample differs when its error passes `tolerance`.
pub fn difference(
    a: &Picture,
    b: &Picture,
    tolerance: f64,
) -> Result<Vec<Difference>, CompareError> {
    if !(tolerance >= 0.0 && tolerance.is_finite()) {
        return Err(CompareError::Tolerance(tolerance));
    }
    if let Some(l) = b
        .layers
        .iter()
        .find(|l| !a.layers.iter().any(|m| m.name == l.name))
    {
        return Err(CompareError::MissingLayer {
            layer: l.shown_name().into(),
            present: "the second image".into(),
        });
    }
    a.layers
        .iter()
        .map(|la| {
            let lb = b.layers.iter().find(|l| l.name == la.name).ok_or_else(|| {
                CompareError::MissingLayer {
                    layer: la.shown_name().into(),
                    present: "the first image".into(),
                }
            })?;
            layer_difference(la, lb, tolerance)
        })
        .collect()
}

fn channel_list(l: &Layer) -> String {
    let names: Vec<&str> = l.channels.iter().map(|c| c.name.as_str()).collect();
    names.join(",")
}

fn layer_difference(a: &Layer, b: &Layer, tolerance: f64) -> Result<Difference, CompareError> {
    if (a.width, a.height) != (b.width, b.height) {
        return Err(CompareError::SizeMismatch {
            layer: a.name.clone(),
            a_size: format!("{}x{}", a.width, a.height),
            b_size: format!("{}x{}", b.width, b.height),
        });
    }
    let mismatch = || CompareError::ChannelMismatch {
        layer: a.name.clone(),
        a: channel_list(a),
        b: channel_list(b),
    };
    if a.channels.len() != b.channels.len() {
        return Err(mismatch());
    }
    let pairs = a
        .channels
        .iter()
        .map(|ca| {
            b.channel(&ca.name)
                .map(|cb| (ca.samples.as_slice(), cb.samples.as_slice()))
        })
        .collect::<Option<Vec<_>>>()
        .ok_or_else(mismatch)?;
    Ok(from_channels(
        &a.name, a.width, a.height, &pairs, 1.0, tolerance,
    ))
}

/// The difference of channel pairs of `width * height` samples each, in
/// units of `peak` (the full-scale value: 255 for 8-bit codes). PSNR is
/// `10 log10(peak² / MSE)` over the unscaled samples, so integer codes
/// give it without rounding.
pub fn from_channels(
    layer: &str,
    width: usize,
    height: usize,
    pairs: &[(&[f64], &[f64])],
    peak: f64,
    tolerance: f64,
) -> Difference {
    let n = width * height;
    let mut pixel_errors = vec![0.0f64; n];
    let mut squares = 0.0;
    for (a, b) in pairs {
        for ((e, &x), &y) in pixel_errors.iter_mut().zip(a.iter()).zip(b.iter()) {
            let d = sample_error(x, y);
            squares += d * d;
            *e = e.max(d / peak);
        }
    }
    let samples = (n * pairs.len()).max(1) as f64;
    let mse = squares / samples;
    let max_error = pixel_errors.iter().copied().fold(0.0, f64::max);
    Difference {
        layer: layer.into(),
        width,
        height,
        rmse: mse.sqrt() / peak,
        psnr_db: if squares == 0.0 {
            f64::INFINITY
        } else {
            10.0 * (peak * peak / mse).log10()
        },
        max_error,
        differing_pixels: pixel_errors.iter().filter(|&&e| e > tolerance).count(),
        tolerance,
        pixel_errors,
    }
}

/// Two interleaved 8-bit images (RGB bytes, as [`crate::render::film::Film::to_rgb8`]
/// gives them) of `width * height` pixels of `channels` samples each.
///
/// # Panics
/// If a buffer is not `width * height * channels` long.
pub fn from_bytes(
    width: usize,
    height: usize,
    channels: usize,
    a: &[u8],
    b: &[u8],
    tolerance: f64,
) -> Difference {
    let n = width * height * channels;
    assert!(
        a.len() == n && b.len() == n,
        "buffers of {n} bytes expected"
    );
    let planar = |v: &[u8]| -> Vec<Vec<f64>> {
        (0..channels)
            .map(|c| {
                v.iter()
                    .skip(c)
                    .step_by(channels)
                    .map(|&x| x as f64)
                    .collect()
            })
            .collect()
    };
    let (pa, pb) = (planar(a), planar(b));
    let pairs: Vec<(&[f64], &[f64])> = pa
        .iter()
        .zip(&pb)
        .map(|(x, y)| (x.as_slice(), y.as_slice()))
        .collect();
    from_channels("", width, height, &pairs, 255.0, tolerance)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gray(w: usize, h: usize, v: Vec<f64>) -> Picture {
        Picture::single(Layer::new("", w, h, &["Y"], vec![v]))
    }

    #[test]
    fn equal_pictures_have_infinite_psnr_and_no_differing_pixel() {
        let a = gray(2, 2, vec![0.1, 0.2, 0.3, f64::NAN]);
        let d = &difference(&a, &a.clone(), 0.0).unwrap()[0];
        assert_eq!(d.rmse, 0.0);
        assert_eq!(d.psnr_db, f64::INFINITY);
        assert!(d.within_tolerance());
    }

    #[test]
    fn rmse_psnr_and_max_error_of_a_known_difference() {
        let a = gray(2, 2, vec![0.0; 4]);
        let b = gray(2, 2, vec![0.5, 0.0, 0.0, 0.1]);
        let d = &difference(&a, &b, 0.2).unwrap()[0];
        let mse: f64 = (0.25 + 0.01) / 4.0;
        assert!((d.rmse - mse.sqrt()).abs() < 1e-15);
        assert!((d.psnr_db - 10.0 * (1.0 / mse).log10()).abs() < 1e-12);
        assert_eq!(d.max_error, 0.5);
        assert_eq!(d.differing_pixels, 1);
        let d = &difference(&a, &b, 0.05).unwrap()[0];
        assert_eq!(d.differing_pixels, 2);
    }

    #[test]
    fn nan_against_a_number_is_infinitely_wrong() {
        let d = &difference(&gray(1, 1, vec![f64::NAN]), &gray(1, 1, vec![0.0]), 1e9).unwrap()[0];
        assert_eq!(d.max_error, f64::INFINITY);
        assert_eq!(d.differing_pixels, 1);
    }

    #[test]
    fn sizes_layers_and_channels_that_do_not_match_are_named() {
        let e = difference(&gray(2, 1, vec![0.0; 2]), &gray(1, 2, vec![0.0; 2]), 0.0).unwrap_err();
        assert_eq!(e.to_string(), "size mismatch: 2x1 against 1x2");
        let rgb = Picture::single(Layer::new(
            "",
            1,
            1,
            &["R", "G"],
            vec![vec![0.0], vec![0.0]],
        ));
        let e = difference(&gray(1, 1, vec![0.0]), &rgb, 0.0).unwrap_err();
        assert_eq!(e.to_string(), "channels differ: Y against R,G");
        let mut named = gray(1, 1, vec![0.0]);
        named.layers[0].name = "depth".into();
        let e = difference(&gray(1, 1, vec![0.0]), &named, 0.0).unwrap_err();
        assert_eq!(e.to_string(), "layer `depth` is in the second image only");
        assert!(difference(&named, &named, -1.0).is_err());
    }

    #[test]
    fn channels_are_matched_by_name_not_order() {
        let a = Picture::single(Layer::new(
            "",
            1,
            1,
            &["R", "G"],
            vec![vec![1.0], vec![0.0]],
        ));
        let b = Picture::single(Layer::new(
            "",
            1,
            1,
            &["G", "R"],
            vec![vec![0.0], vec![1.0]],
        ));
        assert!(difference(&a, &b, 0.0).unwrap()[0].within_tolerance());
    }

    #[test]
    fn bytes_give_the_psnr_of_8_bit_levels() {
        // One level of error everywhere: PSNR 20 log10(255).
        let d = from_bytes(2, 1, 3, &[0; 6], &[1; 6], 0.0);
        assert!((d.psnr_db - 20.0 * 255f64.log10()).abs() < 1e-12);
        assert!((d.rmse - 1.0 / 255.0).abs() < 1e-15);
        assert_eq!(d.differing_pixels, 2);
    }
}
