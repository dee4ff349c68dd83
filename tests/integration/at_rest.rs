//! A body at rest stays at rest and dissipates nothing (src/energy.rs):
//! tests/scenes/sand_box_at_rest.toml, cohesionless sand in a rough box with
//! a free block resting on it, 20 dynamic steps. The interior point leaves
//! a velocity of the order of its tolerance; that offset is the step's
//! solver gap (`energy_solver_gap`), not dissipation. Written with the
//! multipliers alone, the sand reported −1.4e-7 … −9.9e-8 J of plastic
//! dissipation every step and the contacts −1.6e-8 J.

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
    let mass = 2000.0 * 0.5 + 50.0;
    let tol = scene.solver.tolerance(scene.mode);
    let v = (9.81f64 * 0.1).sqrt();
    let noise = 0.5 * mass * (10.0 * tol * v).powi(2);
    for r in &rows {
        let e = &r.energy.budget;
        // c = 0: the dissipation function is c·cotφ·ε̇v = 0 exactly.
        assert_eq!(e.dissipation_plastic, 0.0, "step {}", r.step);
        // Rough contacts that touch do not slip: only the gap the last
        // step's interior-point offset opened (≈ 3e-11 m under the block)
        // closes, p_n·g, a noise-size amount — and never a negative one.
        assert!(
            (0.0..1e-10 * scale).contains(&e.dissipation_contact),
            "step {}: contact dissipation {}",
            r.step,
            e.dissipation_contact
        );
        assert!(e.solver_gap >= 0.0, "step {}: gap {}", r.step, e.solver_gap);
        // The budget closes with the gap (to the solver's residuals).
        assert!(
            r.energy.misfit < 1e-12 * scale,
            "step {}: misfit {}",
            r.step,
            r.energy.misfit
        );
        // At rest the interior point leaves every velocity within a few
        // tolerances of the reference velocity √(g·h): the kinetic energy
        // stays below ½·M·(10·tol·V)² at every step (it does not build up;
        // over 200 steps it stays within 3e-13 … 1.2e-12 J) …
        assert!(
            r.kinetic_energy < noise,
            "step {}: kinetic energy {} above {noise}",
            r.step,
            r.kinetic_energy
        );
        // … and the block drifts by less than 10·tol·V·t.
        let block = &r.bodies[3];
        let rise = block.x[1] - 0.5;
        assert!(
            rise.abs() < 10.0 * tol * v * r.time.max(scene.time.dt),
            "step {}: block moved {rise}",
            r.step
        );
    }
}
