//! `rootray merge`: tiles rendered apart (`--tile I/N`, `--crop`) put back
//! into one image. The tiles must fit together: the same program version,
//! scene and settings, the same image and region, windows inside the region
//! that neither overlap nor leave a gap. The merged file is the one a single
//! process would have written for the region, byte for byte: the same
//! pixels through the same encoder with the same metadata.

use crate::render::exr::{self, ExrError};
use crate::render::layers::{Channel, Layers, Samples};
use crate::render::metadata::{ImageInfo, InfoError};
use crate::render::png::{PngError, PngImage};
use crate::render::tiles::PixelBounds;

#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error("no tiles to merge")]
    Empty,
    #[error("{name}: {message}")]
    Unreadable { name: String, message: String },
    #[error("{name}: {source}")]
    NoInfo { name: String, source: InfoError },
    #[error(
        "{name} is a {found} file, {first} a {expected} file: tiles of one image share a format"
    )]
    MixedFormats {
        name: String,
        found: &'static str,
        first: String,
        expected: &'static str,
    },
    #[error("{name} does not fit {first}: its {what} is `{found}`, not `{expected}`")]
    Mismatch {
        name: String,
        first: String,
        what: &'static str,
        found: String,
        expected: String,
    },
    #[error("{name}: window {window} lies outside the region {region}")]
    Outside {
        name: String,
        window: PixelBounds,
        region: PixelBounds,
    },
    #[error("{a} and {b} overlap in pixels {common}")]
    Overlap {
        a: String,
        b: String,
        common: PixelBounds,
    },
    #[error("the tiles leave pixel ({x}, {y}) uncovered: they cover {covered} of the {total} pixels of region {region}")]
    Gap {
        x: u32,
        y: u32,
        covered: u64,
        total: u64,
        region: PixelBounds,
    },
}

impl MergeError {
    /// Whether the tiles are at fault (rather than reading them).
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, MergeError::Unreadable { .. })
    }
}

/// A tile file: its name (for messages) and its bytes.
pub struct TileFile<'a> {
    pub name: &'a str,
    pub bytes: &'a [u8],
}

/// The merged image: its format's file bytes.
#[derive(Debug)]
pub struct Merged {
    pub bytes: Vec<u8>,
    pub info: ImageInfo,
    pub format: &'static str,
}

const PNG_MAGIC: &[u8] = b"\x89PNG\r\n\x1a\n";
const EXR_MAGIC: &[u8] = &[0x76, 0x2f, 0x31, 0x01];

fn format_of(bytes: &[u8]) -> Option<&'static str> {
    if bytes.starts_with(PNG_MAGIC) {
        Some("PNG")
    } else if bytes.starts_with(EXR_MAGIC) {
        Some("OpenEXR")
    } else {
        None
    }
}

/// Merges PNG or EXR tiles (all of one format).
pub fn merge(tiles: &[TileFile]) -> Result<Merged, MergeError> {
    let first = tiles.first().ok_or(MergeError::Empty)?;
    let unreadable = |t: &TileFile, message: String| MergeError::Unreadable {
        name: t.name.to_string(),
        message,
    };
    let format = format_of(first.bytes)
        .ok_or_else(|| unreadable(first, "neither a PNG nor an OpenEXR file".into()))?;
    for t in tiles {
        let found = format_of(t.bytes)
            .ok_or_else(|| unreadable(t, "neither a PNG nor an OpenEXR file".into()))?;
        if found != format {
            return Err(MergeError::MixedFormats {
                name: t.name.to_string(),
                found,
                first: first.name.to_string(),
                expected: format,
            });
        }
    }
    if format == "PNG" {
        let images = tiles
            .iter()
            .map(|t| {
                let img = PngImage::decode(t.bytes)
                    .map_err(|e: PngError| unreadable(t, e.to_string()))?;
                let info =
                    ImageInfo::from_entries(img.text.iter().map(|(k, v)| (k.as_str(), v.as_str())))
                        .map_err(|source| MergeError::NoInfo {
                            name: t.name.to_string(),
                            source,
                        })?;
                if (img.width, img.height) != (info.window.width(), info.window.height()) {
                    return Err(unreadable(
                        t,
                        format!(
                            "a {}x{} image, but its window is {}",
                            img.width, img.height, info.window
                        ),
                    ));
                }
                Ok((img, info))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let infos: Vec<_> = images.iter().map(|(_, i)| i).collect();
        let info = check_fit(tiles, &infos)?;
        let (img0, _) = &images[0];
        for (t, (img, _)) in tiles.iter().zip(&images) {
            if img.bits != img0.bits {
                return Err(MergeError::Mismatch {
                    name: t.name.to_string(),
                    first: first.name.to_string(),
                    what: "bit depth",
                    found: img.bits.to_string(),
                    expected: img0.bits.to_string(),
                });
            }
        }
        let bpp = img0.pixel_bytes();
        let parts: Vec<_> = images
            .iter()
            .map(|(img, i)| (i.window, img.data.as_slice()))
            .collect();
        let merged = PngImage {
            width: info.window.width(),
            height: info.window.height(),
            bits: img0.bits,
            data: assemble(info.window, &parts, bpp, 0u8),
            text: info
                .entries()
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
        };
        let bytes = merged
            .encode()
            .map_err(|e| unreadable(first, e.to_string()))?;
        return Ok(Merged {
            bytes,
            info,
            format,
        });
    }
    let layers = tiles
        .iter()
        .map(|t| exr::decode(t.bytes).map_err(|e: ExrError| unreadable(t, e.to_string())))
        .collect::<Result<Vec<_>, _>>()?;
    let infos: Vec<_> = layers.iter().map(|(_, i)| i).collect();
    let info = check_fit(tiles, &infos)?;
    // Names and sample types: equal lists give every channel a part from
    // every tile.
    let names = |l: &Layers| {
        l.channels
            .iter()
            .map(|c| {
                let kind = match c.samples {
                    Samples::F32(_) => "f32",
                    Samples::U32(_) => "u32",
                };
                format!("{}:{kind}", c.name)
            })
            .collect::<Vec<_>>()
            .join(",")
    };
    let expected = names(&layers[0].0);
    for (t, (l, _)) in tiles.iter().zip(&layers) {
        if names(l) != expected {
            return Err(MergeError::Mismatch {
                name: t.name.to_string(),
                first: first.name.to_string(),
                what: "channel list",
                found: names(l),
                expected,
            });
        }
    }
    let channels = layers[0]
        .0
        .channels
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let samples = match &c.samples {
                Samples::F32(_) => Samples::F32(assemble(
                    info.window,
                    &parts_of(&layers, k, |s| match s {
                        Samples::F32(v) => Some(v.as_slice()),
                        Samples::U32(_) => None,
                    }),
                    1,
                    0.0f32,
                )),
                Samples::U32(_) => Samples::U32(assemble(
                    info.window,
                    &parts_of(&layers, k, |s| match s {
                        Samples::U32(v) => Some(v.as_slice()),
                        Samples::F32(_) => None,
                    }),
                    1,
                    0u32,
                )),
            };
            Channel {
                name: c.name.clone(),
                samples,
            }
        })
        .collect();
    let merged = Layers {
        window: info.window,
        channels,
    };
    let bytes = exr::encode(&merged, &info).map_err(|e| unreadable(first, e.to_string()))?;
    Ok(Merged {
        bytes,
        info,
        format,
    })
}

/// Channel `k` of every tile whose samples are of the type `pick` takes
/// (all of them, once the channel lists are checked equal).
fn parts_of<'a, T>(
    layers: &'a [(Layers, ImageInfo)],
    k: usize,
    pick: impl Fn(&'a Samples) -> Option<&'a [T]>,
) -> Vec<(PixelBounds, &'a [T])> {
    layers
        .iter()
        .filter_map(|(l, _)| Some((l.window, pick(&l.channels[k].samples)?)))
        .collect()
}

/// Checks that the tiles fit together; returns the info of the merged image
/// (the tiles' with the window set to the region).
pub fn check_fit(tiles: &[TileFile], infos: &[&ImageInfo]) -> Result<ImageInfo, MergeError> {
    let (first, info0) = (&tiles[0], infos[0]);
    for (t, info) in tiles.iter().zip(infos) {
        let fields: [(&'static str, String, String); 5] = [
            ("software", info.software.clone(), info0.software.clone()),
            (
                "scene hash",
                info.scene_hash.clone(),
                info0.scene_hash.clone(),
            ),
            ("settings", info.settings.clone(), info0.settings.clone()),
            (
                "image size",
                format!("{}x{}", info.size.0, info.size.1),
                format!("{}x{}", info0.size.0, info0.size.1),
            ),
            ("region", info.region.to_string(), info0.region.to_string()),
        ];
        for (what, found, expected) in fields {
            if found != expected {
                return Err(MergeError::Mismatch {
                    name: t.name.to_string(),
                    first: first.name.to_string(),
                    what,
                    found,
                    expected,
                });
            }
        }
        if !info.region.contains(&info.window) {
            return Err(MergeError::Outside {
                name: t.name.to_string(),
                window: info.window,
                region: info.region,
            });
        }
    }
    for (i, a) in infos.iter().enumerate() {
        for (j, b) in infos.iter().enumerate().skip(i + 1) {
            if let Some(common) = a.window.intersection(&b.window) {
                return Err(MergeError::Overlap {
                    a: tiles[i].name.to_string(),
                    b: tiles[j].name.to_string(),
                    common,
                });
            }
        }
    }
    let region = info0.region;
    let covered: u64 = infos.iter().map(|i| i.window.area()).sum();
    if covered != region.area() {
        let (x, y) = first_gap(region, infos).unwrap_or((region.x0, region.y0));
        return Err(MergeError::Gap {
            x,
            y,
            covered,
            total: region.area(),
            region,
        });
    }
    Ok(ImageInfo {
        window: region,
        ..info0.clone()
    })
}

/// The first pixel (row by row) of `region` that no window covers; the
/// windows do not overlap.
fn first_gap(region: PixelBounds, infos: &[&ImageInfo]) -> Option<(u32, u32)> {
    for y in region.y0..region.y1 {
        let mut spans: Vec<(u32, u32)> = infos
            .iter()
            .filter(|i| i.window.y0 <= y && y < i.window.y1)
            .map(|i| (i.window.x0, i.window.x1))
            .collect();
        spans.sort_unstable();
        let mut x = region.x0;
        for (x0, x1) in spans {
            if x0 > x {
                return Some((x, y));
            }
            x = x.max(x1);
        }
        if x < region.x1 {
            return Some((x, y));
        }
    }
    None
}

/// The `region` image from `parts` (window, row-major samples with `comps`
/// values a pixel), which cover it without overlap.
fn assemble<T: Copy>(
    region: PixelBounds,
    parts: &[(PixelBounds, &[T])],
    comps: usize,
    fill: T,
) -> Vec<T> {
    let row = region.width() as usize * comps;
    let mut out = vec![fill; region.height() as usize * row];
    for (w, data) in parts {
        let n = w.width() as usize * comps;
        for (r, src) in data.chunks_exact(n).enumerate() {
            let y = (w.y0 - region.y0) as usize + r;
            let x = (w.x0 - region.x0) as usize * comps;
            out[y * row + x..y * row + x + n].copy_from_slice(src);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(window: PixelBounds) -> ImageInfo {
        ImageInfo {
            software: "rootray test".into(),
            scene_hash: "h".into(),
            settings: "s".into(),
            size: (4, 4),
            region: PixelBounds::full(4, 4),
            window,
        }
    }

    fn b(x0: u32, y0: u32, x1: u32, y1: u32) -> PixelBounds {
        PixelBounds { x0, y0, x1, y1 }
    }

    fn png(window: PixelBounds, i: &ImageInfo) -> Vec<u8> {
        let data = (0..window.area() as usize * 3)
            .map(|k| (window.y0 * 4 + window.x0) as u8 + k as u8)
            .collect();
        PngImage {
            width: window.width(),
            height: window.height(),
            bits: 8,
            data,
            text: i
                .entries()
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
        }
        .encode()
        .unwrap()
    }

    fn run(
        windows: &[PixelBounds],
        tweak: impl Fn(usize, &mut ImageInfo),
    ) -> Result<Merged, MergeError> {
        let files: Vec<Vec<u8>> = windows
            .iter()
            .enumerate()
            .map(|(k, &w)| {
                let mut i = info(w);
                tweak(k, &mut i);
                png(w, &i)
            })
            .collect();
        let names: Vec<String> = (0..windows.len()).map(|k| format!("t{k}.png")).collect();
        let tiles: Vec<TileFile> = files
            .iter()
            .zip(&names)
            .map(|(f, n)| TileFile { name: n, bytes: f })
            .collect();
        merge(&tiles)
    }

    #[test]
    fn tiles_that_fit_merge_and_others_are_named() {
        let quarters = [b(0, 0, 2, 2), b(2, 0, 4, 2), b(0, 2, 4, 4)];
        let m = run(&quarters, |_, _| {}).unwrap();
        let img = PngImage::decode(&m.bytes).unwrap();
        assert_eq!((img.width, img.height), (4, 4));
        // Pixel (3, 0) is pixel (1, 0) of the second tile.
        assert_eq!(img.data[9], 2 + 3);
        assert_eq!(m.info.window, PixelBounds::full(4, 4));

        let e = run(&[b(0, 0, 4, 2), b(0, 3, 4, 4)], |_, _| {}).unwrap_err();
        assert!(
            matches!(
                e,
                MergeError::Gap {
                    x: 0,
                    y: 2,
                    covered: 12,
                    total: 16,
                    ..
                }
            ),
            "{e}"
        );
        let e = run(&[b(0, 0, 4, 3), b(0, 2, 4, 4)], |_, _| {}).unwrap_err();
        assert!(
            e.to_string()
                .contains("t0.png and t1.png overlap in pixels 0 2 4 3"),
            "{e}"
        );
        let e = run(&quarters, |k, i| {
            if k == 2 {
                i.settings = "other".into()
            }
        })
        .unwrap_err();
        assert!(
            e.to_string()
                .contains("t2.png does not fit t0.png: its settings"),
            "{e}"
        );
        let e = run(&quarters, |k, i| {
            if k == 1 {
                i.scene_hash = "x".into()
            }
        })
        .unwrap_err();
        assert!(e.to_string().contains("scene hash"), "{e}");
        let e = run(&[b(0, 0, 4, 4)], |_, i| i.region = b(0, 0, 2, 2)).unwrap_err();
        assert!(matches!(e, MergeError::Outside { .. }), "{e}");
        assert!(matches!(merge(&[]), Err(MergeError::Empty)));
        let junk = TileFile {
            name: "junk",
            bytes: b"junk",
        };
        assert!(matches!(merge(&[junk]), Err(MergeError::Unreadable { .. })));
    }
}
