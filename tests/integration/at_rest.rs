//! A body at rest stays at rest and dissipates nothing (src/energy.rs):
//! tests/scenes/sand_box_at_rest.toml, cohesionless sand in a rough box with
//! a free block resting on it, 20 dynamic steps. The interior point leaves
//! a velocity of the order of its tolerance; that offset is the step's
//! solver gap (`energy_solver_gap`), not dissipation. Written with the
//! multipliers alone, the sand reported −1.4e-7 … −9.9e-8 J of plastic
//! dissipation every step and the contacts −1.6e-8 J, and the kinetic
//! energy grew from 2.8e-13 to 4.6e-13 J over the 20 steps.

use crate::common::{fresh_dir, read_history, run_in_process};
use pfem::scene::Scene;
use std::path::Path;

#[test]
fn sand_at_rest_dissipates_nothing_and_gains_no_kinetic_energy() {
    let scene = Scene::load(Path::new("tests/scenes/sand_box_at_rest.toml")).unwrap();
    let out = fresh_dir("at_rest", &scene.name);
    run_in_process(&scene, &out, 1);
    let rows = read_history(&out.join("history.csv")).records;
    assert_eq!(rows.len(), scene.time.steps);
    // The energy scale of a step: the block's and the sand's weight over
    // a spacing, m·g·h.
    let weight = 9.81 * (2000.0 * 0.5 + 50.0);
    let scale = weight * 0.1;
    let first = rows[0].kinetic_energy;
    for r in &rows {
        let e = &r.energy.budget;
        // c = 0: the dissipation function is c·cotφ·ε̇v = 0 exactly.
        assert_eq!(e.dissipation_plastic, 0.0, "step {}", r.step);
        // Rough contacts that touch do not slip: nothing is dissipated.
        assert_eq!(e.dissipation_contact, 0.0, "step {}", r.step);
        assert!(e.solver_gap >= 0.0, "step {}: gap {}", r.step, e.solver_gap);
        // The budget closes with the gap (to the solver's residuals).
        assert!(
            r.energy.misfit < 1e-12 * scale,
            "step {}: misfit {}",
            r.step,
            r.energy.misfit
        );
        // At rest: the kinetic energy is noise, far below the scale …
        assert!(
            r.kinetic_energy < 1e-12 * scale,
            "step {}: {}",
            r.step,
            r.kinetic_energy
        );
        // … and does not accumulate.
        assert!(
            (r.kinetic_energy - first).abs() <= 1e-3 * first,
            "step {}: kinetic energy {} against {first} at step 1",
            r.step,
            r.kinetic_energy
        );
    }
}
