//! Helpers shared by the test binaries: fresh output directories, runs in
//! this process and through the `pfem` binary, history.csv and summary.json
//! equality, byte equality with the first difference named, and the
//! published reference values (`reference`).
#![allow(dead_code)]

pub mod reference;
pub mod vtk_pieces;

use pfem::driver::{run, RunOptions};
use pfem::report::Summary;
use pfem::scene::Scene;
use std::path::{Path, PathBuf};
use std::process::Command;

/// `CARGO_TARGET_TMPDIR/group/name`, removed if left over from an earlier
/// run (not created: a run creates its own output directory).
pub fn fresh_dir(group: &str, name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs `scene` in this process on `parts` in-process parts into `out`.
pub fn run_in_process(scene: &Scene, out: &Path, parts: usize) -> Summary {
    let opts = RunOptions {
        out: out.to_path_buf(),
        parts,
        progress: false,
        resume: false,
        overwrite: true,
    };
    run(
        scene,
        Path::new(&scene.name),
        &opts,
        &pfem::parallel::Serial,
    )
    .unwrap_or_else(|e| panic!("{}: {e}", scene.name))
    .inspect(|_| assert_summary_has_only_numbers(&out.join("summary.json")))
    .expect("one process reports")
}

/// summary.json holds no `null` anywhere (serde_json writes NaN and
/// infinities as `null`; a quantity that cannot be computed is left out or
/// refused at validation, never written as null).
pub fn assert_summary_has_only_numbers(path: &Path) {
    fn walk(v: &serde_json::Value, at: &str, path: &Path) {
        match v {
            serde_json::Value::Null => panic!("{}: {at} is null", path.display()),
            serde_json::Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    walk(x, &format!("{at}[{i}]"), path);
                }
            }
            serde_json::Value::Object(o) => {
                for (k, x) in o {
                    walk(x, &format!("{at}.{k}"), path);
                }
            }
            _ => {}
        }
    }
    let text = std::fs::read_to_string(path).unwrap();
    walk(&serde_json::from_str(&text).unwrap(), "", path);
}

/// `pfem run scene --parts parts --quiet --out out`, which must succeed.
pub fn run_binary(scene: &Path, out: &Path, parts: usize) {
    let o = Command::new(env!("CARGO_BIN_EXE_pfem"))
        .arg("run")
        .arg(scene)
        .args(["--quiet", "--parts", &parts.to_string(), "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "pfem run {} --parts {parts}: {:?}\n{}",
        scene.display(),
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    assert_summary_has_only_numbers(&out.join("summary.json"));
}

/// The summary.json of a finished run in `dir`.
pub fn read_summary(dir: &Path) -> Summary {
    let path = dir.join("summary.json");
    assert_summary_has_only_numbers(&path);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The rows of a run's adapt.csv in `dir`: each solve's particles and
/// objective, in order.
pub fn read_adapt(dir: &Path) -> Vec<(usize, f64)> {
    let path = dir.join("adapt.csv");
    pfem::driver::read_adapt_csv(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .into_iter()
        .map(|r| (r.particles, r.objective))
        .collect()
}

/// The step records of a history.csv.
pub fn read_history(path: &Path) -> pfem::output::HistoryFile {
    pfem::output::HistoryFile::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// history.csv of `a` and `b` are the same bytes (wall-clock seconds live
/// in timings.csv), and parse as the same records.
pub fn assert_history_equal(a: &Path, b: &Path) {
    assert_same_bytes(&a.join("history.csv"), &b.join("history.csv"));
    assert_eq!(
        read_history(&a.join("history.csv")),
        read_history(&b.join("history.csv"))
    );
}

/// The first leaf where two JSON values differ, as `path: a vs b`.
pub fn first_json_difference(
    a: &serde_json::Value,
    b: &serde_json::Value,
    at: &str,
) -> Option<String> {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter().find_map(|k| match (x.get(k), y.get(k)) {
                (Some(p), Some(q)) => first_json_difference(p, q, &format!("{at}.{k}")),
                (p, q) => Some(format!("{at}.{k}: {p:?} vs {q:?}")),
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (p, q))| first_json_difference(p, q, &format!("{at}[{i}]"))),
        _ => (a != b).then(|| format!("{at}: {a} vs {b}")),
    }
}

pub fn assert_summary_equal(a: &Path, b: &Path) {
    let sa = std::fs::read(a.join("summary.json")).unwrap();
    let sb = std::fs::read(b.join("summary.json")).unwrap();
    if sa != sb {
        let va: serde_json::Value = serde_json::from_slice(&sa).unwrap();
        let vb: serde_json::Value = serde_json::from_slice(&sb).unwrap();
        panic!(
            "summary.json of {} and {} differ; first at {}",
            a.display(),
            b.display(),
            first_json_difference(&va, &vb, "").unwrap_or_else(|| "formatting only".into())
        );
    }
}

pub fn assert_same_bytes(a: &Path, b: &Path) {
    let x = std::fs::read(a).unwrap_or_else(|e| panic!("{}: {e}", a.display()));
    let y = std::fs::read(b).unwrap_or_else(|e| panic!("{}: {e}", b.display()));
    if x != y {
        let at = x
            .iter()
            .zip(&y)
            .position(|(p, q)| p != q)
            .unwrap_or(x.len().min(y.len()));
        panic!(
            "{} and {} differ ({} vs {} bytes, first difference at byte {at})",
            a.display(),
            b.display(),
            x.len(),
            y.len()
        );
    }
}
