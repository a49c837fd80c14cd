//! The image format an output path names, by its extension.

use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// 8- or 16-bit sRGB (display values), with text metadata.
    Png,
    /// OpenEXR: linear float beauty and AOV layers, header metadata.
    Exr,
    /// 8-bit sRGB, quality 95; no metadata, no tiles.
    Jpeg,
}

#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum FormatError {
    #[error("cannot write {path}: unknown image format `.{ext}` (use .png, .exr or .jpg)")]
    Unknown { path: String, ext: String },
    #[error(
        "cannot write {path}: no file extension to tell the image format (use .png, .exr or .jpg)"
    )]
    NoExtension { path: String },
}

impl ImageFormat {
    /// The format of `path` by its extension, in any case.
    pub fn of_path(path: &Path) -> Result<Self, FormatError> {
        let shown = || path.display().to_string();
        let ext = path
            .extension()
            .ok_or_else(|| FormatError::NoExtension { path: shown() })?
            .to_string_lossy();
        match ext.to_ascii_lowercase().as_str() {
            "png" => Ok(Self::Png),
            "exr" => Ok(Self::Exr),
            "jpg" | "jpeg" => Ok(Self::Jpeg),
            _ => Err(FormatError::Unknown {
                path: shown(),
                ext: ext.into_owned(),
            }),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Png => "PNG",
            Self::Exr => "OpenEXR",
            Self::Jpeg => "JPEG",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extensions_name_formats_and_others_are_refused() {
        let f = |p: &str| ImageFormat::of_path(Path::new(p));
        assert_eq!(f("a.png"), Ok(ImageFormat::Png));
        assert_eq!(f("dir.x/a.EXR"), Ok(ImageFormat::Exr));
        assert_eq!(f("a.jpeg"), Ok(ImageFormat::Jpeg));
        assert!(matches!(f("a.tiff"), Err(FormatError::Unknown { ext, .. }) if ext == "tiff"));
        assert!(matches!(f("out"), Err(FormatError::NoExtension { .. })));
    }
}
