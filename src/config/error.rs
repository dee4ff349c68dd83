//! Scene errors: file, key, message and fix.

use std::path::PathBuf;

/// An invalid scene file. Rendered for the user by `Display`; `pfem` exits 2.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {key}: {message}\n  fix: {fix}", file.display())]
pub struct SceneError {
    /// The scene file.
    pub file: PathBuf,
    /// Dotted key path, e.g. `materials[0].cohesion` (empty for whole-file errors).
    pub key: String,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub fix: String,
}
