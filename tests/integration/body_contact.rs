//! Contact between rigid bodies: a free block dropped onto a fixed floor
//! beside the soil lands on it, does not pass into it, and rests there with
//! the floor holding its weight; a free pipe dropped onto a free block
//! rests on it; the energy budget closes through the landings; and the
//! runs are the same bytes for 1, 2 and 3 parts (the rigid–rigid rows are
//! assembled once, in canonical order).

use crate::common::*;
use pfem::scene::{Scene, Shape};
use std::path::{Path, PathBuf};

const SCENE: &str = "tests/scenes/free_block_floor.toml";
const STACK: &str = "tests/scenes/free_stack.toml";

/// A run of `scene` on `parts` parts into a directory of its own (`tag`:
/// which test runs it, as tests run at once).
fn run(scene: &str, tag: &str, parts: usize) -> PathBuf {
    let name = Path::new(scene).file_stem().unwrap().to_string_lossy();
    let out = fresh_dir("body_contact", &format!("{name}_{tag}_p{parts}"));
    run_binary(Path::new(scene), &out, parts);
    out
}

/// The block falls freely (V = −g·t, no contact force) until it reaches
/// the floor, never goes below the floor's top by more than 1e-9 m, is at
/// rest (|V| < 1e-9 m/s) from the second step after landing on, and from
/// then on the floor's reaction is the block's weight to 1e-8 relative
/// (the block feels the opposite force). Every step's energy budget closes
/// to 1e-9 of its own terms, or, at rest, to 1e-9 of the run's largest.
#[test]
fn a_free_block_lands_and_rests_on_a_fixed_floor() {
    let scene = Scene::load(Path::new(SCENE)).unwrap();
    let by_name = |n: &str| scene.rigid_bodies.iter().find(|b| b.name == n).unwrap();
    let (block, floor) = (by_name("block"), by_name("floor"));
    let Shape::Rectangle { max: top, .. } = floor.shape else {
        panic!("{SCENE}: the floor is not a rectangle")
    };
    let weight = block.mass.unwrap() * -scene.gravity[1];
    let dir = run(SCENE, "rest", 1);
    let h = read_history(&dir.join("history.csv"));
    let (b, f) = (h.body("block").unwrap(), h.body("floor").unwrap());
    assert_eq!(h.records.len(), scene.time.steps);
    let landed = h
        .records
        .iter()
        .position(|r| r.bodies[b].force[1] > 1e-6 * weight)
        .expect("the block never reached the floor");
    assert!(landed > 5, "touched the floor at step {}", landed + 1);
    let largest = h
        .records
        .iter()
        .map(|r| r.energy.budget.scale())
        .fold(0.0, f64::max);
    for (k, r) in h.records.iter().enumerate() {
        let (rb, rf) = (&r.bodies[b], &r.bodies[f]);
        let lowest = rb.x[1];
        assert!(
            lowest >= top[1] - 1e-9,
            "step {}: the block's lowest point {lowest} below the floor's top {}",
            r.step,
            top[1]
        );
        if k < landed {
            let v = scene.gravity[1] * scene.time.dt * (k + 1) as f64;
            assert!(
                (rb.velocity[1] - v).abs() < 1e-9,
                "step {}: V_y {}",
                r.step,
                rb.velocity[1]
            );
        }
        if k >= landed + 2 {
            assert!(
                rb.velocity[0].hypot(rb.velocity[1]) < 1e-9,
                "step {}: V {:?}",
                r.step,
                rb.velocity
            );
            assert!(
                (rf.force[1] + weight).abs() <= 1e-8 * weight && rf.force[0].abs() <= 1e-8 * weight,
                "step {}: floor reaction {:?} against the weight {weight}",
                r.step,
                rf.force
            );
            assert!(
                (rb.force[1] - weight).abs() <= 1e-8 * weight,
                "step {}: force on the block {:?}",
                r.step,
                rb.force
            );
        }
        let e = &r.energy.budget;
        let misfit = (e.inertia - e.right_side()).abs();
        assert!(
            misfit <= 1e-9 * e.scale().max(1e-3 * largest),
            "step {}: energy misfit {misfit} of {}",
            r.step,
            e.scale()
        );
    }
    assert!(landed + 10 < h.records.len(), "too few steps at rest");
}

/// A pipe dropped onto a free block standing on the floor: the pipe never
/// goes below the block's top, nor the block below the floor's, by more
/// than 1e-9 m; over the last ten steps both are at rest (|V| < 1e-9 m/s),
/// the force on the pipe is its weight, and the floor's reaction is the
/// weight of both to 1e-8 relative.
#[test]
fn a_free_pipe_rests_on_a_free_block() {
    let scene = Scene::load(Path::new(STACK)).unwrap();
    let by_name = |n: &str| scene.rigid_bodies.iter().find(|b| b.name == n).unwrap();
    let g = -scene.gravity[1];
    let (w_block, w_pipe) = (
        by_name("block").mass.unwrap() * g,
        by_name("pipe").mass.unwrap() * g,
    );
    let (Shape::Rectangle { max: top, .. }, Shape::Rectangle { max: block_top, .. }) =
        (&by_name("floor").shape, &by_name("block").shape)
    else {
        panic!("{STACK}: floor and block must be rectangles")
    };
    let dir = run(STACK, "rest", 1);
    let h = read_history(&dir.join("history.csv"));
    let (b, p, f) = (
        h.body("block").unwrap(),
        h.body("pipe").unwrap(),
        h.body("floor").unwrap(),
    );
    let n = h.records.len();
    assert_eq!(n, scene.time.steps);
    for (k, r) in h.records.iter().enumerate() {
        let (rb, rp, rf) = (&r.bodies[b], &r.bodies[p], &r.bodies[f]);
        assert!(
            rb.x[1] >= top[1] - 1e-9,
            "step {}: block at {}",
            r.step,
            rb.x[1]
        );
        // The block does not move: its top stays where it started.
        let under = block_top[1] + rb.displacement[1];
        assert!(
            rp.x[1] >= under - 1e-9,
            "step {}: pipe at {} on {under}",
            r.step,
            rp.x[1]
        );
        if k + 10 >= n {
            for v in [rb.velocity, rp.velocity] {
                assert!(v[0].hypot(v[1]) < 1e-9, "step {}: V {v:?}", r.step);
            }
            assert!(
                (rp.force[1] - w_pipe).abs() <= 1e-8 * w_pipe,
                "step {}: force on the pipe {:?}",
                r.step,
                rp.force
            );
            let both = w_block + w_pipe;
            assert!(
                (rf.force[1] + both).abs() <= 1e-8 * both,
                "step {}: floor reaction {:?} against {both}",
                r.step,
                rf.force
            );
        }
    }
    assert!(
        h.records
            .iter()
            .any(|r| r.bodies[p].force[1] > 0.5 * w_pipe),
        "the pipe never landed"
    );
}

/// Every file but the timings, byte for byte, for 1, 2 and 3 parts.
#[test]
fn bodies_in_contact_are_the_same_for_one_to_three_parts() {
    for scene in [SCENE, STACK] {
        same_for_one_to_three_parts(scene);
    }
}

fn same_for_one_to_three_parts(scene: &str) {
    let one = run(scene, "parts", 1);
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| !n.starts_with("timings") && !n.starts_with('.'))
            .collect();
        v.sort();
        v
    };
    for parts in [2, 3] {
        let other = run(scene, "parts", parts);
        assert_eq!(names(&one), names(&other), "file sets differ");
        for n in names(&one) {
            assert_same_bytes(&one.join(&n), &other.join(&n));
        }
        assert_history_equal(&one, &other);
    }
}
