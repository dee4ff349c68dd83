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

use crate::common::{create_dir, io_err, write_file, write_table};
use crate::table::Markdown;
use pfem::output::{line_chart, Curve};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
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

const IN_MEMORY: &str = "a CSV record writes to memory";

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

/// splitmix64 stream.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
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

/// Runs `pfem run file` and classifies how it ended.
fn run_case(args: &Args, pfem_bin: &Path, file: &Path, out: &Path) -> Result<Ended, pfem::Error> {
    let start = Instant::now();
    let mut child = Command::new(pfem_bin)
        .arg("run")
        .arg(file)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .arg("--overwrite")
        .arg("--memory-gib")
        .arg(args.memory_gib.to_string())
        .arg("--disk-gib")
        .arg("1")
        .env("RAYON_NUM_THREADS", "1")
        .env("RUST_BACKTRACE", "0")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|source| pfem::Error::Io {
            path: pfem_bin.to_path_buf(),
            source,
        })?;
    let pid = rustix::process::Pid::from_raw(child.id() as i32);
    let bytes = (args.address_space_gib * 1024.0 * 1024.0 * 1024.0) as u64;
    let _ = rustix::process::prlimit(
        pid,
        rustix::process::Resource::As,
        rustix::process::Rlimit {
            current: Some(bytes),
            maximum: Some(bytes),
        },
    );
    let status_file = format!("/proc/{}/status", child.id());
    let mut stderr = child.stderr.take();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(e) = stderr.as_mut() {
            let _ = std::io::Read::read_to_string(e, &mut s);
        }
        s
    });
    let mut peak_kib = 0;
    let mut hung = false;
    let status = loop {
        if let Ok(text) = std::fs::read_to_string(&status_file) {
            if let Some(kib) = text
                .lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
            {
                peak_kib = peak_kib.max(kib);
            }
        }
        match child.try_wait() {
            Ok(Some(status)) => break Some(status),
            Ok(None) if start.elapsed().as_secs_f64() > args.hang_s => {
                let _ = child.kill();
                let _ = child.wait();
                hung = true;
                break None;
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(_) => break None,
        }
    };
    let seconds = start.elapsed().as_secs_f64();
    let err = reader.join().unwrap_or_default();
    let exit = status.and_then(|s| s.code());
    // The error's own line: a run may print progress (adapt cycles) first.
    let first = err
        .lines()
        .find(|l| l.starts_with("error"))
        .or_else(|| err.lines().next())
        .unwrap_or_default()
        .to_string();
    let file_name = file.display().to_string();
    let outcome = if hung {
        Outcome::Hang
    } else if err.contains("panicked") || exit == Some(101) {
        Outcome::Panic
    } else {
        match exit {
            Some(0) => {
                if outputs_finite(out) {
                    Outcome::Ran
                } else {
                    Outcome::NonFinite
                }
            }
            Some(2) => {
                let key = first
                    .strip_prefix("error: ")
                    .and_then(|r| r.split(": ").next())
                    .unwrap_or_default();
                if !key.is_empty()
                    && !key.contains(' ')
                    && err.contains(&file_name)
                    && err.contains("fix:")
                    && !out.exists()
                {
                    Outcome::Refused
                } else {
                    Outcome::Unlocated
                }
            }
            Some(1) if first.contains("step ") => Outcome::StepFailed,
            Some(1) => Outcome::Unlocated,
            _ => Outcome::Abort,
        }
    };
    Ok(Ended {
        exit,
        outcome,
        seconds,
        peak_kib,
        message: first,
    })
}

/// Whether summary.json and history.csv in `out` hold only finite numbers
/// (no NaN, inf or null).
fn outputs_finite(out: &Path) -> bool {
    let Ok(summary) = std::fs::read_to_string(out.join("summary.json")) else {
        return false;
    };
    let Ok(json) = serde_json::from_str::<serde_json::Value>(&summary) else {
        return false;
    };
    fn finite(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Null => false,
            serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
            serde_json::Value::Array(a) => a.iter().all(finite),
            serde_json::Value::Object(o) => o.values().all(finite),
            _ => true,
        }
    }
    if !finite(&json) {
        return false;
    }
    match std::fs::read_to_string(out.join("history.csv")) {
        Ok(h) => h.lines().skip(1).all(|l| {
            l.split(',').all(|c| {
                let lc = c.to_ascii_lowercase();
                !(lc.contains("nan") || lc.contains("inf"))
            })
        }),
        Err(_) => true,
    }
}

/// Paths of the values of `v` that `keep` selects, in pre-order (a
/// table or array before what it holds).
fn paths(v: &Value, keep: fn(&Value) -> bool) -> Vec<Vec<Step>> {
    fn walk(v: &Value, keep: fn(&Value) -> bool, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
        if keep(v) {
            out.push(path.clone());
        }
        let children: Vec<(Step, &Value)> = match v {
            Value::Table(t) => t.iter().map(|(k, w)| (Step::Key(k.clone()), w)).collect(),
            Value::Array(a) => a
                .iter()
                .enumerate()
                .map(|(i, w)| (Step::Index(i), w))
                .collect(),
            _ => Vec::new(),
        };
        for (step, w) in children {
            path.push(step);
            walk(w, keep, path, out);
            path.pop();
        }
    }
    let mut out = Vec::new();
    walk(v, keep, &mut Vec::new(), &mut out);
    out
}

/// A number, string or boolean.
fn is_leaf(v: &Value) -> bool {
    !v.is_table() && !v.is_array()
}

/// One step of a path into a TOML tree.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

fn show(path: &[Step]) -> String {
    let mut s = String::new();
    for p in path {
        match p {
            Step::Key(k) if s.is_empty() => s.push_str(k),
            Step::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Step::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn at<'v>(v: &'v mut Value, path: &[Step]) -> Option<&'v mut Value> {
    let mut cur = v;
    for p in path {
        cur = match p {
            Step::Key(k) => cur.as_table_mut()?.get_mut(k)?,
            Step::Index(i) => cur.as_array_mut()?.get_mut(*i)?,
        };
    }
    Some(cur)
}

/// Applies one random mutation; returns what it did.
fn mutate(scene: &mut Value, rng: &mut Rng) -> String {
    match rng.below(10) {
        0..=3 => number(scene, rng),
        4 => array_length(scene, rng),
        5 => retype(scene, rng),
        6 => key(scene, rng),
        7 => geometry(scene, rng),
        8 => tables(scene, rng),
        _ => enum_string(scene, rng),
    }
}

/// A number replaced by an edge value.
fn number(scene: &mut Value, rng: &mut Rng) -> String {
    let nums = paths(scene, |v| v.is_float() || v.is_integer());
    if nums.is_empty() {
        return "no number".into();
    }
    let path = &nums[rng.below(nums.len())];
    let Some(v) = at(scene, path) else {
        return "gone".into();
    };
    let x = match v {
        Value::Float(x) => *x,
        Value::Integer(i) => *i as f64,
        _ => 0.0,
    };
    let new = match rng.below(16) {
        0 => Value::Float(0.0),
        1 => Value::Float(-0.0),
        2 => Value::Float(-x),
        3 => Value::Float(f64::NAN),
        4 => Value::Float(if rng.below(2) == 0 {
            f64::INFINITY
        } else {
            f64::NEG_INFINITY
        }),
        5 => Value::Float(1e-300 * if rng.below(2) == 0 { 1.0 } else { -1.0 }),
        6 => Value::Float(1e300),
        7 => Value::Integer(0),
        8 => Value::Integer(-1),
        9 => Value::Integer([i64::MAX, 1 << 32, 1 << 31, 1_000_000][rng.below(4)]),
        10 => Value::Float(x * 2.0 + 1e-3),
        11 => Value::Float(x * (0.5 + rng.unit())),
        _ => {
            let k = rng.below(31) as i32 - 15;
            Value::Float(x * 10f64.powi(k))
        }
    };
    let shown = format!("{} = {new}", show(path));
    *v = new;
    shown
}

/// An array grown, shrunk or emptied.
fn array_length(scene: &mut Value, rng: &mut Rng) -> String {
    let arrays = paths(scene, Value::is_array);
    if arrays.is_empty() {
        return "no array".into();
    }
    let path = &arrays[rng.below(arrays.len())];
    let Some(Value::Array(a)) = at(scene, path) else {
        return "gone".into();
    };
    let what = match rng.below(4) {
        0 if !a.is_empty() => {
            let last = a[a.len() - 1].clone();
            a.push(last);
            "grown by one"
        }
        1 if !a.is_empty() => {
            a.pop();
            "shrunk by one"
        }
        2 => {
            a.clear();
            "emptied"
        }
        _ if !a.is_empty() => {
            let first = a[0].clone();
            for _ in 0..10 {
                a.push(first.clone());
            }
            "grown by ten"
        }
        _ => "left empty",
    };
    format!("{} {what}", show(path))
}

/// A leaf of another type.
fn retype(scene: &mut Value, rng: &mut Rng) -> String {
    let all = paths(scene, is_leaf);
    if all.is_empty() {
        return "no leaf".into();
    }
    let path = &all[rng.below(all.len())];
    let Some(v) = at(scene, path) else {
        return "gone".into();
    };
    let new = match rng.below(4) {
        0 => Value::String("x".into()),
        1 => Value::Boolean(true),
        2 => Value::Table(toml::Table::new()),
        _ => Value::Array(vec![v.clone(), v.clone()]),
    };
    let shown = format!("{} retyped to {}", show(path), new.type_str());
    *v = new;
    shown
}

/// A key removed, added or misspelt.
fn key(scene: &mut Value, rng: &mut Rng) -> String {
    let tables = paths(scene, Value::is_table);
    let path = &tables[rng.below(tables.len())];
    let Some(Value::Table(t)) = at(scene, path) else {
        return "gone".into();
    };
    let keys: Vec<String> = t.keys().cloned().collect();
    match rng.below(3) {
        0 if !keys.is_empty() => {
            let k = &keys[rng.below(keys.len())];
            t.remove(k);
            format!("{}.{k} removed", show(path))
        }
        1 if !keys.is_empty() => {
            let k = keys[rng.below(keys.len())].clone();
            if let Some(v) = t.remove(&k) {
                let mut m = k.clone();
                m.push('s');
                t.insert(m.clone(), v);
                return format!("{}.{k} misspelt {m}", show(path));
            }
            "gone".into()
        }
        _ => {
            t.insert("extra".into(), Value::Integer(1));
            format!("{}.extra added", show(path))
        }
    }
}

/// A shape moved, scaled, inverted or replaced by a reordered polygon.
fn geometry(scene: &mut Value, rng: &mut Rng) -> String {
    let mut shapes = Vec::new();
    for list in ["bodies", "rigid_bodies"] {
        if let Some(Value::Array(a)) = scene.get(list) {
            for i in 0..a.len() {
                shapes.push(vec![
                    Step::Key(list.into()),
                    Step::Index(i),
                    Step::Key("shape".into()),
                ]);
            }
        }
    }
    if shapes.is_empty() {
        return "no shape".into();
    }
    let path = &shapes[rng.below(shapes.len())];
    let Some(Value::Table(shape)) = at(scene, path) else {
        return "gone".into();
    };
    let scale = [1e-6, 0.1, 0.5, 2.0, 10.0, 1e6][rng.below(6)];
    let shift =
        [0.01, 0.5, 1.0, 10.0, 1e6][rng.below(5)] * if rng.below(2) == 0 { 1.0 } else { -1.0 };
    let axis = rng.below(2);
    let how = rng.below(4);
    let point = |p: &mut Value, f: &dyn Fn(f64, usize) -> f64| {
        if let Value::Array(xy) = p {
            for (k, c) in xy.iter_mut().enumerate() {
                if let Some(x) = c.as_float().or(c.as_integer().map(|i| i as f64)) {
                    *c = Value::Float(f(x, k));
                }
            }
        }
    };
    let apply = |shape: &mut toml::Table, f: &dyn Fn(f64, usize) -> f64| {
        for (_, kind) in shape.iter_mut() {
            if let Value::Table(t) = kind {
                for (k, v) in t.iter_mut() {
                    match k.as_str() {
                        "min" | "max" | "center" => point(v, f),
                        "points" => {
                            if let Value::Array(ps) = v {
                                for p in ps {
                                    point(p, f);
                                }
                            }
                        }
                        "radius" => {
                            if let Some(r) = v.as_float() {
                                *v = Value::Float(r * scale);
                            }
                        }
                        _ => {}
                    }
                }
            }
        }
    };
    match how {
        0 => {
            apply(shape, &|x, k| if k == axis { x + shift } else { x });
            format!("{} moved by {shift} along axis {axis}", show(path))
        }
        1 => {
            apply(shape, &|x, _| x * scale);
            format!("{} scaled by {scale}", show(path))
        }
        2 => {
            if let Some(Value::Table(r)) = shape.get_mut("rectangle") {
                let min = r.remove("min");
                let max = r.remove("max");
                if let (Some(a), Some(b)) = (min, max) {
                    r.insert("min".into(), b);
                    r.insert("max".into(), a);
                }
            }
            format!("{} turned inside out", show(path))
        }
        _ => {
            let corners = shape.get("rectangle").and_then(|r| {
                Some((
                    r.get("min")?.as_array()?.clone(),
                    r.get("max")?.as_array()?.clone(),
                ))
            });
            let corner = |a: &[Value], k: usize| {
                a.get(k)
                    .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
            };
            let corners = corners.and_then(|(lo, hi)| {
                Some((
                    corner(&lo, 0)?,
                    corner(&lo, 1)?,
                    corner(&hi, 0)?,
                    corner(&hi, 1)?,
                ))
            });
            if let Some((x0, y0, x1, y1)) = corners {
                let mut pts = vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
                let order = rng.below(3);
                match order {
                    0 => pts.reverse(),
                    1 => pts.swap(1, 2),
                    _ => pts.push([0.5 * (x0 + x1), y1 + (y1 - y0) * rng.unit()]),
                }
                let arr = Value::Array(
                    pts.iter()
                        .map(|p| Value::Array(vec![Value::Float(p[0]), Value::Float(p[1])]))
                        .collect(),
                );
                let mut poly = toml::Table::new();
                poly.insert("points".into(), arr);
                shape.clear();
                shape.insert("polygon".into(), Value::Table(poly));
                format!("{} as a polygon (order {order})", show(path))
            } else {
                apply(shape, &|x, k| if k == axis { -x } else { x });
                format!("{} mirrored", show(path))
            }
        }
    }
}

/// A body, rigid body or material duplicated or removed.
fn tables(scene: &mut Value, rng: &mut Rng) -> String {
    let list = ["bodies", "rigid_bodies", "materials"][rng.below(3)];
    let Some(Value::Array(a)) = scene.get_mut(list) else {
        return format!("no {list}");
    };
    if a.is_empty() {
        return format!("{list} empty");
    }
    let i = rng.below(a.len());
    match rng.below(3) {
        0 => {
            a.remove(i);
            format!("{list}[{i}] removed")
        }
        1 => {
            let copy = a[i].clone();
            a.push(copy);
            format!("{list}[{i}] duplicated")
        }
        _ => {
            let mut copy = a[i].clone();
            if let Some(Value::String(n)) = copy.get_mut("name") {
                n.push_str("_copy");
            }
            a.push(copy);
            format!("{list}[{i}] copied under a new name")
        }
    }
}

/// An enum string changed.
fn enum_string(scene: &mut Value, rng: &mut Rng) -> String {
    let choices: [(&[&str], &[&str]); 5] = [
        (&["mode"], &["dynamic", "quasi-static", "static"]),
        (&["mesh", "element"], &["t3", "t6", "t10"]),
        (
            &["materials", "0", "model"],
            &["tresca", "mohr-coulomb", "drucker-prager", "cam-clay"],
        ),
        (
            &["rigid_bodies", "0", "interface"],
            &["smooth", "rough", "sticky"],
        ),
        (
            &["rigid_bodies", "0", "motion"],
            &["free", "prescribed", "fixed"],
        ),
    ];
    let (path, values) = choices[rng.below(choices.len())];
    let steps: Vec<Step> = path
        .iter()
        .map(|p| match p.parse::<usize>() {
            Ok(i) => Step::Index(i),
            Err(_) => Step::Key((*p).into()),
        })
        .collect();
    let value = values[rng.below(values.len())];
    let (parent, last) = steps.split_at(steps.len() - 1);
    match (at(scene, parent), &last[0]) {
        (Some(Value::Table(t)), Step::Key(k)) => {
            t.insert(k.clone(), Value::String(value.into()));
            format!("{} = \"{value}\"", show(&steps))
        }
        _ => format!("no {}", show(parent)),
    }
}

/// Writes the table, the CSV and the chart.
fn report(args: &Args, out: &Path, cases: &[Case]) -> Result<(), pfem::Error> {
    let mut by_outcome: BTreeMap<Outcome, usize> = BTreeMap::new();
    let mut by_exit: BTreeMap<String, usize> = BTreeMap::new();
    for c in cases {
        *by_outcome.entry(c.ended.outcome).or_default() += 1;
        let e = c
            .ended
            .exit
            .map_or("signal / killed".to_string(), |e| format!("exit {e}"));
        *by_exit.entry(e).or_default() += 1;
    }
    let slowest = cases
        .iter()
        .max_by(|a, b| a.ended.seconds.total_cmp(&b.ended.seconds));
    let peak = cases.iter().map(|c| c.ended.peak_kib).max().unwrap_or(0);
    let failed = cases.iter().filter(|c| c.ended.outcome.failed()).count();
    let mut t = Markdown::new(&["outcome", "cases"]);
    for (o, n) in &by_outcome {
        t.row(&[o.name().to_string(), n.to_string()]);
    }
    for (e, n) in &by_exit {
        t.row(&[e.clone(), n.to_string()]);
    }
    let mut text = format!(
        "{} cases (seed {}, memory budget {} GiB, address space {} GiB, ≤ {} steps each): \
         {failed} failed (panic, abort, hang, unlocated message or non-finite output)\n\n{t}\n",
        cases.len(),
        args.seed,
        args.memory_gib,
        args.address_space_gib,
        args.steps
    );
    if let Some(s) = slowest {
        text.push_str(&format!(
            "slowest case: {} ({}, {}) {:.2} s, {}\n",
            s.index,
            s.base,
            s.mutations.join("; "),
            s.ended.seconds,
            s.ended.outcome.name()
        ));
    }
    text.push_str(&format!(
        "peak memory of a case: {:.1} MiB; total {:.0} s\n",
        peak as f64 / 1024.0,
        cases.iter().map(|c| c.ended.seconds).sum::<f64>()
    ));
    println!("{text}");
    create_dir(out)?;
    let md = write_table(out, "fuzz", &text)?;
    let csv_path = out.join("fuzz.csv");
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "case",
        "base",
        "mutations",
        "exit",
        "outcome",
        "seconds",
        "peak_kib",
        "message",
    ])
    .expect(IN_MEMORY);
    for c in cases {
        w.write_record([
            c.index.to_string(),
            c.base.clone(),
            c.mutations.join("; "),
            c.ended.exit.map_or("-".into(), |e| e.to_string()),
            c.ended.outcome.name().to_string(),
            format!("{:.4}", c.ended.seconds),
            c.ended.peak_kib.to_string(),
            c.ended.message.clone(),
        ])
        .expect(IN_MEMORY);
    }
    write_file(&csv_path, w.into_inner().expect(IN_MEMORY))?;
    // Each outcome's seconds sorted: the share of its cases (x) that took
    // at most y seconds.
    let curves: Vec<Curve> = by_outcome
        .keys()
        .map(|o| {
            let mut s: Vec<f64> = cases
                .iter()
                .filter(|c| c.ended.outcome == *o)
                .map(|c| c.ended.seconds.max(1e-4))
                .collect();
            s.sort_by(f64::total_cmp);
            let n = s.len() as f64;
            Curve {
                name: format!("{} ({})", o.name(), s.len()),
                points: s
                    .iter()
                    .enumerate()
                    .map(|(i, &t)| (100.0 * (i as f64 + 1.0) / n, t))
                    .collect(),
            }
        })
        .collect();
    let png = out.join("fuzz.png");
    line_chart(
        &png,
        "Scene fuzzer: seconds per case, sorted, by outcome",
        "share of the outcome's cases (%)",
        "seconds",
        &curves,
        false,
        true,
    )?;
    println!(
        "wrote {}, {} and {}",
        md.display(),
        csv_path.display(),
        png.display()
    );
    if failed > 0 {
        return Err(pfem::Error::Mesh {
            step: 0,
            message: format!(
                "{failed} fuzz case(s) failed; their scenes are in {}",
                out.join("fuzz/failures").display()
            ),
        });
    }
    Ok(())
}
