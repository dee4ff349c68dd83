//! The full-flow resistance of a cylinder wholly surrounded by weightless
//! Tresca soil (rough: Randolph & Houlsby 1984; smooth: the exact
//! slip-line solution of 2026), against
//! tests/reference/published.toml (docs/references.md, "Pipe (full-flow
//! cylinder) in Tresca soil"): the pipe wished in place in a closed box
//! (configs/pipe_full_flow.toml), one quasi-static step with `[adapt]`.

use crate::common::reference::reference;
use crate::common::{fresh_dir, run_in_process};
use pfem::scene::{Interface, Scene};
use std::path::Path;

/// Runs the full-flow scene with the pipe's interface set to `interface`
/// on two in-process parts and asserts V/(D·c) within `tolerance`
/// (relative) of `exact`.
fn assert_full_flow(interface: Interface, name: &str, exact: f64, tolerance: f64) {
    let mut scene = Scene::load(Path::new("configs/pipe_full_flow.toml")).unwrap();
    scene.output.vtk = false;
    let pipe = scene
        .rigid_bodies
        .iter_mut()
        .find(|b| b.name == "pipe")
        .unwrap();
    pipe.interface = interface;
    let s = run_in_process(&scene, &fresh_dir("pipe", name), 2);
    let n = s
        .bearing_capacity_factor
        .expect("bearing_capacity_factor in summary");
    let err = (n - exact) / exact;
    println!("{name}: V/(D·c) = {n:.5} (error {:+.3} %)", 100.0 * err);
    assert!(
        err.abs() < tolerance,
        "{name}: V/(D·c) = {n}: error {:.3} %",
        100.0 * err
    );
}

/// Fully rough: within 0.3 % of 2π + 4√2 = 11.940 (measured +0.23 % after
/// 7 cycles, 10,030 particles; +0.23 % too with a 128-gon for the pipe, so
/// the polygon is not what is left). The soil nodes on the pipe start
/// touching it, so the rough interface ties them all.
#[test]
fn full_flow_rough_pipe_within_three_tenths_of_a_percent() {
    let exact = reference().full_flow_pipe.rough;
    assert_full_flow(Interface::Rough, "full_flow_rough", exact, 3e-3);
}

/// Smooth: within 0.3 % of the exact 9.20117 (the slip-line solution shown
/// exact for every adhesion in 2026; Randolph & Houlsby's 6 + π = 9.142 is
/// 0.65 % below it). Measured +0.18 % after 2 cycles, +0.21 % after 9
/// cycles and 16,428 particles.
#[test]
fn full_flow_smooth_pipe_within_three_tenths_of_a_percent() {
    let exact = reference().full_flow_pipe.smooth;
    assert_full_flow(Interface::Smooth, "full_flow_smooth", exact, 3e-3);
}
