//! Why a terrain could not be made.

use std::path::PathBuf;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TerrainError {
    #[error("resolution {0} is out of range (1 to {max} cells per side)", max = super::MAX_RESOLUTION)]
    Resolution(u32),
    #[error("diamond-square needs a power-of-two resolution, found {0}")]
    NotPowerOfTwo(u32),
    #[error("cannot read `{path}`: {message}")]
    Image { path: PathBuf, message: String },
    #[error("`{path}` is {width}x{height}: a DEM needs 2 to {max} samples per side", max = super::MAX_RESOLUTION + 1)]
    ImageSize {
        path: PathBuf,
        width: u32,
        height: u32,
    },
    #[error("`{path}` is {color}, not grayscale (a DEM is a 16-bit grayscale PNG)")]
    ImageColor { path: PathBuf, color: String },
    #[error("height {0} is not finite")]
    NonFinite(f64),
}
