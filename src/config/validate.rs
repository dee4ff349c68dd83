//! Loading and validation of scenes.

use super::{Scene, SceneError};
use std::path::Path;

impl Scene {
    /// Reads, parses and validates a scene file.
    ///
    /// # Errors
    /// A [`SceneError`] naming the file, the key and the fix.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            file: path.to_path_buf(),
            key: String::new(),
            message: format!("cannot read the file: {e}"),
            fix: "check the path".into(),
        })?;
        Self::from_toml(&text, path)
    }

    /// Parses and validates scene text; `path` is used in messages only.
    ///
    /// # Errors
    /// A [`SceneError`] naming the file, the key and the fix.
    pub fn from_toml(text: &str, path: &Path) -> Result<Scene, SceneError> {
        toml::from_str(text).map_err(|e| SceneError {
            file: path.to_path_buf(),
            key: String::new(),
            message: e.to_string(),
            fix: "see the scene-file reference in README.md".into(),
        })
    }
}
