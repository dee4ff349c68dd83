//! A rough pipe pushed into Tresca soil with and without weight: whether
//! the trench it cuts closes over it.

use crate::common::{fresh_dir, run_in_process};
use pfem::scene::Scene;
use std::path::Path;

const PIPE_WEIGHT: &str = "tests/scenes/pipe_weight_small.toml";

/// A rough pipe pushed 2.5·D into Tresca soil with weight (c/(γD) = 0.51):
/// the walls of its trench fall in and soil closes over it, so the ray from
/// its centre against the motion crosses soil (summary `soil_cover_behind`).
/// The same scene without gravity keeps the trench open all the way down —
/// nothing pulls the walls together in weightless soil — so that ray
/// crosses no triangle at all.
#[test]
fn soil_closes_over_a_pipe_only_in_soil_with_weight() {
    let mut scene = Scene::load(Path::new(PIPE_WEIGHT)).unwrap();
    assert_ne!(scene.gravity, [0.0, 0.0], "{PIPE_WEIGHT} has weight");
    let cover = |scene: &Scene, name: &str| {
        let s = run_in_process(scene, &fresh_dir("pipe", name), 1);
        let p = s.penetration.expect("penetration");
        (p.soil_cover_behind_over_width, p.final_depth.unwrap())
    };
    let (c_heavy, d_heavy) = cover(&scene, "pipe_weight");
    scene.gravity = [0.0, 0.0];
    let (c_light, d_light) = cover(&scene, "pipe_weightless");
    eprintln!("soil over the pipe: {c_heavy:.3}·D at {d_heavy:.2}·D with weight, {c_light}·D at {d_light:.2}·D without");
    // Both went deeper than 2·D, so the trench is deeper than the pipe.
    assert!(
        d_heavy > 2.0 && d_light > 2.0,
        "depths {d_heavy}, {d_light}"
    );
    // Closed: at least a quarter of a diameter of soil above the pipe.
    assert!(c_heavy > 0.25, "soil cover {c_heavy}·D with weight");
    assert_eq!(c_light, 0.0, "soil over the pipe in weightless soil");
}
