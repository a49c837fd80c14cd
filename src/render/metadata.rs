//! What a rendered file says about itself: the program version, a hash of
//! the scene text, the settings that shape its pixels, the image size, the
//! region a set of tiles covers and the window this file holds. Written as
//! PNG text chunks and as an EXR header attribute; `rootray merge` reads it
//! back to check that tiles fit together.

use crate::render::tiles::PixelBounds;

/// The metadata of one rendered image file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImageInfo {
    /// `rootray <version>`.
    pub software: String,
    /// [`scene_hash`] of the scene file, in hex.
    pub scene_hash: String,
    /// Everything besides the scene that decides the pixels, as
    /// `key=value` words (size, samples, outputs, frame time, bit depth);
    /// equal settings and scene give equal pixels.
    pub settings: String,
    /// Width and height of the whole image.
    pub size: (u32, u32),
    /// The pixels a set of tiles covers: the crop window, or the whole image.
    pub region: PixelBounds,
    /// The pixels this file holds.
    pub window: PixelBounds,
}

/// The keys, in the order they are written.
const KEYS: [&str; 6] = [
    "Software",
    "rootray:scene-hash",
    "rootray:settings",
    "rootray:size",
    "rootray:region",
    "rootray:window",
];

#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum InfoError {
    #[error("no `{0}` entry: not written by rootray render")]
    Missing(&'static str),
    #[error("bad `{key}` entry `{value}`")]
    Bad { key: &'static str, value: String },
}

/// FNV-1a (64 bit) of the scene bytes: stable across platforms and
/// versions, enough to tell two scenes apart (not a defence against anyone
/// forging one).
pub fn scene_hash(bytes: &[u8]) -> String {
    use std::hash::Hasher;
    let mut h = fnv::FnvHasher::default();
    h.write(bytes);
    format!("fnv1a64:{:016x}", h.finish())
}

/// `rootray <crate version>`.
pub fn software() -> String {
    format!("rootray {}", env!("CARGO_PKG_VERSION"))
}

impl ImageInfo {
    /// The entries as (key, value), in a fixed order.
    pub fn entries(&self) -> Vec<(&'static str, String)> {
        let values = [
            self.software.clone(),
            self.scene_hash.clone(),
            self.settings.clone(),
            format!("{} {}", self.size.0, self.size.1),
            self.region.to_string(),
            self.window.to_string(),
        ];
        KEYS.into_iter().zip(values).collect()
    }

    /// Reads the entries back; other keys are ignored.
    pub fn from_entries<'a>(
        entries: impl IntoIterator<Item = (&'a str, &'a str)>,
    ) -> Result<Self, InfoError> {
        let mut values: [Option<&str>; 6] = [None; 6];
        for (k, v) in entries {
            if let Some(i) = KEYS.iter().position(|key| *key == k) {
                values[i] = Some(v);
            }
        }
        let get = |i: usize| values[i].ok_or(InfoError::Missing(KEYS[i]));
        let bad = |i: usize| InfoError::Bad {
            key: KEYS[i],
            value: values[i].unwrap_or_default().to_string(),
        };
        let (software, scene_hash, settings) = (get(0)?, get(1)?, get(2)?);
        let size = get(3)?
            .split_once(' ')
            .and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)))
            .ok_or_else(|| bad(3))?;
        let region = get(4)?.parse().map_err(|_| bad(4))?;
        let window = get(5)?.parse().map_err(|_| bad(5))?;
        Ok(Self {
            software: software.to_string(),
            scene_hash: scene_hash.to_string(),
            settings: settings.to_string(),
            size,
            region,
            window,
        })
    }

    /// The entries as one text, a `key: value` line each (the EXR attribute).
    pub fn to_text(&self) -> String {
        self.entries()
            .into_iter()
            .map(|(k, v)| format!("{k}: {v}\n"))
            .collect()
    }

    /// Reads [`to_text`](Self::to_text) back.
    pub fn from_text(text: &str) -> Result<Self, InfoError> {
        Self::from_entries(text.lines().filter_map(|l| l.split_once(": ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_and_text_round_trip() {
        let info = ImageInfo {
            software: software(),
            scene_hash: scene_hash(b"sphere"),
            settings: "width=4 height=3 spp=2".into(),
            size: (4, 3),
            region: PixelBounds::full(4, 3),
            window: PixelBounds {
                x0: 0,
                y0: 1,
                x1: 4,
                y1: 2,
            },
        };
        assert_eq!(ImageInfo::from_text(&info.to_text()).unwrap(), info);
        let e = info.entries();
        let back = ImageInfo::from_entries(e.iter().map(|(k, v)| (*k, v.as_str()))).unwrap();
        assert_eq!(back, info);
        assert_eq!(
            ImageInfo::from_text("Software: x\n"),
            Err(InfoError::Missing("rootray:scene-hash"))
        );
        assert_ne!(scene_hash(b"a"), scene_hash(b"b"));
        assert_eq!(scene_hash(b""), "fnv1a64:cbf29ce484222325");
    }
}
