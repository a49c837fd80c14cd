//! PNG files for quick looks: 8- or 16-bit RGB with the render's metadata
//! as `tEXt` chunks ([`crate::render::metadata`]), and reading them back
//! for `rootray merge`.

/// An RGB image as PNG stores it: 16-bit samples big-endian.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PngImage {
    pub width: u32,
    pub height: u32,
    /// 8 or 16.
    pub bits: u8,
    /// Row-major RGB, top row first.
    pub data: Vec<u8>,
    /// `tEXt` chunks, (keyword, text), in file order.
    pub text: Vec<(String, String)>,
}

#[derive(Debug, thiserror::Error)]
pub enum PngError {
    #[error("cannot encode a PNG: {0}")]
    Encode(#[from] png::EncodingError),
    #[error("not a readable PNG: {0}")]
    Decode(#[from] png::DecodingError),
    #[error("a {0:?} PNG at {1} bits: rootray reads only the RGB PNGs it writes")]
    Layout(png::ColorType, u8),
}

impl PngImage {
    /// Bytes per pixel.
    pub fn pixel_bytes(&self) -> usize {
        3 * self.bits as usize / 8
    }

    pub fn encode(&self) -> Result<Vec<u8>, PngError> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, self.width, self.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(if self.bits == 16 {
            png::BitDepth::Sixteen
        } else {
            png::BitDepth::Eight
        });
        for (k, v) in &self.text {
            enc.add_text_chunk(k.clone(), v.clone())?;
        }
        let mut w = enc.write_header()?;
        w.write_image_data(&self.data)?;
        w.finish()?;
        Ok(out)
    }

    pub fn decode(bytes: &[u8]) -> Result<Self, PngError> {
        let mut dec = png::Decoder::new(std::io::Cursor::new(bytes));
        dec.set_transformations(png::Transformations::IDENTITY);
        let mut reader = dec.read_info()?;
        let (color, depth) = reader.output_color_type();
        let bits = depth as u8;
        if color != png::ColorType::Rgb || !(bits == 8 || bits == 16) {
            return Err(PngError::Layout(color, bits));
        }
        let size = reader
            .output_buffer_size()
            .ok_or(PngError::Layout(color, bits))?;
        let mut data = vec![0; size];
        let frame = reader.next_frame(&mut data)?;
        data.truncate(frame.buffer_size());
        let info = reader.info();
        let text = info
            .uncompressed_latin1_text
            .iter()
            .map(|t| (t.keyword.clone(), t.text.clone()))
            .collect();
        Ok(Self {
            width: info.width,
            height: info.height,
            bits,
            data,
            text,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_bit_depths_and_text_round_trip() {
        for bits in [8u8, 16] {
            let (w, h) = (5u32, 3u32);
            let n = (w * h) as usize * 3 * bits as usize / 8;
            let img = PngImage {
                width: w,
                height: h,
                bits,
                data: (0..n).map(|i| (i * 37 % 251) as u8).collect(),
                text: vec![
                    ("Software".into(), "rootray".into()),
                    ("k".into(), "v w".into()),
                ],
            };
            let back = PngImage::decode(&img.encode().unwrap()).unwrap();
            assert_eq!(back, img);
        }
        assert!(PngImage::decode(b"not a png").is_err());
    }
}
