//! OpenEXR files (the `exr` crate): one part whose data window is the
//! rendered window and whose display window is the whole image, the
//! channels of [`Layers`], and the render's [`ImageInfo`] as one text
//! attribute `rootray` (`key: value` lines) beside the standard `software`
//! attribute. One custom attribute keeps the header bytes fixed: `exr`
//! writes custom attributes in hash-map order.

use std::io::Cursor;

use exr::prelude::{
    read, AnyChannel, AnyChannels, AttributeValue, Encoding, FlatSamples, Image, ImageAttributes,
    IntegerBounds, Layer, LayerAttributes, ReadChannels, ReadLayers, SmallVec, Text, Vec2,
    WritableImage,
};

use crate::render::layers::{Channel, Layers, Samples};
use crate::render::metadata::{ImageInfo, InfoError};
use crate::render::tiles::PixelBounds;

/// The name of the header attribute holding [`ImageInfo`].
pub const INFO_ATTRIBUTE: &str = "rootray";

#[derive(Debug, thiserror::Error)]
pub enum ExrError {
    #[error("{0}")]
    Exr(#[from] exr::error::Error),
    #[error("{0} parts: rootray reads only the one-part files it writes")]
    Parts(usize),
    #[error(
        "channel `{0}` holds half floats: rootray reads only the f32 and u32 channels it writes"
    )]
    Half(String),
    #[error("no `{INFO_ATTRIBUTE}` header attribute: not written by rootray render")]
    NoInfo,
    #[error("the `{INFO_ATTRIBUTE}` attribute: {0}")]
    Info(#[from] InfoError),
    #[error("the data window {0} is not the window `{INFO_ATTRIBUTE}` names ({1})")]
    Window(PixelBounds, PixelBounds),
}

/// The bytes of an EXR file holding `layers`, with `info` in its header.
pub fn encode(layers: &Layers, info: &ImageInfo) -> Result<Vec<u8>, ExrError> {
    let w = layers.window;
    let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = layers
        .channels
        .iter()
        .map(|c| {
            AnyChannel::new(
                c.name.as_str(),
                match &c.samples {
                    Samples::F32(v) => FlatSamples::F32(v.clone()),
                    Samples::U32(v) => FlatSamples::U32(v.clone()),
                },
            )
        })
        .collect();
    let attributes = LayerAttributes {
        layer_position: Vec2(w.x0 as i32, w.y0 as i32),
        software_name: Some(Text::from(info.software.as_str())),
        ..LayerAttributes::default()
    };
    let layer = Layer::new(
        (w.width() as usize, w.height() as usize),
        attributes,
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(channels),
    );
    let mut image_attributes = ImageAttributes::new(IntegerBounds::new(
        Vec2(0, 0),
        Vec2(info.size.0 as usize, info.size.1 as usize),
    ));
    image_attributes.other.insert(
        Text::from(INFO_ATTRIBUTE),
        AttributeValue::Text(Text::from(info.to_text().as_str())),
    );
    let image = Image::new(image_attributes, layer);
    let mut out = Cursor::new(Vec::new());
    image.write().to_buffered(&mut out)?;
    Ok(out.into_inner())
}

/// Reads a file [`encode`] wrote: its layers and its info.
pub fn decode(bytes: &[u8]) -> Result<(Layers, ImageInfo), ExrError> {
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))?;
    let [layer] = &image.layer_data[..] else {
        return Err(ExrError::Parts(image.layer_data.len()));
    };
    // A reader may file a custom attribute with the image or with the part.
    let key = Text::from(INFO_ATTRIBUTE);
    let found = image
        .attributes
        .other
        .get(&key)
        .or_else(|| layer.attributes.other.get(&key));
    let text = match found {
        Some(AttributeValue::Text(t)) => t.to_string(),
        _ => return Err(ExrError::NoInfo),
    };
    let info = ImageInfo::from_text(&text)?;
    let p = layer.attributes.layer_position;
    let window = PixelBounds {
        x0: p.0.max(0) as u32,
        y0: p.1.max(0) as u32,
        x1: (p.0 as i64 + layer.size.0 as i64).max(0) as u32,
        y1: (p.1 as i64 + layer.size.1 as i64).max(0) as u32,
    };
    if window != info.window || p.0 < 0 || p.1 < 0 {
        return Err(ExrError::Window(window, info.window));
    }
    let channels = layer
        .channel_data
        .list
        .iter()
        .map(|c| {
            let name = c.name.to_string();
            let samples = match &c.sample_data {
                FlatSamples::F32(v) => Samples::F32(v.clone()),
                FlatSamples::U32(v) => Samples::U32(v.clone()),
                FlatSamples::F16(_) => return Err(ExrError::Half(name)),
            };
            Ok(Channel { name, samples })
        })
        .collect::<Result<_, ExrError>>()?;
    Ok((Layers { window, channels }, info))
}
