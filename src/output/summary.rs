//! `summary.json`: the scene's headline numbers.

use super::{write_bytes_atomic, OutputError};
use std::path::Path;

/// Writes `value` to `path` as pretty-printed JSON with a trailing newline,
/// atomically.
///
/// Object keys come out in the order `serde_json` keeps them: sorted, unless
/// the `preserve_order` feature is enabled somewhere in the build, in which
/// case insertion order. Either way the output is deterministic.
///
/// # Errors
/// [`OutputError::Json`] if serialisation fails; [`OutputError::Io`] on I/O
/// failure.
pub fn write_json_atomic(path: &Path, value: &serde_json::Value) -> Result<(), OutputError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|source| OutputError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    text.push('\n');
    write_bytes_atomic(path, text.as_bytes())
}
