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

/// A Coulomb interface of huge friction is rough: the footing's N_c with
/// μ = 10⁷ and 10¹⁵ is the rough footing's (it was 4·10⁻¹² at 10¹⁵), and
/// below the switch (μ = 10³) the Coulomb cone itself gives rough's value to
/// 10⁻⁶.
#[test]
fn a_huge_friction_coefficient_acts_as_rough() {
    use pfem::scene::Interface;
    let n_c = |interface: Interface, name: &str| {
        let mut scene = Scene::load(Path::new("tests/scenes/footing_small.toml")).unwrap();
        scene.time.steps = 1;
        scene.output.vtk = false;
        scene.output.checkpoint_every = 0;
        scene.rigid_bodies[0].interface = interface;
        let s = run_in_process(&scene, &fresh_dir("contact_forces", name), 1);
        s.bearing_capacity_factor.expect("a bearing factor")
    };
    let rough = n_c(Interface::Rough, "rough");
    assert!(rough > 4.0 && rough < 6.0, "rough N_c {rough}");
    for mu in [1e7, 1e15] {
        assert_eq!(
            n_c(Interface::Friction(mu), &format!("mu{mu:e}")),
            rough,
            "μ = {mu:e}"
        );
    }
    let coulomb = n_c(Interface::Friction(1e3), "mu1e3");
    assert!(
        (coulomb / rough - 1.0).abs() < 1e-6,
        "μ = 1e3: {coulomb} against rough {rough}"
    );
}
