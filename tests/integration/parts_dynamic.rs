//! Decomposition independence of a dynamic run: the tiny granular column
//! with `--parts 1`, `2` and `3` writes the same summary.json, history.csv
//! and VTK files byte for byte, and two runs with the same parts are
//! byte-identical. The same holds for the column with non-associated flow
//! (ψ = 0), whose pressure iteration re-solves each step with a lagged
//! pressure gathered from the parts' elements.

use crate::common::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

const SCENE: &str = "tests/scenes/column_tiny.toml";
/// The same column, ψ = 0 by pressure iteration.
const SCENE_PSI0: &str = "tests/scenes/column_tiny_psi0.toml";
/// `steps` of the scene file.
const STEPS: usize = 40;

/// Runs the scene with `--parts parts` into a fresh directory named `name`.
fn run(name: &str, parts: usize) -> PathBuf {
    run_scene(SCENE, name, parts)
}

/// Runs `scene` with `--parts parts` into a fresh directory named `name`.
fn run_scene(scene: &str, name: &str, parts: usize) -> PathBuf {
    let out = fresh_dir("parts_dynamic", name);
    let t = Instant::now();
    run_binary(Path::new(scene), &out, parts);
    eprintln!(
        "{name}: --parts {parts} in {:.2} s",
        t.elapsed().as_secs_f64()
    );
    out
}

fn assert_same_outputs(a: &Path, b: &Path) {
    assert_history_equal(a, b);
    for d in [a, b] {
        assert_eq!(
            read_history(&d.join("history.csv")).records.len(),
            STEPS,
            "{}: history.csv rows",
            d.display()
        );
    }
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

#[test]
fn nonassociated_column_three_parts_match_one_part() {
    let one = run_scene(SCENE_PSI0, "psi0_parts1", 1);
    let three = run_scene(SCENE_PSI0, "psi0_parts3", 3);
    assert_same_outputs(&one, &three);
    // The scene does exercise the iteration: some steps need more than one solve.
    let history = read_history(&one.join("history.csv"));
    let most = history
        .records
        .iter()
        .map(|r| r.pressure_iterations)
        .max()
        .unwrap();
    assert!(most > 1, "at most {most} solves a step");
}

/// The ψ = 0 column with `[adapt]` every 5 steps
/// (tests/scenes/column_tiny_adapt.toml): the cloud grows where the
/// collapse shears, the refined and coarsened clouds and every output are
/// the same bytes on 3 parts as on 1, and the area changes by no more
/// than 0.5 % beyond the unadapted column's.
#[test]
fn dynamic_adapt_is_independent_of_parts_and_keeps_the_area() {
    let scene = "tests/scenes/column_tiny_adapt.toml";
    let one = run_scene(scene, "adapt1", 1);
    let three = run_scene(scene, "adapt3", 3);
    assert_same_outputs(&one, &three);
    assert_same_bytes(&one.join("adapt.csv"), &three.join("adapt.csv"));
    let particles: Vec<usize> = read_adapt(&one).iter().map(|r| r.0).collect();
    assert!(
        particles.last() > particles.first(),
        "the cloud did not grow: {particles:?}"
    );
    let plain = run_scene(SCENE_PSI0, "adapt_plain", 1);
    let drift = |d: &Path| {
        let h = read_history(&d.join("history.csv"));
        let (a, b) = (h.records[0].area, h.records.last().unwrap().area);
        (b - a) / a
    };
    let (adapted, unadapted) = (drift(&one), drift(&plain));
    assert!(
        adapted.abs() <= unadapted.abs() + 5e-3,
        "area change {adapted} with [adapt], {unadapted} without"
    );
}
