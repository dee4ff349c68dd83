//! The program is unit-free (docs/design.md §2.4): a scene gives the same
//! answer whatever the scale of its stresses, so the solver's tolerances
//! are relative. Before scaling, a footing with c = 1e-9 reported
//! N_c = 183 instead of 5.16 and c = 1e9 hit the iteration limit.

use crate::common::{fresh_dir, run_in_process};
use pfem::scene::Scene;
use std::path::Path;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn bearing_capacity_factor_is_the_same_over_eighteen_decades_of_cohesion() {
    let mut base = Scene::load(Path::new("tests/scenes/footing_tresca_uniform.toml")).unwrap();
    base.time.steps = 1;
    let factor = |c: f64| {
        let mut s = base.clone();
        s.materials[0].cohesion = c;
        s.name = format!("footing_c{c:e}");
        let sum = run_in_process(&s, &fresh_dir("units", &s.name), 1);
        sum.bearing_capacity_factor
            .expect("bearing-capacity report")
    };
    let unit = factor(1.0);
    assert!(unit > 4.0, "the footing carries load: N_c = {unit}");
    for c in [1e-9, 1e9] {
        let scaled = factor(c);
        assert!(
            rel(scaled, unit) < 1e-7,
            "N_c at c = {c:e}: {scaled} against {unit} at c = 1"
        );
    }
}

#[test]
fn column_motion_is_the_same_for_any_density() {
    let mut base = Scene::load(Path::new("tests/scenes/column_tiny.toml")).unwrap();
    base.time.steps = 5;
    base.output.vtk = false;
    base.output.checkpoint_every = 0;
    let run = |scale: f64| {
        let mut s = base.clone();
        s.materials[0].density *= scale;
        s.name = format!("column_rho{scale:e}");
        let sum = run_in_process(&s, &fresh_dir("units", &s.name), 1);
        (
            sum.kinetic_energy_final / scale,
            sum.granular_column.expect("column report").runout,
        )
    };
    let (ke, runout) = run(1.0);
    assert!(ke > 0.0, "the column moves");
    let (ke_light, runout_light) = run(1e-9);
    assert!(
        rel(ke_light, ke) < 1e-6,
        "kinetic energy/ρ {ke_light} against {ke}"
    );
    assert!(
        rel(runout_light, runout) < 1e-9,
        "runout {runout_light} against {runout}"
    );
}
