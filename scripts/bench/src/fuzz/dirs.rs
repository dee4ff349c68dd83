//! The states an output directory is put in before a case runs, and what
//! `pfem run` must do with each: refuse (exit 2) and leave every file as it
//! was, or go ahead and keep a user's files that are not pfem's.

use super::mutate::Rng;
use super::Args;
use crate::common::{create_dir, io_err, write_file};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use toml::Value;

/// A user's files that are not pfem's, put into a directory (`UserFiles`)
/// or beside an earlier run (`EarlierRun`): with `--overwrite` they must
/// survive byte for byte.
const USER_FILES: [(&str, &str); 2] = [
    ("notes.txt", "soil samples 3 and 4 to the lab on Monday\n"),
    ("data/readme.md", "# my data\n"),
];

/// A user's `history.csv` that is not pfem's (`UserFiles`): a fresh run
/// must refuse it without `--overwrite`.
const USER_HISTORY: &str = "sample,depth,water content\n1,0.5,0.31\n2,1.0,0.28\n";

/// What a regular file named as `--out` holds (`File`).
const USER_FILE: &str = "not a directory\n";

/// The state of a case's output directory before it runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum DirState {
    /// No such path.
    Absent,
    /// An empty directory.
    Empty,
    /// A finished run of the base scene, and a user's notes beside it.
    EarlierRun,
    /// A user's files, one of them named `history.csv`.
    UserFiles,
    /// A regular file.
    File,
    /// A finished run of the base scene with `k` recorded steps, resumed
    /// (`--resume`) by a scene of fewer steps.
    ShortResume,
}

impl DirState {
    /// Every state, in the order of the report.
    pub(super) const ALL: [DirState; 6] = [
        DirState::Absent,
        DirState::Empty,
        DirState::EarlierRun,
        DirState::UserFiles,
        DirState::File,
        DirState::ShortResume,
    ];

    /// The state's name in the report.
    pub(super) fn name(self) -> &'static str {
        match self {
            DirState::Absent => "absent",
            DirState::Empty => "empty directory",
            DirState::EarlierRun => "an earlier run's files",
            DirState::UserFiles => "a user's files",
            DirState::File => "a regular file",
            DirState::ShortResume => "--resume with fewer steps",
        }
    }

    /// A state and whether the case passes `--overwrite` (never with
    /// `--resume`, which pfem does not take with it): half of the cases
    /// absent, the rest spread over the other states.
    pub(super) fn draw(rng: &mut Rng) -> (DirState, bool) {
        let state = match rng.below(20) {
            0..=9 => DirState::Absent,
            10..=11 => DirState::Empty,
            12..=14 => DirState::EarlierRun,
            15..=16 => DirState::UserFiles,
            17 => DirState::File,
            _ => DirState::ShortResume,
        };
        let overwrite = state != DirState::ShortResume && rng.below(2) == 0;
        (state, overwrite)
    }

    /// Whether the state needs a finished run of the base scene.
    pub(super) fn needs_earlier_run(self) -> bool {
        matches!(self, DirState::EarlierRun | DirState::ShortResume)
    }

    /// Whether a case in this state must be refused whatever its scene.
    fn must_refuse(self, overwrite: bool) -> bool {
        match self {
            DirState::File | DirState::ShortResume => true,
            DirState::EarlierRun | DirState::UserFiles => !overwrite,
            DirState::Absent | DirState::Empty => false,
        }
    }

    /// The flag that names the directory.
    pub(super) fn flag(self) -> &'static str {
        if self == DirState::ShortResume {
            "--resume"
        } else {
            "--out"
        }
    }
}

/// The finished runs of the base scenes, made once each when a state first
/// needs one: the base scene cut to `--steps` steps (at least 2, so that a
/// resume with fewer steps has 1 or more) with a checkpoint every step (so
/// that `--resume` reads one).
pub(super) struct EarlierRuns {
    dir: PathBuf,
    runs: BTreeMap<String, (PathBuf, usize)>,
}

impl EarlierRuns {
    /// The cache under `dir`, emptied.
    pub(super) fn new(dir: PathBuf) -> Result<Self, pfem::Error> {
        if dir.exists() {
            std::fs::remove_dir_all(&dir).map_err(io_err(&dir))?;
        }
        create_dir(&dir)?;
        Ok(Self {
            dir,
            runs: BTreeMap::new(),
        })
    }

    /// The directory of the finished run of base `stem` and the steps its
    /// history.csv recorded.
    ///
    /// # Errors
    /// I/O, or a base scene that does not run to exit 0.
    pub(super) fn get(
        &mut self,
        args: &Args,
        pfem_bin: &Path,
        stem: &str,
        base: &toml::Table,
    ) -> Result<(PathBuf, usize), pfem::Error> {
        if let Some(r) = self.runs.get(stem) {
            return Ok(r.clone());
        }
        let mut scene = Value::Table(base.clone());
        super::cap_steps(&mut scene, args.steps.max(2));
        if let Some(t) = scene.as_table_mut() {
            let output = t
                .entry("output")
                .or_insert_with(|| Value::Table(toml::Table::new()));
            if let Some(o) = output.as_table_mut() {
                o.insert("checkpoint_every".into(), Value::Integer(1));
            }
        }
        let file = self.dir.join(format!("{stem}.toml"));
        write_file(&file, toml::to_string(&scene).unwrap_or_default())?;
        let out = self.dir.join(stem);
        let status = Command::new(pfem_bin)
            .arg("run")
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .args(["--quiet", "--overwrite", "--memory-gib"])
            .arg(args.memory_gib.to_string())
            .env("RAYON_NUM_THREADS", "1")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .map_err(io_err(pfem_bin))?;
        if !status.success() {
            return Err(io_err(&file)(std::io::Error::other(format!(
                "the base scene does not run ({status}): the output-directory states need a \
                 finished run of it"
            ))));
        }
        let history = out.join("history.csv");
        let text = std::fs::read_to_string(&history).map_err(io_err(&history))?;
        let run = (out, text.lines().count().saturating_sub(1));
        self.runs.insert(stem.to_string(), run.clone());
        Ok(run)
    }
}

/// Copies the plain files of `from` into `to` (created).
fn copy_dir(from: &Path, to: &Path) -> Result<(), pfem::Error> {
    create_dir(to)?;
    for entry in std::fs::read_dir(from).map_err(io_err(from))? {
        let path = entry.map_err(io_err(from))?.path();
        if path.is_file() {
            let target = to.join(path.file_name().unwrap_or_default());
            std::fs::copy(&path, &target).map_err(io_err(&target))?;
        }
    }
    Ok(())
}

/// Writes the user's files into `dir`.
fn user_files(dir: &Path) -> Result<(), pfem::Error> {
    for (name, text) in USER_FILES {
        let path = dir.join(name);
        if let Some(parent) = path.parent() {
            create_dir(parent)?;
        }
        write_file(&path, text)?;
    }
    Ok(())
}

/// Puts `out` (which does not exist) into `state`; `earlier` is the
/// finished run the two run states copy.
pub(super) fn prepare(
    state: DirState,
    out: &Path,
    earlier: Option<&Path>,
) -> Result<(), pfem::Error> {
    match state {
        DirState::Absent => {}
        DirState::Empty => create_dir(out)?,
        DirState::EarlierRun | DirState::ShortResume => {
            if let Some(run) = earlier {
                copy_dir(run, out)?;
            }
            if state == DirState::EarlierRun {
                user_files(out)?;
            }
        }
        DirState::UserFiles => {
            create_dir(out)?;
            user_files(out)?;
            write_file(&out.join("history.csv"), USER_HISTORY)?;
        }
        DirState::File => write_file(out, USER_FILE)?,
    }
    Ok(())
}

/// Every file under a path (itself, when it is a file) by its path
/// relative to it, with its length and FNV-1a checksum; directories as
/// entries of their own. `None` when nothing is there.
pub(super) type Snapshot = BTreeMap<String, (u64, u64)>;

/// The [`Snapshot`] of `path`.
pub(super) fn snapshot(path: &Path) -> Option<Snapshot> {
    fn checksum(bytes: &[u8]) -> u64 {
        bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3)
        })
    }
    fn walk(path: &Path, name: String, out: &mut Snapshot) {
        if path.is_dir() {
            out.insert(format!("{name}/"), (0, 0));
            let mut entries: Vec<PathBuf> = std::fs::read_dir(path)
                .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
                .unwrap_or_default();
            entries.sort();
            for p in entries {
                let n = p.file_name().unwrap_or_default().to_string_lossy();
                walk(&p, format!("{name}/{n}"), out);
            }
        } else {
            let bytes = std::fs::read(path).unwrap_or_default();
            out.insert(name, (bytes.len() as u64, checksum(&bytes)));
        }
    }
    std::fs::symlink_metadata(path).ok()?;
    let mut s = Snapshot::new();
    walk(path, String::new(), &mut s);
    Some(s)
}

/// What changed from `before` to `after`: the first few names.
fn changes(before: &Option<Snapshot>, after: &Option<Snapshot>) -> String {
    let (Some(b), Some(a)) = (before, after) else {
        return match before {
            Some(_) => "it was removed".into(),
            None => "it was created".into(),
        };
    };
    let mut names: Vec<String> = b
        .iter()
        .filter(|(k, v)| a.get(*k) != Some(v))
        .map(|(k, _)| format!("{k} changed or removed"))
        .chain(
            a.keys()
                .filter(|k| !b.contains_key(*k))
                .map(|k| format!("{k} created")),
        )
        .collect();
    names.truncate(4);
    names.join(", ")
}

/// The rule of the output directory a case broke, if it broke one: a
/// refusal (exit 2) that changed anything under `out`; a run that went
/// ahead where it must be refused; a run with `--overwrite` that lost a
/// user's file.
pub(super) fn judge(
    state: DirState,
    overwrite: bool,
    exit: Option<i32>,
    before: &Option<Snapshot>,
    out: &Path,
) -> Option<String> {
    let after = snapshot(out);
    if exit == Some(2) {
        return (after != *before).then(|| {
            format!(
                "a refusal changed the output directory ({}): {}",
                state.name(),
                changes(before, &after)
            )
        });
    }
    if state.must_refuse(overwrite) {
        return Some(format!(
            "{} ({}{}) was not refused: exit {exit:?}",
            state.flag(),
            state.name(),
            if overwrite { ", --overwrite" } else { "" }
        ));
    }
    if matches!(state, DirState::EarlierRun | DirState::UserFiles) {
        let before = before.as_ref()?;
        let after = after.unwrap_or_default();
        for (name, _) in USER_FILES {
            let key = format!("/{name}");
            if after.get(&key) != before.get(&key) {
                return Some(format!(
                    "--overwrite ({}) did not keep the user's {name}",
                    state.name()
                ));
            }
        }
    }
    None
}
