//! Contact forces on rigid bodies are determinate: a smooth wall feels only
//! normal force, and no equal-and-opposite pair builds up between two
//! bodies that touch the same soil node (the foot of a column between wall
//! and floor). Before the fix the pair grew to ±270 kN against a column
//! weight of 520 N.

use crate::common::{fresh_dir, read_history, run_in_process};
use pfem::scene::Scene;
use std::path::Path;

#[test]
fn smooth_wall_force_is_normal_and_no_force_pair_builds_up() {
    let path = Path::new("tests/scenes/column_tiny.toml");
    let mut scene = Scene::load(path).unwrap();
    scene.output.vtk = false;
    scene.output.checkpoint_every = 0;
    let out = fresh_dir("contact_forces", "column_tiny");
    run_in_process(&scene, &out, 1);
    let history = read_history(&out.join("history.csv"));
    let (wall, floor) = (
        history.body("wall").unwrap(),
        history.body("floor").unwrap(),
    );
    let body = &scene.bodies[0];
    let (lo, hi) = match body.shape {
        pfem::scene::Shape::Rectangle { min, max } => (min, max),
        _ => unreachable!(),
    };
    let weight =
        scene.materials[0].density * scene.gravity[1].abs() * (hi[0] - lo[0]) * (hi[1] - lo[1]);
    let mut rows = 0;
    for r in &history.records {
        let (w, f) = (r.bodies[wall].force, r.bodies[floor].force);
        assert_eq!(
            w[1], 0.0,
            "step {}: a smooth vertical wall felt a vertical force",
            r.step
        );
        assert!(
            w[0].abs() < weight,
            "step {}: wall force {} against a weight of {weight}",
            r.step,
            w[0]
        );
        assert!(
            f[1].abs() < 5.0 * weight,
            "step {}: floor force {} against a weight of {weight}",
            r.step,
            f[1]
        );
        rows += 1;
    }
    assert_eq!(rows, scene.time.steps);
    let _ = std::fs::remove_dir_all(&out);
}
