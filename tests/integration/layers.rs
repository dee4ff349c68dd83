//! Bodies that share an edge (layers): each point of a shared edge is one
//! particle, so the cloud has no near-duplicate points, the mesh covers the
//! layers exactly, and a run writes the same bytes for any number of parts
//! (1 to 8), quasi-static (two layers, a footing) and dynamic (three layers
//! of a collapsing column), each layer with its own spacing and material.

use crate::common::*;
use std::path::{Path, PathBuf};

const SCENES: [&str; 2] = [
    "tests/scenes/layered_footing.toml",
    "tests/scenes/layered_column.toml",
];

/// No two particles closer than a tenth of the finer spacing of the two.
#[test]
fn a_shared_edge_is_one_row_of_particles() {
    for path in SCENES {
        let scene = pfem::scene::Scene::load(Path::new(path)).unwrap();
        let p = pfem::particles::fill_bodies(&scene);
        let n = p.len();
        let mut closest = f64::INFINITY;
        for i in 0..n {
            for j in i + 1..n {
                let d = (p.pos[i][0] - p.pos[j][0]).hypot(p.pos[i][1] - p.pos[j][1]);
                closest = closest.min(d / p.spacing[i].min(p.spacing[j]));
            }
        }
        assert!(closest > 0.1, "{path}: two particles {closest:.2e}·h apart");
    }
}

fn run(scene: &str, parts: usize) -> PathBuf {
    let name = Path::new(scene).file_stem().unwrap().to_string_lossy();
    let out = fresh_dir("layers", &format!("{name}_p{parts}"));
    run_binary(Path::new(scene), &out, parts);
    out
}

/// Every file the run wrote but its timings, byte for byte.
fn assert_same_files(a: &Path, b: &Path) {
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| !n.starts_with("timings") && n != "history.csv" && !n.starts_with('.'))
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(a), names(b), "file sets differ");
    for f in names(a) {
        assert_same_bytes(&a.join(&f), &b.join(&f));
    }
    assert_history_equal(a, b);
}

#[test]
fn layered_runs_are_the_same_for_one_to_eight_parts() {
    for scene in SCENES {
        let one = run(scene, 1);
        let s = read_summary(&one);
        // The mesh covers the layers: no hole, no overlap at the start.
        let initial = s.area_initial.expect("area_initial in summary.json");
        let layers: f64 = pfem::scene::Scene::load(Path::new(scene))
            .unwrap()
            .bodies
            .iter()
            .map(|b| b.shape.area())
            .sum();
        assert!(
            (initial - layers).abs() <= 1e-9 * layers,
            "{scene}: mesh area {initial} against the layers' {layers}"
        );
        for parts in 2..=8 {
            assert_same_files(&one, &run(scene, parts));
        }
    }
}
