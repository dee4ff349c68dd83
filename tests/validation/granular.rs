//! Granular columns and heaps of the aluminium bars (φ = 19.8°, Bui et al.
//! 2008) against tests/reference/published.toml (docs/references.md,
//! "Granular column collapse, plane (quasi-2D channel)"):
//!
//! - a column with a dilatant onset fails on Rankine's plane 45° + φ/2, the
//!   same column with ψ = 0 on Roscoe's flatter 45° + ψ/2
//!   (configs/column_collapse_dilatant.toml);
//! - a cohesionless heap stands below Davis's φ* = atan(sin φ) and slides
//!   above φ (configs/heap_repose.toml);
//! - the ψ = 0 column's pressure iteration converges every step without
//!   tension (configs/column_collapse.toml, coarsened).
//!
//! The column run to rest is in `tests/validation_long`.

use crate::common::reference::reference;
use crate::common::{fresh_dir, read_history, run_in_process};
use pfem::report::Summary;
use pfem::scene::Scene;
use std::path::{Path, PathBuf};

/// Runs `scene` on one part into a fresh directory `name`.
fn run(scene: &Scene, name: &str) -> (Summary, PathBuf) {
    let out = fresh_dir("granular", name);
    (run_in_process(scene, &out, 1), out)
}

/// The scene's first material is the aluminium bars the reference angles
/// are for.
fn assert_aluminium_bars(scene: &Scene) {
    let bars = &reference().aluminium_bars;
    assert_eq!(
        scene.materials[0].friction_angle, bars.friction_angle,
        "{}: the reference angles are for the aluminium bars ({})",
        scene.name, bars.source
    );
}

/// Non-associated (ψ = 0) column by pressure iteration, on a coarse cloud:
/// every step's iteration converges within its cap (the lagged pressure
/// moves by at most `PRESSURE_TOLERANCE` of its largest magnitude on the
/// last pass), and the lagged mean stress is nowhere tensile — the
/// cut-off at a cohesionless material's apex is `p ≤ 0`. Before the
/// cut-off and the element-mean pressure, 23 of these 40 steps ended on
/// the cap and the toe held +164 Pa of tension at step 20.
#[test]
fn column_pressure_iteration_converges_without_tension() {
    let mut scene = Scene::load(Path::new("configs/column_collapse.toml")).unwrap();
    scene.bodies[0].spacing = 0.02;
    scene.time.dt = 0.004;
    scene.time.steps = 40;
    scene.output.vtk = false;
    scene.output.checkpoint_every = 20;
    let (summary, out) = run(&scene, "column_psi0");
    assert_eq!(summary.pressure_unconverged_steps, 0);
    let rows = read_history(&out.join("history.csv")).records;
    assert_eq!(rows.len(), 40);
    for r in &rows {
        assert!(
            r.pressure_change <= pfem::step::PRESSURE_TOLERANCE,
            "step {}: the lagged pressure still moved by {:.3} after {} solves",
            r.step,
            r.pressure_change,
            r.pressure_iterations
        );
    }
    let solves: Vec<u32> = rows.iter().map(|r| r.pressure_iterations).collect();
    println!(
        "pressure iteration: {} solves in 40 steps, at most {}",
        solves.iter().sum::<u32>(),
        solves.iter().max().unwrap()
    );
    let text = std::fs::read_to_string(out.join("checkpoint.json")).expect("checkpoint at step 20");
    let ck: pfem::driver::Checkpoint = serde_json::from_str(&text).unwrap();
    assert_eq!(ck.state.step, 20);
    let p = &ck.state.particles.mean_stress;
    let (lo, hi) = p
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    println!("lagged pressure at step 20: {lo:.1} … {hi:.1} Pa");
    assert!(
        lo < 0.0 && hi <= 1e-6 * lo.abs(),
        "lagged pressure {lo} … {hi}"
    );
}

/// The critical-state column (`configs/column_collapse_dilatant.toml`:
/// ψ starts at φ = 19.8°, h = 0.005) fails on its first step on Rankine's
/// plane, 45° + φ/2 = 54.9°, within the 5° the issue allows (measured
/// 50.9°; the fit reads the resting edge of the band and climbs to 54.5° at
/// h = 0.0025, see BENCHMARKS.md). The same column with ψ = 0 fails on a
/// plane no steeper than Roscoe's 45° + ψ/2 = 45° and more than 5° flatter
/// than the dilatant one (measured 39.9°, read the same way).
#[test]
fn dilatant_column_fails_on_rankines_plane() {
    let mut scene = Scene::load(Path::new("configs/column_collapse_dilatant.toml")).unwrap();
    assert_aluminium_bars(&scene);
    scene.time.steps = 1;
    scene.output.vtk = false;
    scene.output.checkpoint_every = 0;
    let phi = scene.materials[0].friction_angle;
    assert_eq!(scene.materials[0].dilation_angle, Some(phi));
    let angle = |s: &Summary| {
        let column = s.granular_column.as_ref().expect("granular_column");
        column.failure_angle_deg.expect("a failure plane")
    };
    let (s, _) = run(&scene, "column_dilatant_onset");
    let dilatant = angle(&s);
    scene.materials[0].dilation_angle = Some(0.0);
    scene.materials[0].dilatancy_strain = None;
    let (s, _) = run(&scene, "column_psi0_onset");
    let isochoric = angle(&s);
    let (rankine, roscoe) = (&reference().rankine, &reference().roscoe);
    println!(
        "first-step failure plane: ψ0 = φ {dilatant:.2}°, ψ = 0 {isochoric:.2}° \
         (Rankine {:.2}°, Roscoe {:.2}°)",
        rankine.failure_angle, roscoe.failure_angle
    );
    assert!(
        (dilatant - rankine.failure_angle).abs() <= 5.0,
        "ψ0 = φ: {dilatant}° against {}° ({})",
        rankine.failure_angle,
        rankine.source
    );
    assert!(
        isochoric <= roscoe.failure_angle && isochoric < dilatant - 5.0,
        "ψ = 0: {isochoric}° against {}° ({}) and {dilatant}° dilatant",
        roscoe.failure_angle,
        roscoe.source
    );
}

/// A cohesionless heap stands iff its faces are below the repose angle,
/// which for this ψ = 0 model lies between Davis's φ* = atan(sin φ) = 18.7°
/// and the yield cone's φ = 19.8° — the premise of the static bounds on the
/// column's deposit (report::static_deposit_bounds).
/// configs/heap_repose.toml (h = 0.02, Δt = 0.004, 20 steps, t = 0.08 s)
/// with its faces at β, 3° either side of that interval:
///
/// - β = φ* − 3° = 15.7°: the heap stands. Its kinetic energy stays at
///   round-off, under 1e-12 of M·g·H (measured 2.8e-22);
/// - β = φ + 3° = 22.8°: the faces slide, the kinetic energy grows from step
///   10 to step 20 and ends above 1e-5 of M·g·H (measured 5.6e-5; a face
///   creeping at 19° reaches 7e-7).
#[test]
fn heap_stands_below_the_repose_angle_and_slides_above() {
    let base = Scene::load(Path::new("configs/heap_repose.toml")).unwrap();
    assert_aluminium_bars(&base);
    let half = 0.2;
    let energy = |beta: f64| {
        let mut s = base.clone();
        let h = half * beta.to_radians().tan();
        s.bodies[0].shape = pfem::scene::Shape::Polygon {
            points: vec![[-half, 0.0], [half, 0.0], [0.0, h]],
        };
        s.output.vtk = false;
        let (sum, out) = run(&s, &format!("heap{beta}"));
        let ke: Vec<f64> = read_history(&out.join("history.csv"))
            .records
            .iter()
            .map(|r| r.kinetic_energy)
            .collect();
        let mgh = sum.area_initial.unwrap() * s.materials[0].density * -s.gravity[1] * h;
        (ke[ke.len() / 2 - 1] / mgh, ke[ke.len() - 1] / mgh)
    };
    let (davis, bars) = (&reference().davis, &reference().aluminium_bars);
    let (below, above) = (
        davis.reduced_friction_angle - 3.0,
        bars.friction_angle + 3.0,
    );
    let (_, stand) = energy(below);
    let (mid, slide) = energy(above);
    println!(
        "KE/MgH: {below:.2}° {stand:.2e}; {above:.2}° {mid:.2e} at step 10, {slide:.2e} at step 20"
    );
    assert!(
        stand < 1e-12,
        "the {below:.2}° heap, below φ* ({}), moves: KE/MgH = {stand:e}",
        davis.source
    );
    assert!(
        slide > 1e-5 && slide > mid,
        "the {above:.2}° heap, above φ: {mid:e} → {slide:e}"
    );
}
