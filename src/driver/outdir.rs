//! The output directory a run owns: one run at a time (an advisory lock),
//! never a fresh run over another run's results or a user's files unless
//! `--overwrite` says so, never a resume that would cut a run short.
//! Every refusal comes before any file in the directory is touched.

use crate::config::SceneError;
use crate::error::Error;
use std::fs::File;
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// How many names a refusal lists before it says "and N more".
const NAMES_SHOWN: usize = 4;

/// The lock file of an output directory ([`lock`]): pfem's own, never
/// removed, neither a result nor a user's file.
const LOCK_FILE: &str = ".pfem.lock";

/// The files a run writes besides its step files.
const OUTPUT_FILES: [&str; 8] = [
    "history.csv",
    "adapt.csv",
    "timings.csv",
    "timings.json",
    "summary.json",
    "checkpoint.json",
    "series.pvd",
    "force_displacement.png",
];

/// Whether `name` is the name of a file a run writes: a step file
/// (`particles_*` or `rigid_*`, `.vtu` or `.pvtu`), one of [`OUTPUT_FILES`],
/// or a temporary sibling of either that a killed run left behind
/// ([`crate::output::temporary_target`]).
fn is_output_name(name: &str) -> bool {
    let name = crate::output::temporary_target(name).unwrap_or(name);
    let step_file = (name.starts_with("particles_") || name.starts_with("rigid_"))
        && (name.ends_with(".vtu") || name.ends_with(".pvtu"));
    step_file || OUTPUT_FILES.contains(&name)
}

/// Whether `name` is a temporary sibling of a file a run writes: what a
/// run killed in the middle of a write leaves behind.
fn is_own_temporary(name: &str) -> bool {
    crate::output::temporary_target(name).is_some() && is_output_name(name)
}

/// Removes the plain files of `dir` whose names `which` accepts; returns
/// how many.
fn remove_files(dir: &Path, which: fn(&str) -> bool) -> Result<usize, Error> {
    let io = |path: &Path, source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut removed = 0;
    for entry in std::fs::read_dir(dir).map_err(|e| io(dir, e))? {
        let path = entry.map_err(|e| io(dir, e))?.path();
        let Some(name) = path.file_name().and_then(|n| n.to_str()) else {
            continue;
        };
        if which(name) && path.is_file() {
            std::fs::remove_file(&path).map_err(|e| io(&path, e))?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// Removes what an earlier run left in `out` — its step files, series,
/// records and checkpoint and their temporary siblings, and nothing else —
/// so that a fresh run into an old directory leaves no file of the old run
/// behind for a reader or a later `--resume` to pick up. Says on stderr how
/// many it removed.
///
/// # Errors
/// [`Error::Io`] when the directory does not list or a file does not go.
pub(super) fn remove_stale_outputs(out: &Path) -> Result<(), Error> {
    let removed = remove_files(out, is_output_name)?;
    if removed > 0 {
        eprintln!(
            "removed {removed} file(s) of an earlier run from {} (step files, series, records, \
             checkpoint; other files are left)",
            out.display()
        );
    }
    Ok(())
}

/// Removes the temporary files a run killed while writing left in `out`
/// (the files they were to replace are kept), so that a resumed run's
/// directory holds only finished files. Says on stderr how many it removed.
///
/// # Errors
/// [`Error::Io`] when the directory does not list or a file does not go.
pub(super) fn remove_stale_temporaries(out: &Path) -> Result<(), Error> {
    let removed = remove_files(out, is_own_temporary)?;
    if removed > 0 {
        eprintln!(
            "removed {removed} temporary file(s) a killed run left in {}",
            out.display()
        );
    }
    Ok(())
}

/// The held lock of an output directory, released when dropped (or when
/// the process ends, however it ends: `flock` locks die with their holder,
/// so a killed run leaves no lock behind).
#[derive(Debug)]
pub struct Lock {
    _file: File,
}

/// A command-line refusal about `dir`, naming `flag`.
fn refused(dir: &Path, flag: &str, message: String, fix: &str) -> Error {
    Error::Usage(SceneError::new(dir, flag, message, fix))
}

/// The flag that named the directory.
fn flag(resume: bool) -> &'static str {
    if resume {
        "--resume"
    } else {
        "--out"
    }
}

/// Checks the path given as the output directory before anything is
/// created: it must be a directory if it exists, and must exist to be
/// resumed.
///
/// # Errors
/// [`Error::Usage`] naming `--out` or `--resume`.
pub fn check_path(dir: &Path, resume: bool) -> Result<(), Error> {
    match std::fs::metadata(dir) {
        Ok(m) if !m.is_dir() => Err(refused(
            dir,
            flag(resume),
            format!("{} is a file, not a directory", dir.display()),
            "name a directory (it is created if missing) for the run's files",
        )),
        Err(_) if resume => Err(refused(
            dir,
            "--resume",
            format!(
                "{} does not exist: there is no run to resume",
                dir.display()
            ),
            "pass the directory of the run to continue, or start afresh with --out DIR",
        )),
        _ => Ok(()),
    }
}

/// Takes the lock of `dir` (which exists), or names the run that holds it.
///
/// # Errors
/// [`Error::Usage`] when another run holds the lock; [`Error::Io`] when the
/// lock file cannot be opened.
pub fn lock(dir: &Path, resume: bool) -> Result<Lock, Error> {
    let path = dir.join(LOCK_FILE);
    let io = |source| Error::Io {
        path: path.clone(),
        source,
    };
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(io)?;
    if rustix::fs::flock(&file, rustix::fs::FlockOperation::NonBlockingLockExclusive).is_err() {
        let mut holder = String::new();
        let _ = file.read_to_string(&mut holder);
        let holder = holder.trim();
        let holder = if holder.is_empty() {
            "another pfem run".to_string()
        } else {
            format!("another pfem run ({holder})")
        };
        return Err(refused(
            dir,
            flag(resume),
            format!("{} is in use by {holder}", dir.display()),
            "wait for that run to end, or write this one to another directory",
        ));
    }
    let me = format!("pid {}", std::process::id());
    file.set_len(0).map_err(io)?;
    file.rewind().map_err(io)?;
    file.write_all(me.as_bytes()).map_err(io)?;
    Ok(Lock { _file: file })
}

/// The names in `dir` a fresh run would have to replace or write beside:
/// (pfem's own files of another run, files and directories that are not
/// pfem's). The lock and the temporary files of a killed run are neither.
fn occupants(dir: &Path) -> Result<(Vec<String>, Vec<String>), Error> {
    let io = |source| Error::Io {
        path: dir.to_path_buf(),
        source,
    };
    let (mut run, mut other) = (Vec::new(), Vec::new());
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let entry = entry.map_err(io)?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name == LOCK_FILE || is_own_temporary(&name) {
            continue;
        }
        let is_file = entry.file_type().map(|t| t.is_file()).unwrap_or(false);
        if is_file && is_output_name(&name) {
            run.push(name);
        } else {
            other.push(name);
        }
    }
    run.sort();
    other.sort();
    Ok((run, other))
}

/// `a, b, c and 3 more`.
fn listed(names: &[String]) -> String {
    let shown = names[..names.len().min(NAMES_SHOWN)].join(", ");
    match names.len().saturating_sub(NAMES_SHOWN) {
        0 => shown,
        n => format!("{shown} and {n} more"),
    }
}

/// Refuses a fresh run into `dir` while it holds another run's files or
/// files that are not pfem's, unless `overwrite`.
///
/// # Errors
/// [`Error::Usage`] naming `--out`.
pub fn check_fresh(dir: &Path, overwrite: bool) -> Result<(), Error> {
    if overwrite {
        return Ok(());
    }
    let (run, other) = occupants(dir)?;
    if !run.is_empty() {
        return Err(refused(
            dir,
            "--out",
            format!(
                "{} holds the files of another run ({})",
                dir.display(),
                listed(&run)
            ),
            "continue it with --resume DIR, replace it with --overwrite, or choose another --out",
        ));
    }
    if !other.is_empty() {
        return Err(refused(
            dir,
            "--out",
            format!(
                "{} holds files that are not pfem's ({})",
                dir.display(),
                listed(&other)
            ),
            "choose an empty or new --out, or pass --overwrite to write beside them (they are kept)",
        ));
    }
    Ok(())
}

/// Steps a run in `dir` has already recorded: the data rows of its
/// history.csv (0 when there is none).
///
/// # Errors
/// [`Error::Io`] when history.csv exists but does not read.
pub fn recorded_steps(dir: &Path) -> Result<usize, Error> {
    let path: PathBuf = dir.join("history.csv");
    match std::fs::read_to_string(&path) {
        Ok(text) => Ok(text.lines().count().saturating_sub(1)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(0),
        Err(source) => Err(Error::Io { path, source }),
    }
}
