//! Decomposition independence of a dynamic run: the tiny granular column
//! with `--parts 1`, `2` and `3` writes the same summary.json and VTK files
//! byte for byte and the same history.csv except the wall-clock timing
//! columns; two runs with the same parts are byte-identical.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const SCENE: &str = "tests/scenes/column_tiny.toml";
/// `steps` of the scene file.
const STEPS: usize = 40;
/// Wall-clock columns of history.csv: the only ones allowed to differ.
const TIMING_COLUMNS: [&str; 4] = ["t_mesh", "t_assemble", "t_solve", "t_output"];

/// Runs the scene with `--parts parts` into a fresh directory named `name`.
fn run(name: &str, parts: usize) -> PathBuf {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("parts_dynamic")
        .join(name);
    let _ = std::fs::remove_dir_all(&out);
    let t = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_pfem"))
        .arg("run")
        .arg(SCENE)
        .arg("--out")
        .arg(&out)
        .arg("--parts")
        .arg(parts.to_string())
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "--parts {parts}: {:?}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    eprintln!(
        "{name}: --parts {parts} in {:.2} s",
        t.elapsed().as_secs_f64()
    );
    out
}

fn read_history(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

fn assert_history_equal(a: &Path, b: &Path) {
    let (ha, ra) = read_history(&a.join("history.csv"));
    let (hb, rb) = read_history(&b.join("history.csv"));
    assert_eq!(ha, hb, "history.csv headers differ");
    for c in TIMING_COLUMNS {
        assert!(ha.iter().any(|h| h == c), "history.csv has no column {c}");
    }
    assert_eq!(ra.len(), STEPS, "{}: history.csv rows", a.display());
    assert_eq!(rb.len(), STEPS, "{}: history.csv rows", b.display());
    for (i, (x, y)) in ra.iter().zip(&rb).enumerate() {
        assert_eq!(x.len(), ha.len(), "{}: row {} width", a.display(), i + 1);
        assert_eq!(y.len(), ha.len(), "{}: row {} width", b.display(), i + 1);
        for (k, name) in ha.iter().enumerate() {
            if TIMING_COLUMNS.contains(&name.as_str()) {
                continue;
            }
            assert_eq!(
                x[k],
                y[k],
                "history.csv row {} (step {}), column {name}: {} has {}, {} has {}",
                i + 1,
                x[0],
                a.display(),
                x[k],
                b.display(),
                y[k]
            );
        }
    }
}

/// The first leaf where two JSON values differ, as `path: a vs b`.
fn first_json_difference(a: &serde_json::Value, b: &serde_json::Value, at: &str) -> Option<String> {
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

fn assert_summary_equal(a: &Path, b: &Path) {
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

fn assert_same_bytes(a: &Path, b: &Path) {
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

fn assert_same_outputs(a: &Path, b: &Path) {
    assert_history_equal(a, b);
    assert_summary_equal(a, b);
    let last = format!("particles_{STEPS:05}.vtu");
    assert_same_bytes(&a.join(&last), &b.join(&last));
    let rigid = format!("rigid_{STEPS:05}.vtu");
    assert_same_bytes(&a.join(&rigid), &b.join(&rigid));
    assert_same_bytes(&a.join("series.pvd"), &b.join("series.pvd"));
}

#[test]
fn two_and_three_parts_match_one_part() {
    let one = run("parts1", 1);
    for p in [2, 3] {
        let other = run(&format!("parts{p}"), p);
        assert_same_outputs(&one, &other);
    }
}

#[test]
fn same_parts_twice_is_byte_identical() {
    for p in [1, 3] {
        let a = run(&format!("twice{p}_a"), p);
        let b = run(&format!("twice{p}_b"), p);
        assert_same_bytes(&a.join("summary.json"), &b.join("summary.json"));
        assert_same_outputs(&a, &b);
    }
}
