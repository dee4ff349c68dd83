//! Helpers shared by the output-comparison tests (resume, parts): history.csv
//! equality except the wall-clock columns, byte equality with the first
//! difference named.
#![allow(dead_code)]

use std::path::Path;

/// Wall-clock columns of history.csv: the only ones allowed to differ.
pub const TIMING_COLUMNS: [&str; 4] = ["t_mesh", "t_assemble", "t_solve", "t_output"];

/// Splits a history.csv into its header and rows of fields.
pub fn read_history(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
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

/// history.csv of `a` and `b` are identical except the timing columns:
/// same header, same rows, every other column equal as a string.
pub fn assert_history_equal(a: &Path, b: &Path) {
    let (ha, ra) = read_history(&a.join("history.csv"));
    let (hb, rb) = read_history(&b.join("history.csv"));
    assert_eq!(ha, hb, "history.csv headers differ");
    for c in TIMING_COLUMNS {
        assert!(ha.iter().any(|h| h == c), "history.csv has no column {c}");
    }
    assert_eq!(
        ha[pfem::driver::HISTORY_TIMING_COLUMNS].to_vec(),
        TIMING_COLUMNS.to_vec(),
        "HISTORY_TIMING_COLUMNS does not name the timing columns"
    );
    assert_eq!(ra.len(), rb.len(), "history.csv row counts differ");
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
