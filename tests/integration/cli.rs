//! The `pfem` binary on good and bad scenes: exit codes, messages, and
//! nothing written for bad input.

use std::path::PathBuf;
use std::process::Command;

fn pfem() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pfem"))
}

fn bad_scenes() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir("tests/bad_scenes")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

/// Longest first line of a scene error: a message states the problem in a
/// sentence (a number once printed as 402 digits).
const MAX_MESSAGE: usize = 400;

/// Seconds a refusal may take before it counts as a hang: the work bounds
/// are O(1) and checked before anything is scanned, so a refusal takes
/// milliseconds; this guard only catches a check that walks a lattice or
/// samples an outline without bound (once 9 s and forever).
const HANG_S: f64 = 10.0;

#[test]
fn check_rejects_every_bad_scene_with_exit_2_naming_file_and_key() {
    let scenes = bad_scenes();
    assert!(scenes.len() >= 60);
    for path in scenes {
        let start = std::time::Instant::now();
        let out = pfem().arg("check").arg(&path).output().unwrap();
        let took = start.elapsed().as_secs_f64();
        assert!(took < HANG_S, "{}: check took {took:.1} s", path.display());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{}: exit {:?}\n{err}",
            path.display(),
            out.status.code()
        );
        assert!(
            err.contains(&path.display().to_string()),
            "{}: message does not name the file:\n{err}",
            path.display()
        );
        assert!(
            err.contains("fix:"),
            "{}: no fix in:\n{err}",
            path.display()
        );
        assert!(
            !err.contains("panicked"),
            "{}: panic:\n{err}",
            path.display()
        );
        // The key path is named: `error: <key>: …`.
        let first = err.lines().next().unwrap_or_default();
        let key = first
            .trim_start_matches("error: ")
            .split(": ")
            .next()
            .unwrap_or_default();
        assert!(
            !key.is_empty() && !key.contains(' '),
            "{}: no key in {first:?}",
            path.display()
        );
        assert!(
            first.chars().count() <= MAX_MESSAGE,
            "{}: a {}-character message",
            path.display(),
            first.chars().count()
        );
        assert!(
            out.stdout.is_empty(),
            "{}: check printed a result for a bad scene",
            path.display()
        );
    }
}

#[test]
fn run_on_a_bad_scene_writes_nothing() {
    let tmp = crate::common::fresh_dir("cli", "bad_scenes");
    for path in bad_scenes() {
        let out_dir = tmp.join(path.file_stem().unwrap());
        let start = std::time::Instant::now();
        let out = pfem()
            .arg("run")
            .arg(&path)
            .arg("--out")
            .arg(&out_dir)
            .output()
            .unwrap();
        let took = start.elapsed().as_secs_f64();
        assert!(took < HANG_S, "{}: run took {took:.1} s", path.display());
        assert_eq!(out.status.code(), Some(2), "{}", path.display());
        assert!(
            !out_dir.exists(),
            "{}: output directory created for a bad scene",
            path.display()
        );
    }
}

#[test]
fn check_prints_the_model_of_a_good_scene() {
    let out = pfem()
        .args(["check", "tests/scenes/footing_small.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    for key in ["particles", "elements", "cones", "unknowns"] {
        let line = text
            .lines()
            .find(|l| l.starts_with(key))
            .unwrap_or_else(|| panic!("no {key} line in\n{text}"));
        let n: usize = line.split_whitespace().nth(1).unwrap().parse().unwrap();
        assert!(n > 0, "{line}");
    }
}

/// Rigid-body motion errors (issue 4) name the key that is wrong.
#[test]
fn rigid_body_motion_errors_name_their_key() {
    let cases = [
        (
            "free_zero_mass",
            "rigid_bodies[0].mass",
            "mass of a free body must be > 0",
        ),
        ("free_no_mass", "rigid_bodies[0].motion", "has no mass"),
        (
            "free_quasi_static",
            "rigid_bodies[0].motion",
            "quasi-static",
        ),
        ("free_overlapping_soil", "rigid_bodies[0].shape", "overlaps"),
        (
            "rigid_overlapping_soil",
            "rigid_bodies[0].shape",
            "overlaps",
        ),
        (
            "velocity_table_unordered",
            "rigid_bodies[0].velocity_table[2]",
            "increase strictly",
        ),
        ("velocity_and_table", "rigid_bodies[0].velocity", "not both"),
        (
            "dilatancy_strain_davis",
            "materials[0].dilatancy_strain",
            "pressure-iteration",
        ),
        (
            "prescribed_with_mass",
            "rigid_bodies[0].mass",
            "free rigid bodies only",
        ),
    ];
    for (file, key, words) in cases {
        let path = format!("tests/bad_scenes/{file}.toml");
        let out = pfem().arg("check").arg(&path).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{path}:\n{err}");
        let first = err.lines().next().unwrap_or_default();
        assert!(
            first.starts_with(&format!("error: {key}: ")),
            "{path}: expected key {key} in {first:?}"
        );
        assert!(first.contains(words), "{path}: {first:?} lacks {words:?}");
    }
}

/// `--parts` beyond the bound is refused before anything is created:
/// usize::MAX used to panic and 2³² to abort on allocation.
#[test]
fn too_many_parts_are_refused_with_exit_2_and_nothing_written() {
    let tmp = crate::common::fresh_dir("cli", "too_many_parts");
    for parts in ["4294967296", &usize::MAX.to_string(), "1000001"] {
        let out = pfem()
            .args([
                "run",
                "tests/scenes/footing_small.toml",
                "--quiet",
                "--parts",
                parts,
                "--out",
            ])
            .arg(&tmp)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "--parts {parts}: {err}");
        assert!(err.contains("--parts") && err.contains("fix:"), "{err}");
        assert!(!tmp.exists(), "--parts {parts}: output directory created");
    }
}

/// A dynamic step that still moves a particle farther than
/// `time.max_crossing` after its last Δt halving is not accepted: the run
/// stops naming the step (it used to carry on, particles jumping tens of
/// spacings and the column losing half its area, exit 0).
#[test]
fn a_step_still_crossing_too_far_after_its_retries_stops_the_run() {
    let tmp = crate::common::fresh_dir("cli", "too_far");
    std::fs::create_dir_all(&tmp).unwrap();
    let text = std::fs::read_to_string("tests/scenes/column_tiny.toml").unwrap();
    let scene = tmp.join("column_large_dt.toml");
    std::fs::write(
        &scene,
        text.replace("dt = 0.004", "dt = 0.2\nmax_retries = 1")
            .replace("steps = 40", "steps = 3"),
    )
    .unwrap();
    let out = pfem()
        .arg("run")
        .arg(&scene)
        .args(["--quiet", "--out"])
        .arg(tmp.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("step 1") && err.contains("max_crossing"),
        "{err}"
    );
    assert!(
        !tmp.join("out/summary.json").exists(),
        "a summary for a refused step"
    );
}
