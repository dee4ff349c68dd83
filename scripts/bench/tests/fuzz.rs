//! The semantic scene fuzzer (`pfem-bench fuzz`, scripts/bench/src/fuzz/)
//! on 500 seeded cases of one step under a memory budget and an
//! address-space limit: every case ends with exit 0 and finite outputs,
//! exit 2 with a located message and its output path as it was, or exit 1
//! naming the failed step — no panic, abort, hang, non-finite output,
//! difference between `--parts 1` and `--parts 3` on a layered scene, or
//! broken output-directory rule — and each class of change and each state
//! of the output directory is reached. The 10,000-case run of two steps is
//! the benchmark (`pfem-bench fuzz`, BENCHMARKS.md "Scene fuzzer").
//!
//! The cases run the release `pfem` binary of the workspace's target
//! directory (`cargo build --release --bin pfem`), from the repository root
//! where the base scenes are.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Cases run in CI.
const CASES: usize = 500;

/// The `pfem` binary beside this test's target directory: the test runs
/// from `target/release/deps/`, the binary is `target/release/pfem`.
fn pfem_bin() -> PathBuf {
    let exe = std::env::current_exe().expect("the test knows its own path");
    let bin = exe
        .parent()
        .and_then(Path::parent)
        .map(|d| d.join(format!("pfem{}", std::env::consts::EXE_SUFFIX)))
        .expect("the test runs from target/PROFILE/deps");
    assert!(
        bin.is_file(),
        "{} is missing: build it first (`cargo build --release --bin pfem` for `cargo test --release`)",
        bin.display()
    );
    bin
}

/// An empty directory for this test's outputs.
fn fresh_dir() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("fuzz")
        .join("ci");
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn five_hundred_mutated_scenes_end_in_a_result_or_a_located_refusal() {
    let out = fresh_dir();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let status = Command::new(env!("CARGO_BIN_EXE_pfem-bench"))
        .current_dir(&root)
        .arg("--out")
        .arg(&out)
        .args(["fuzz", "--cases", &CASES.to_string(), "--seed", "2026"])
        // One step a case keeps the test short; the benchmark runs two.
        .args(["--steps", "1"])
        .args([
            "--memory-gib",
            "0.15",
            "--address-space-gib",
            "4",
            "--hang-s",
            "120",
        ])
        .arg("--pfem")
        .arg(pfem_bin())
        .stdout(std::process::Stdio::null())
        .status()
        .unwrap();
    let failures: Vec<String> = std::fs::read_dir(out.join("fuzz/failures"))
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path().display().to_string()))
                .collect()
        })
        .unwrap_or_default();
    assert!(status.success(), "fuzz failures: {failures:?}");
    let mut csv = csv::Reader::from_path(out.join("fuzz.csv")).unwrap();
    let header = csv.headers().unwrap().clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("fuzz.csv has no column {name}"))
    };
    let (class, dir, overwrite, compared) = (
        col("class"),
        col("output_dir"),
        col("overwrite"),
        col("parts_compared"),
    );
    let (mutations, exit, outcome, message) = (
        col("mutations"),
        col("exit"),
        col("outcome"),
        col("message"),
    );
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), CASES);
    let allowed = [
        ("0", "exit 0, finite outputs"),
        ("2", "exit 2, located message"),
        ("1", "exit 1, failed step named"),
    ];
    let mut counts = [0usize; 3];
    for r in &rows {
        let k = allowed
            .iter()
            .position(|(e, o)| *e == &r[exit] && *o == &r[outcome])
            .unwrap_or_else(|| {
                panic!(
                    "case {}: exit {}, {}: {}",
                    &r[0], &r[exit], &r[outcome], &r[message]
                )
            });
        counts[k] += 1;
    }
    // The changes reach both sides: scenes that run and scenes refused.
    assert!(counts[0] >= 50 && counts[1] >= 250, "{counts:?}");
    let n = |keep: &dyn Fn(&csv::StringRecord) -> bool| rows.iter().filter(|r| keep(r)).count();
    // Each class runs scenes, not only refusals.
    for c in ["mutation", "layered", "friction", "length scale"] {
        let ran = n(&|r| &r[class] == c && &r[exit] == "0");
        assert!(ran >= 10, "{c}: {ran} cases ran");
    }
    // The extremes of the length scale and of the friction run too.
    let number_after = |r: &csv::StringRecord, key: &str| -> Option<f64> {
        let rest = &r[mutations][r[mutations].find(key)? + key.len()..];
        let end = rest.find([',', ' ', ';']).unwrap_or(rest.len());
        rest[..end].parse().ok()
    };
    let ran_with = |key: &str, keep: &dyn Fn(f64) -> bool| {
        n(&|r| &r[exit] == "0" && number_after(r, key).is_some_and(keep))
    };
    let tiny = ran_with("lengths × ", &|s| s <= 1e-15);
    let huge = ran_with("lengths × ", &|s| s >= 1e15);
    let rough = ran_with("friction = ", &|mu| mu >= 1e7);
    assert!(
        tiny >= 1 && huge >= 1 && rough >= 1,
        "{tiny} {huge} {rough}"
    );
    // Every output-directory state is tried; the fresh runs into an earlier
    // run's or a user's files with --overwrite went ahead (and kept the
    // user's files) at least once each.
    for state in [
        "absent",
        "empty directory",
        "an earlier run's files",
        "a user's files",
        "a regular file",
        "--resume with fewer steps",
    ] {
        assert!(n(&|r| &r[dir] == state) >= 10, "{state}: under 10 cases");
    }
    for state in ["an earlier run's files", "a user's files"] {
        let ran = n(&|r| &r[dir] == state && &r[overwrite] == "true" && &r[exit] == "0");
        assert!(ran >= 1, "{state} with --overwrite: no case ran");
    }
    // Layered cases were run again at --parts 3 and matched.
    assert!(n(&|r| &r[compared] == "true") >= 5);
}
