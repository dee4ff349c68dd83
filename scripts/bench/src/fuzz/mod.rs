//! `pfem-bench fuzz`: a seeded semantic fuzzer of scenes.
//!
//! Each case takes one of the small valid scenes (one of them adaptive), parses it into a TOML
//! tree and applies one to three mutations drawn from a seeded splitmix64
//! stream: a number replaced by an edge value (0, −0, ±tiny, ±huge, NaN,
//! ±inf, a power of ten times the value, its negative), an array grown,
//! shrunk or emptied, a value of another type, a key removed, added or
//! misspelt, a shape moved, scaled, turned inside out or replaced by a
//! polygon of its corners in another order, a body, rigid body or material
//! duplicated or removed, an enum string changed. The mutant is written
//! out and run as `pfem run` under an address-space limit and a memory
//! budget (`--memory-gib`), its steps capped. Every case must end with
//!
//! - exit 0 and finite outputs (summary.json and history.csv hold no NaN,
//!   inf or null), or
//! - exit 2 with a located message (`error: KEY: …`, the file, a fix), or
//! - exit 1 with a message naming the step that failed;
//!
//! anything else — a panic, an abort, a signal, a hang past `--hang-s`, an
//! unlocated message, a non-finite output — is a failure, and its scene is
//! kept under OUT/fuzz/failures/ to reproduce it. The table (cases, exits
//! by code, failures by kind, slowest case, peak memory) goes to
//! OUT/fuzz.md, one row per case to OUT/fuzz.csv, and a chart of each
//! case's seconds to OUT/fuzz.png.

mod case;
mod mutate;
mod report;

use crate::common::{create_dir, io_err, write_file};
use case::run_case;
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
    /// The pfem binary (default: the one next to this pfem-bench).
    #[arg(long)]
    pub pfem: Option<PathBuf>,
    /// Valid scenes to mutate.
    #[arg(long, num_args = 1.., default_values = [
        "tests/scenes/footing_small.toml",
        "tests/scenes/column_tiny.toml",
        "tests/scenes/dropped_small.toml",
        "tests/scenes/dyn_sliding_block.toml",
        "tests/scenes/table_footing.toml",
        "tests/scenes/footing_adaptive_small.toml",
    ])]
    pub scenes: Vec<PathBuf>,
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

/// One case: which scene, what was done to it, how its run ended.
struct Case {
    index: u64,
    base: String,
    mutations: Vec<String>,
    ended: Ended,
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
    let mut cases = Vec::new();
    let started = Instant::now();
    for k in 0..args.cases {
        let mut rng = Rng(args.seed.wrapping_mul(0x1000_0000_01B3) ^ k);
        let (stem, base) = &bases[rng.below(bases.len())];
        let mut scene = Value::Table(base.clone());
        let mut mutations = Vec::new();
        for _ in 0..1 + rng.below(3) {
            mutations.push(mutate(&mut scene, &mut rng));
        }
        cap_steps(&mut scene, args.steps);
        let case_dir = dir.join("case");
        if case_dir.exists() {
            std::fs::remove_dir_all(&case_dir).map_err(io_err(&case_dir))?;
        }
        create_dir(&case_dir)?;
        let file = case_dir.join(format!("{stem}_{k}.toml"));
        let text = toml::to_string(&scene).unwrap_or_default();
        write_file(&file, &text)?;
        let ended = run_case(args, &pfem_bin, &file, &case_dir.join("out"))?;
        if ended.outcome.failed() {
            write_file(&failures.join(file.file_name().unwrap_or_default()), &text)?;
            eprintln!(
                "case {k} ({stem}): {} — {}\n  {}",
                ended.outcome.name(),
                mutations.join("; "),
                ended.message
            );
        }
        let case = Case {
            index: k,
            base: stem.clone(),
            mutations,
            ended,
        };
        if (k + 1) % 100 == 0 {
            eprintln!("{} cases, {:.0} s", k + 1, started.elapsed().as_secs_f64());
        }
        cases.push(case);
    }
    let _ = std::fs::remove_dir_all(dir.join("case"));
    report(args, out, &cases)
}

/// `time.steps` cut to `cap` when it is an integer above it.
fn cap_steps(scene: &mut Value, cap: i64) {
    if let Some(Value::Integer(n)) = scene.get_mut("time").and_then(|t| t.get_mut("steps")) {
        if *n > cap {
            *n = cap;
        }
    }
}
