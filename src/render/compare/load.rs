//! Reading a picture to compare: PNG (gray, gray+alpha, RGB, RGBA; 8 or 16
//! bit, as full-scale fractions) or OpenEXR (every layer and channel at the
//! largest resolution level, samples as stored). The format is told by the
//! file's first bytes, not its name.

use std::path::Path;

use super::{Channel, CompareError, Layer, Picture};

/// The four bytes every OpenEXR file starts with.
const EXR_MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

/// Reads `path` as PNG or EXR.
pub fn load(path: &Path) -> Result<Picture, CompareError> {
    let bytes = std::fs::read(path).map_err(|source| CompareError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if bytes.starts_with(&EXR_MAGIC) {
        exr_picture(path, &bytes)
    } else {
        png_picture(path, &bytes)
    }
}

fn decode_error(path: &Path, message: impl ToString) -> CompareError {
    CompareError::Decode {
        path: path.to_path_buf(),
        message: message.to_string(),
    }
}

fn png_picture(path: &Path, bytes: &[u8]) -> Result<Picture, CompareError> {
    let img = image::load_from_memory_with_format(bytes, image::ImageFormat::Png)
        .map_err(|e| decode_error(path, e))?;
    let color = img.color();
    let names: &[&str] = match (color.has_color(), color.has_alpha()) {
        (false, false) => &["Y"],
        (false, true) => &["Y", "A"],
        (true, false) => &["R", "G", "B"],
        (true, true) => &["R", "G", "B", "A"],
    };
    let (width, height) = (img.width() as usize, img.height() as usize);
    // Every PNG is widened to 16 bit (an 8-bit code c becomes 257 c, exact),
    // so 8- and 16-bit files share one scale.
    let wide = match names.len() {
        1 => img.into_luma16().into_raw(),
        2 => img.into_luma_alpha16().into_raw(),
        3 => img.into_rgb16().into_raw(),
        _ => img.into_rgba16().into_raw(),
    };
    let k = names.len();
    let channels = names
        .iter()
        .enumerate()
        .map(|(c, name)| Channel {
            name: name.to_string(),
            samples: wide
                .iter()
                .skip(c)
                .step_by(k)
                .map(|&v| v as f64 / 65535.0)
                .collect(),
        })
        .collect();
    Ok(Picture::single(Layer {
        name: String::new(),
        width,
        height,
        channels,
    }))
}

fn exr_picture(path: &Path, bytes: &[u8]) -> Result<Picture, CompareError> {
    use exr::prelude::{ReadChannels, ReadLayers};
    let image = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .non_parallel()
        .from_buffered(std::io::Cursor::new(bytes))
        .map_err(|e| decode_error(path, e))?;
    let layers = image
        .layer_data
        .into_iter()
        .map(|layer| Layer {
            name: layer
                .attributes
                .layer_name
                .map(|n| n.to_string())
                .unwrap_or_default(),
            width: layer.size.width(),
            height: layer.size.height(),
            channels: layer
                .channel_data
                .list
                .into_iter()
                .map(|c| Channel {
                    name: c.name.to_string(),
                    samples: c.sample_data.values_as_f32().map(f64::from).collect(),
                })
                .collect(),
        })
        .collect();
    Ok(Picture { layers })
}
