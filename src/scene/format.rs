//! Placeholder: the KDL scene parser lands here.
use std::path::Path;

use crate::scene::{Scene, SceneError};

pub fn load(path: &Path) -> Result<Scene, SceneError> {
    Err(SceneError {
        file: path.to_path_buf(),
        line: 0,
        col: 0,
        key: None,
        message: "scene loading is not built yet".into(),
    })
}
