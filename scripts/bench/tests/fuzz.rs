//! The semantic scene fuzzer (`pfem-bench fuzz`, scripts/bench/src/fuzz/)
//! on 500 seeded cases under a memory budget and an address-space limit:
//! every case ends with exit 0 and finite outputs, exit 2 with a located
//! message and nothing written, or exit 1 naming the failed step — no
//! panic, abort, hang or non-finite output. The 10,000-case run is the
//! benchmark (`pfem-bench fuzz`, BENCHMARKS.md "Scene fuzzer").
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
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), CASES);
    let allowed = [
        ("0", "exit 0, finite outputs"),
        ("2", "exit 2, located message"),
        ("1", "exit 1, failed step named"),
    ];
    let mut counts = [0usize; 3];
    for r in &rows {
        let (exit, outcome) = (&r[3], &r[4]);
        let k = allowed
            .iter()
            .position(|(e, o)| *e == exit && *o == outcome)
            .unwrap_or_else(|| panic!("case {}: exit {exit}, {outcome}: {}", &r[0], &r[7]));
        counts[k] += 1;
    }
    // The mutations reach both sides: scenes that run and scenes refused.
    assert!(counts[0] >= 10 && counts[1] >= 250, "{counts:?}");
}
