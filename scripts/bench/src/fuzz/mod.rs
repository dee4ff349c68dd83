//! `pfem-bench fuzz`: a seeded semantic fuzzer of scenes.
//!
//! Each case takes one of the small valid scenes (a footing, its
//! velocity-table and adaptive variants, a footing on two layers, a column,
//! a column of three layers, a dropped penetrator, a sliding block, a pipe),
//! parses it into a TOML tree and changes it by one class of change, drawn
//! from a seeded splitmix64 stream:
//!
//! - mutation: one to three of a number replaced by an edge value (0, −0,
//!   ±tiny, ±huge, NaN, ±inf, a power of ten times the value, its
//!   negative), an array grown, shrunk or emptied, a value of another type,
//!   a key removed, added or misspelt, a shape moved, scaled, turned inside
//!   out or replaced by a polygon of its corners in another order, a body,
//!   rigid body or material duplicated or removed, an enum string changed;
//! - layered: a soil body split at a random height into two layers that
//!   share the edge (a third of the time twice: three layers), each with
//!   the body's material or another, its spacing or another; and up to one
//!   mutation;
//! - friction: the interface of the moving rigid bodies (footing, pipe,
//!   penetrator; a third of the time every rigid body) set to Coulomb
//!   friction with μ log-uniform in 1e-15 … 1e15 or an edge value (0,
//!   1e-30, 1e-15, 1e-6, 1, 1e7, 1e15); a mutation a quarter of the time;
//! - length scale: every length, velocity and the gravity times 10^k, k in
//!   −18 … 18, with the cohesion unchanged or the scene kept similar
//!   (cohesion × s², masses, forces, moments scaled alike); a mutation a
//!   quarter of the time.
//!
//! Its output directory is put, before the run, in one of the states
//! absent, empty, holding an earlier finished run of the base scene (run
//! once, copied) with a user's notes beside it, holding a user's files (one
//! of them a `history.csv` that is not pfem's), a regular file, or the
//! earlier run resumed (`--resume`) by a scene of fewer steps than it
//! recorded; half of the fresh runs pass `--overwrite`. The mutant is
//! written out and run as `pfem run` under an address-space limit and a
//! memory budget (`--memory-gib`), its steps capped. Every case must end
//! with
//!
//! - exit 0 and finite outputs (summary.json and history.csv hold no NaN,
//!   inf or null), or
//! - exit 2 with a located message (`error: KEY: …`, the file or the
//!   directory, a fix) and every file under the output path as it was
//!   (length and checksum; an absent path stays absent), or
//! - exit 1 with a message naming the step that failed;
//!
//! and the output directory's rules must hold: an earlier run or a user's
//! files without `--overwrite`, a regular file and a short resume are
//! refused; with `--overwrite` the user's files that are not pfem's
//! survive byte for byte whatever the exit. A layered case (a split body,
//! or a base of several bodies) runs at `--parts 1`, and a share
//! (`--parts-share`) of those that ran run again at `--parts 3`: history.csv
//! and summary.json must be the same bytes. Anything else — a panic, an
//! abort, a signal, a hang past `--hang-s`, an unlocated message, a
//! non-finite output, a difference with the part count, a broken
//! output-directory rule — is a failure, and its scene is kept under
//! OUT/fuzz/failures/ to reproduce it. The tables (outcomes by class and by
//! output-directory state, exits by code, parts comparisons, slowest case,
//! peak memory, seconds) go to OUT/fuzz.md, one row per case to
//! OUT/fuzz.csv, and a chart of each case's seconds to OUT/fuzz.png.

mod case;
mod classes;
mod dirs;
mod mutate;
mod report;
#[cfg(test)]
mod tests;

use crate::common::{create_dir, io_err, write_file};
use case::{parts_differ, run_case, Call};
use dirs::{DirState, EarlierRuns};
use mutate::{mutate, Rng};
use report::report;
use std::path::{Path, PathBuf};
use std::time::Instant;
use toml::Value;

/// What to fuzz and under which limits.
#[derive(clap::Args)]
pub struct Args {
    /// Number of cases.
    #[arg(long, default_value_t = 10_000)]
    pub cases: u64,
    /// Seed of the mutation stream (the same seed gives the same cases).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Memory budget each case is validated against (`pfem run
    /// --memory-gib`): it bounds the particles a mutant may ask for.
    #[arg(long, default_value_t = 0.15)]
    pub memory_gib: f64,
    /// Address-space limit of each `pfem` process, GiB (an allocation past
    /// it aborts the case, which counts as a failure).
    #[arg(long, default_value_t = 4.0)]
    pub address_space_gib: f64,
    /// Seconds after which a case counts as a hang and is killed.
    #[arg(long, default_value_t = 120.0)]
    pub hang_s: f64,
    /// Most steps a case runs (larger `time.steps` are cut to this).
    #[arg(long, default_value_t = 2)]
    pub steps: i64,
    /// Share of the layered cases that ran whose scene is run again at
    /// `--parts 3` and compared byte for byte with its `--parts 1` run.
    #[arg(long, default_value_t = 0.25)]
    pub parts_share: f64,
    /// The pfem binary (default: the one next to this pfem-bench).
    #[arg(long)]
    pub pfem: Option<PathBuf>,
    /// Valid scenes to mutate.
    #[arg(long, num_args = 1.., default_values = [
        "tests/scenes/footing_tiny.toml",
        "tests/scenes/column_tiny.toml",
        "tests/scenes/dropped_small.toml",
        "tests/scenes/dyn_sliding_block.toml",
        "tests/scenes/table_footing.toml",
        "tests/scenes/footing_adaptive_small.toml",
        "tests/scenes/layered_footing.toml",
        "tests/scenes/layered_column.toml",
        "tests/scenes/pipe_tiny.toml",
    ])]
    pub scenes: Vec<PathBuf>,
}

/// What a case does to its base scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Class {
    /// One to three random mutations.
    Mutation,
    /// A soil body split into two or three layers, and up to one random
    /// mutation.
    Layered,
    /// Extreme interface friction on the moving rigid bodies, and a
    /// random mutation a quarter of the time.
    Friction,
    /// The whole scene at length scale 10^k, and a random mutation a
    /// quarter of the time.
    Scale,
}

impl Class {
    /// Every class, in the order of the report.
    const ALL: [Class; 4] = [
        Class::Mutation,
        Class::Layered,
        Class::Friction,
        Class::Scale,
    ];

    fn draw(rng: &mut Rng) -> Class {
        match rng.below(20) {
            0..=8 => Class::Mutation,
            9..=12 => Class::Layered,
            13..=15 => Class::Friction,
            _ => Class::Scale,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Class::Mutation => "mutation",
            Class::Layered => "layered",
            Class::Friction => "friction",
            Class::Scale => "length scale",
        }
    }
}

/// How a case ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    /// Exit 0, every output finite.
    Ran,
    /// Exit 2 with a located message.
    Refused,
    /// Exit 1 naming the failed step.
    StepFailed,
    /// A panic (exit 101 or "panicked" in stderr).
    Panic,
    /// Killed by a signal or aborted.
    Abort,
    /// Still running after `hang_s`.
    Hang,
    /// An exit-2 message without its key, file or fix, or an exit 1 that
    /// names no step.
    Unlocated,
    /// Exit 0 with NaN, inf or null in an output.
    NonFinite,
    /// A layered scene whose `--parts 3` run differs from its `--parts 1`
    /// run (exit, history.csv or summary.json).
    PartsDiffer,
    /// A refusal that changed the output directory, a run that went ahead
    /// where the directory must be refused, or an `--overwrite` that lost a
    /// user's file.
    DirRule,
}

impl Outcome {
    fn failed(self) -> bool {
        self > Outcome::StepFailed
    }

    fn name(self) -> &'static str {
        match self {
            Outcome::Ran => "exit 0, finite outputs",
            Outcome::Refused => "exit 2, located message",
            Outcome::StepFailed => "exit 1, failed step named",
            Outcome::Panic => "panic",
            Outcome::Abort => "abort / signal",
            Outcome::Hang => "hang",
            Outcome::Unlocated => "unlocated message",
            Outcome::NonFinite => "non-finite output",
            Outcome::PartsDiffer => "differs with --parts",
            Outcome::DirRule => "output-directory rule broken",
        }
    }
}

/// How one `pfem run` ended.
struct Ended {
    exit: Option<i32>,
    outcome: Outcome,
    seconds: f64,
    peak_kib: u64,
    /// The error line of stderr (or its first line).
    message: String,
}

/// One case: which scene, what was done to it and to its output
/// directory, how its run ended.
struct Case {
    index: u64,
    class: Class,
    base: String,
    state: DirState,
    overwrite: bool,
    mutations: Vec<String>,
    ended: Ended,
    /// Whether its `--parts 3` run was compared (and matched when the
    /// outcome is not [`Outcome::PartsDiffer`]).
    parts_compared: bool,
}

/// Runs the fuzzer; see the module docs.
///
/// # Errors
/// I/O on the output directory, a base scene that does not parse, a
/// failure to start `pfem`.
pub fn run(args: &Args, out: &Path) -> Result<(), pfem::Error> {
    let pfem_bin = match &args.pfem {
        Some(p) => p.clone(),
        None => std::env::current_exe()
            .map_err(io_err(Path::new("pfem-bench")))?
            .with_file_name("pfem"),
    };
    let dir = out.join("fuzz");
    let failures = dir.join("failures");
    if failures.exists() {
        std::fs::remove_dir_all(&failures).map_err(io_err(&failures))?;
    }
    create_dir(&failures)?;
    let mut bases = Vec::new();
    for p in &args.scenes {
        let text = std::fs::read_to_string(p).map_err(io_err(p))?;
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| pfem::Error::Io {
            path: p.clone(),
            source: std::io::Error::other(e.to_string()),
        })?;
        let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("scene");
        bases.push((stem.to_string(), table));
    }
    let mut earlier = EarlierRuns::new(dir.join("earlier"))?;
    let mut cases = Vec::new();
    let started = Instant::now();
    for k in 0..args.cases {
        let mut rng = Rng(args.seed.wrapping_mul(0x1000_0000_01B3) ^ k);
        let case = one_case(args, &pfem_bin, &dir, &bases, &mut earlier, k, &mut rng)?;
        if case.ended.outcome.failed() {
            eprintln!(
                "case {k} ({}, {}, {}): {} — {}\n  {}",
                case.class.name(),
                case.base,
                case.state.name(),
                case.ended.outcome.name(),
                case.mutations.join("; "),
                case.ended.message
            );
        }
        if (k + 1) % 100 == 0 {
            eprintln!("{} cases, {:.0} s", k + 1, started.elapsed().as_secs_f64());
        }
        cases.push(case);
    }
    let _ = std::fs::remove_dir_all(dir.join("case"));
    let _ = std::fs::remove_dir_all(dir.join("earlier"));
    report(args, out, &cases, started.elapsed().as_secs_f64())
}

/// Draws case `k` from `rng`, writes its scene, puts its output directory
/// into its state, runs it (at `--parts 3` too for a sampled layered case
/// that ran) and judges how it ended; a failed case's scene is kept under
/// `dir/failures/`.
fn one_case(
    args: &Args,
    pfem_bin: &Path,
    dir: &Path,
    bases: &[(String, toml::Table)],
    earlier: &mut EarlierRuns,
    k: u64,
    rng: &mut Rng,
) -> Result<Case, pfem::Error> {
    let class = Class::draw(rng);
    let (state, overwrite) = DirState::draw(rng);
    let eligible: Vec<usize> = (0..bases.len())
        .filter(|&i| class != Class::Friction || has_moving_rigid_body(&bases[i].1))
        .collect();
    let pick = if eligible.is_empty() {
        rng.below(bases.len())
    } else {
        eligible[rng.below(eligible.len())]
    };
    let (stem, base) = &bases[pick];
    let mut scene = Value::Table(base.clone());
    let mut mutations = Vec::new();
    let extra = match class {
        Class::Mutation if state == DirState::Absent => 1 + rng.below(3),
        Class::Mutation => rng.below(4),
        Class::Layered => {
            for _ in 0..1 + usize::from(rng.below(3) == 0) {
                mutations.push(classes::split_layer(&mut scene, rng));
            }
            rng.below(2)
        }
        Class::Friction | Class::Scale => {
            mutations.push(if class == Class::Friction {
                classes::friction(&mut scene, rng)
            } else {
                classes::scale(&mut scene, rng)
            });
            usize::from(rng.below(4) == 0)
        }
    };
    for _ in 0..extra {
        mutations.push(mutate(&mut scene, rng));
    }
    cap_steps(&mut scene, args.steps);
    let run = if state.needs_earlier_run() {
        Some(earlier.get(args, pfem_bin, stem, base)?)
    } else {
        None
    };
    if let (DirState::ShortResume, Some((_, done))) = (state, &run) {
        if let Some(Value::Table(t)) = scene.get_mut("time") {
            let steps = done.saturating_sub(1) as i64;
            t.insert("steps".into(), Value::Integer(steps));
            mutations.push(format!("time.steps = {steps} after {done} recorded"));
        }
    }
    let layered = class == Class::Layered || base_is_layered(base);
    let compare = layered && rng.unit() < args.parts_share;
    let case_dir = dir.join("case");
    if case_dir.exists() {
        std::fs::remove_dir_all(&case_dir).map_err(io_err(&case_dir))?;
    }
    create_dir(&case_dir)?;
    let file = case_dir.join(format!("{stem}_{k}.toml"));
    let text = toml::to_string(&scene).unwrap_or_default();
    write_file(&file, &text)?;
    let out = case_dir.join("out");
    dirs::prepare(state, &out, run.as_ref().map(|r| r.0.as_path()))?;
    let before = dirs::snapshot(&out);
    let call = Call {
        flag: state.flag(),
        out: &out,
        overwrite,
        parts: layered.then_some(1),
    };
    let mut ended = run_case(args, pfem_bin, &file, &call)?;
    if !ended.outcome.failed() {
        if let Some(broken) = dirs::judge(state, overwrite, ended.exit, &before, &out) {
            ended.outcome = Outcome::DirRule;
            ended.message = broken;
        }
    }
    let parts_compared = compare && ended.outcome == Outcome::Ran;
    if parts_compared {
        if let Some(diff) = parts_differ(args, pfem_bin, &file, &out, &case_dir.join("out3"))? {
            ended.outcome = Outcome::PartsDiffer;
            ended.message = diff;
        }
    }
    if ended.outcome.failed() {
        let name = file.file_name().unwrap_or_default();
        write_file(&dir.join("failures").join(name), &text)?;
    }
    Ok(Case {
        index: k,
        class,
        base: stem.clone(),
        state,
        overwrite,
        mutations,
        ended,
        parts_compared,
    })
}

/// Whether a base scene has a rigid body that moves (the friction class
/// varies the interfaces of footings, pipes and penetrators).
fn has_moving_rigid_body(base: &toml::Table) -> bool {
    base.get("rigid_bodies")
        .and_then(Value::as_array)
        .is_some_and(|a| a.iter().any(classes::moves))
}

/// Whether a base scene has two or more soil bodies (layers).
fn base_is_layered(base: &toml::Table) -> bool {
    base.get("bodies")
        .and_then(Value::as_array)
        .is_some_and(|a| a.len() > 1)
}

/// `time.steps` cut to `cap` when it is an integer above it.
pub(super) fn cap_steps(scene: &mut Value, cap: i64) {
    if let Some(Value::Integer(n)) = scene.get_mut("time").and_then(|t| t.get_mut("steps")) {
        if *n > cap {
            *n = cap;
        }
    }
}
