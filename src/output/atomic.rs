//! Atomic file replacement: write a temporary sibling, then rename.

use super::OutputError;
use std::ffi::OsString;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The temporary sibling used while `path` is being written: `path` with
/// `.tmp` appended to its file name (`out/a.vtu` → `out/a.vtu.tmp`).
pub fn tmp_path(path: &Path) -> PathBuf {
    let mut name: OsString = path.file_name().map(OsString::from).unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Writes `path` atomically: `fill` writes the content into a buffered
/// writer on `tmp_path(path)`, which is then flushed and renamed over `path`.
///
/// Readers see either the old file or the complete new one. On any error the
/// temporary file is removed and `path` is left untouched.
///
/// # Errors
/// [`OutputError::Io`] when the temporary file cannot be created, written or
/// renamed; any error returned by `fill`.
pub fn write_atomic<F>(path: &Path, fill: F) -> Result<(), OutputError>
where
    F: FnOnce(&mut BufWriter<File>) -> Result<(), OutputError>,
{
    let tmp = tmp_path(path);
    let result = (|| {
        let file = File::create(&tmp).map_err(|e| OutputError::io(&tmp, e))?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        w.flush().map_err(|e| OutputError::io(&tmp, e))?;
        drop(w);
        std::fs::rename(&tmp, path).map_err(|e| OutputError::io(path, e))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Writes `bytes` to `path` atomically (see [`write_atomic`]).
///
/// # Errors
/// [`OutputError::Io`] as for [`write_atomic`].
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_atomic(path, |w| {
        w.write_all(bytes).map_err(|e| OutputError::io(path, e))
    })
}
