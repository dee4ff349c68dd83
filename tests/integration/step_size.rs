//! Step-size control of dynamic runs (src/step/retry.rs): a step starts
//! from the last accepted Δt — twice it after a step without retry — never
//! above the scene's, and rest is a window of quiet steps. At 50× the
//! column's Δt, starting every step from the scene's Δt froze the moving
//! column in one step and `stop_at_rest` read rest after 3 steps with a
//! normalised runout of 0.05, below what any deposit at rest can have.

use pfem::scene::Scene;
use std::path::Path;

#[test]
fn a_column_at_fifty_times_its_dt_grows_dt_gradually_and_rests_beyond_the_static_bound() {
    let mut scene = Scene::load(Path::new("tests/scenes/column_tiny.toml")).unwrap();
    let dt = 50.0 * scene.time.dt;
    scene.time.dt = dt;
    scene.time.steps = 1000;
    scene.time.stop_at_rest = Some(1e-6);
    scene.output.vtk = false;
    scene.output.checkpoint_every = 0;
    let out = crate::common::fresh_dir("step_size", "column_50dt");
    let s = crate::common::run_in_process(&scene, &out, 1);
    let rows: Vec<(f64, u32, f64)> = crate::common::read_history(&out.join("history.csv"))
        .records
        .iter()
        .map(|r| (r.dt, r.retries, r.kinetic_energy))
        .collect();
    // Each step's Δt: at most the scene's, and at most the last one's
    // (twice it after a step without retry), halved per retry.
    for w in rows.windows(2) {
        let ((dt0, r0, _), (dt1, r1, _)) = (w[0], w[1]);
        let start = dt.min(if r0 == 0 { 2.0 * dt0 } else { dt0 });
        assert_eq!(dt1, start * 0.5f64.powi(r1 as i32), "{w:?}");
    }
    // Rest: the last window of steps all quiet, and the deposit at least
    // as long as any deposit at rest can be (to one spacing).
    assert!(s.stopped_at_rest);
    let peak = rows.iter().map(|r| r.2).fold(0.0, f64::max);
    let window = scene.time.rest_window;
    assert!(rows.len() > window);
    assert!(rows[rows.len() - window..]
        .iter()
        .all(|r| r.2 < 1e-6 * peak));
    let col = s.granular_column.expect("column report");
    let bound = col.static_bound_normalised_runout.unwrap();
    let h_over_l0 = scene.bodies[0].spacing / col.initial_width;
    assert!(
        col.normalised_runout >= bound - h_over_l0,
        "runout {} at rest, below the static bound {bound}",
        col.normalised_runout
    );
}
