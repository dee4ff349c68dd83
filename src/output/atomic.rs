//! Atomic file replacement: write a temporary sibling, then rename.
//!
//! The temporary file is a [`tempfile::NamedTempFile`] in the target's
//! directory (so the rename never crosses file systems), named after the
//! target (`out/a.vtu` → `out/a.vtu.tmpXXXXXX`, six random characters), and
//! removed by tempfile whenever it is not persisted.

use super::OutputError;
use std::io::{BufWriter, Write};
use std::path::Path;
use tempfile::{Builder, NamedTempFile};

/// A new, empty temporary sibling of `path`: in the same directory, named
/// `NAME.tmpXXXXXX` followed by `suffix` (`NAME` being `path`'s file name),
/// deleted when dropped unless persisted.
///
/// It is created with the permissions [`std::fs::File::create`] gives
/// (`0o666` less the umask on Unix) rather than tempfile's owner-only
/// `0o600`, so the renamed file is as readable as one written directly.
///
/// # Errors
/// [`OutputError::Io`] naming `path` when the file cannot be created (no
/// such directory, no permission).
pub(crate) fn temp_sibling(path: &Path, suffix: &str) -> Result<NamedTempFile, OutputError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut prefix = path.file_name().unwrap_or_default().to_os_string();
    prefix.push(".tmp");
    let mut builder = Builder::new();
    builder.prefix(&prefix).suffix(suffix);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    builder
        .tempfile_in(dir)
        .map_err(|e| OutputError::io(path, e))
}

/// Length of the random part of a temporary sibling's name (tempfile's
/// default: six alphanumeric characters).
const RANDOM_CHARS: usize = 6;

/// The target a temporary sibling of [`temp_sibling`] was named after, if
/// `name` is one: `NAME.tmpXXXXXX` or `NAME.tmpXXXXXXSUFFIX` with
/// `SUFFIX` the target's own extension (`x.png.tmpAb12Cd.png` → `x.png`).
/// A run killed while writing leaves such a file behind; it is never
/// renamed, so nothing reads it.
pub fn temporary_target(name: &str) -> Option<&str> {
    let at = name.rfind(".tmp")?;
    let (target, rest) = (&name[..at], &name[at + 4..]);
    if target.is_empty() || rest.len() < RANDOM_CHARS {
        return None;
    }
    let (random, suffix) = rest.split_at(RANDOM_CHARS);
    let extension = target.rfind('.').map_or("", |i| &target[i..]);
    let random_ok = random.bytes().all(|b| b.is_ascii_alphanumeric());
    (random_ok && (suffix.is_empty() || suffix == extension)).then_some(target)
}

/// Writes `path` atomically: `fill` writes the content into a buffered
/// writer on a temporary sibling ([`temp_sibling`]), which is then flushed
/// and renamed over `path` ([`NamedTempFile::persist`]).
///
/// Readers see either the old file or the complete new one. On any error the
/// temporary file is removed and `path` is left untouched.
///
/// # Errors
/// [`OutputError::Io`] when the temporary file cannot be created, written or
/// renamed; any error returned by `fill`.
pub fn write_atomic<F>(path: &Path, fill: F) -> Result<(), OutputError>
where
    F: FnOnce(&mut dyn Write) -> Result<(), OutputError>,
{
    let mut tmp = temp_sibling(path, "")?;
    let tmp_name = tmp.path().to_path_buf();
    let mut w = BufWriter::new(tmp.as_file_mut());
    fill(&mut w)?;
    w.flush().map_err(|e| OutputError::io(&tmp_name, e))?;
    drop(w);
    tmp.persist(path)
        .map(drop)
        .map_err(|e| OutputError::io(path, e.error))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory for one test.
    fn dir(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("pfem_atomic_{name}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// The names in `d`, sorted.
    fn names(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn replaces_the_target_and_leaves_no_temporary() {
        let d = dir("replace");
        let path = d.join("a.txt");
        std::fs::write(&path, "old").unwrap();
        write_bytes_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        assert_eq!(names(&d), ["a.txt"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_failing_fill_leaves_the_target_untouched() {
        let d = dir("fail");
        let path = d.join("a.txt");
        std::fs::write(&path, "old").unwrap();
        let err = write_atomic(&path, |w| {
            w.write_all(b"half").unwrap();
            Err(OutputError::invalid(Path::new("a.txt"), "stop"))
        })
        .unwrap_err();
        assert!(matches!(err, OutputError::InvalidData { .. }), "{err}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(names(&d), ["a.txt"]);
        // A missing directory is an I/O error naming the target.
        let missing = d.join("no_such_dir").join("b.txt");
        let err = write_bytes_atomic(&missing, b"x").unwrap_err();
        assert!(
            matches!(&err, OutputError::Io { path, .. } if *path == missing),
            "{err}"
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// While it is written, the temporary is a sibling named after the
    /// target.
    #[test]
    fn the_temporary_is_a_named_sibling() {
        let d = dir("name");
        let path = d.join("mesh.vtu");
        write_atomic(&path, |_| {
            let seen = names(&d);
            assert_eq!(seen.len(), 1, "{seen:?}");
            assert!(seen[0].starts_with("mesh.vtu.tmp"), "{seen:?}");
            assert_eq!(seen[0].len(), "mesh.vtu.tmp".len() + 6, "{seen:?}");
            Ok(())
        })
        .unwrap();
        assert_eq!(names(&d), ["mesh.vtu"]);
        let png = temp_sibling(&d.join("x.png"), ".png").unwrap();
        let name = png.path().file_name().unwrap().to_string_lossy();
        assert!(
            name.starts_with("x.png.tmp") && name.ends_with(".png"),
            "{name}"
        );
        drop(png);
        assert_eq!(names(&d), ["mesh.vtu"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// The written file has the permissions `File::create` would give it.
    #[cfg(unix)]
    #[test]
    fn permissions_match_a_plain_create() {
        use std::os::unix::fs::PermissionsExt;
        let d = dir("mode");
        let plain = d.join("plain");
        std::fs::File::create(&plain).unwrap();
        let atomic = d.join("atomic");
        write_bytes_atomic(&atomic, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&atomic), mode(&plain));
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// The names `temp_sibling` gives map back to their targets; other
    /// names (a user's `notes.tmp`, a target-less `.tmpAbCdEf`) do not.
    #[test]
    fn temporary_names_map_back_to_their_targets() {
        let d = dir("targets");
        for (target, suffix) in [("particles_00001.vtu", ""), ("x.png", ".png")] {
            let t = temp_sibling(&d.join(target), suffix).unwrap();
            let name = t.path().file_name().unwrap().to_string_lossy().into_owned();
            assert_eq!(temporary_target(&name), Some(target), "{name}");
        }
        for other in [
            "notes.tmp",
            ".tmpAbCdEf",
            "history.csv.tmpAb-dEf",
            "x.png.tmpAbCdEf.svg",
            "history.csv",
        ] {
            assert_eq!(temporary_target(other), None, "{other}");
        }
        std::fs::remove_dir_all(&d).unwrap();
    }
}
