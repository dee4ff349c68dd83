//! Tresca material is incompressible, so the total mesh area of a collapsing
//! Tresca block is conserved (docs/references.md, "Conservation"):
//! tests/scenes/dyn_tresca_collapse.toml, 1 m × 1 m, c = 2 kPa, ρ = 2000,
//! rough floor, h = 0.1 m, Δt = 5 ms, run over the whole collapse
//! (t ≤ 0.5 s; the kinetic energy peaks near 0.33 s).

use crate::common::{fresh_dir, read_history, run_in_process};
use pfem::record::StepRecord;
use pfem::scene::Scene;
use std::path::Path;

/// The step records of the collapse scene run to `t = 0.5 s` at its own Δt,
/// after `change`.
fn collapse(tag: &str, change: impl Fn(&mut Scene)) -> Vec<StepRecord> {
    let mut scene = Scene::load(Path::new("tests/scenes/dyn_tresca_collapse.toml")).unwrap();
    scene.time.steps = (0.5 / scene.time.dt).round() as usize;
    change(&mut scene);
    let out = fresh_dir("conservation", tag);
    run_in_process(&scene, &out, 1);
    let rows = read_history(&out.join("history.csv")).records;
    let _ = std::fs::remove_dir_all(&out);
    rows
}

/// The smallest and largest relative change of `areas` from the first.
fn area_extremes(areas: &[f64]) -> (f64, f64) {
    let a0 = areas[0];
    let lo = areas.iter().cloned().fold(f64::MAX, f64::min);
    let hi = areas.iter().cloned().fold(f64::MIN, f64::max);
    println!(
        "area over {} steps: initial {a0:.6}, final {:.6} ({:+.3} %), min {lo:.6} ({:+.3} %), \
         max {hi:.6} ({:+.3} %)",
        areas.len(),
        areas.last().unwrap(),
        100.0 * (areas.last().unwrap() / a0 - 1.0),
        100.0 * (lo / a0 - 1.0),
        100.0 * (hi / a0 - 1.0)
    );
    ((lo - a0) / a0, (hi - a0) / a0)
}

/// Two claims on one run:
///
/// - while no triangle is added or dropped the area is constant: the
///   boundary-flux rows (the dynamic-mode default) make the particle
///   boundary carry exactly the flux of the incompressible T6 field.
///   Tolerance 0.1 % over the first 50 steps (0.25 s), of which at least
///   40 must keep the connectivity (measured: all 50, between −0.014 % and
///   +0.022 %; without the rows the same window loses 1.2 %);
/// - over the whole run the area stays within 1 % of the initial one.
///   Measured with the scene's mesh memory (`alpha_keep = 2.0`): between
///   −0.55 % and +0.003 %, −0.55 % at the end (−0.36 % before rough
///   contacts tied only touching nodes); the loss comes from the alpha
///   shape dropping boundary triangles.
///
/// Before the boundary-flux rows, measured (h = 0.1 m, Δt = 5 ms): −1.2 %
/// by t = 0.25 s with the element count unchanged, −4.9 % by t = 0.5 s
/// (228 → 222 elements: the alpha shape drops ≈ 2.6 % in a few steps); with
/// Δt = 2.5 ms −4.3 % by t = 0.5 s. At t = 0.25 s halving Δt gave −0.96 %,
/// halving h −0.87 %: the loss with fixed connectivity did not converge away
/// at first order in Δt or h.
#[test]
fn tresca_collapse_conserves_area() {
    let rows = collapse("collapse", |_| {});
    let same: Vec<f64> = rows
        .iter()
        .take(50)
        .take_while(|r| r.elements == rows[0].elements)
        .map(|r| r.area)
        .collect();
    assert!(
        same.len() >= 40,
        "connectivity changed after {} steps",
        same.len()
    );
    let (lo, hi) = area_extremes(&same);
    assert!(
        lo > -1e-3 && hi < 1e-3,
        "area change {lo:+e} / {hi:+e} with the connectivity unchanged"
    );
    let areas: Vec<f64> = rows.iter().map(|r| r.area).collect();
    let (lo, hi) = area_extremes(&areas);
    assert!(lo > -0.01 && hi < 0.01, "area change {lo:+e} / {hi:+e}");
}

/// Without mesh memory the whole run keeps its area within the same 1 %:
/// measured −0.555 % at worst against −0.551 % with the memory. Before
/// rough contacts tied only touching nodes, the run without memory lost
/// −1.69 % (nodes short of the floor were dragged with it and stretched
/// the surface triangles the alpha shape then dropped), and the memory was
/// what kept it within the limit.
#[test]
fn tresca_collapse_keeps_its_area_without_mesh_memory_too() {
    let rows = collapse("collapse-no-memory", |s| s.mesh.alpha_keep = None);
    let areas: Vec<f64> = rows.iter().map(|r| r.area).collect();
    let (lo, hi) = area_extremes(&areas);
    assert!(lo > -0.01 && hi < 0.01, "area change {lo:+e} / {hi:+e}");
}
