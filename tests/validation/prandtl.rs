//! Prandtl (1920) and Prandtl–Reissner bearing capacity of a smooth strip
//! footing on weightless soil, against tests/reference/published.toml
//! (docs/references.md, "Strip footing, plane strain, rigid-plastic"):
//!
//! - Tresca: `N_c = 2 + π`, tolerance 1 % (configs/footing_tresca.toml);
//! - Mohr–Coulomb φ = 30°: the tabulated exact `N_c = 30.14`, tolerance 2 %
//!   (configs/footing_mc30.toml);
//! - from uniform clouds with `[adapt]`: Tresca within 0.1 %, Mohr–Coulomb
//!   φ = 30° within 0.3 %;
//! - and two properties of the solution that hold at any resolution: the
//!   pressure iteration with ψ = φ is the associated solution, and every
//!   stress point's strain rate obeys the flow rule.
//!
//! How the Tresca error falls with the spacing is `convergence.rs`.

use crate::common::reference::reference;
use crate::common::{fresh_dir, read_adapt, run_in_process};
use pfem::report::Summary;
use pfem::scene::Scene;
use std::path::{Path, PathBuf};

/// Runs a footing scene on two in-process parts; its `N_c`, summary and
/// output directory.
fn nc(scene: &Scene, name: &str) -> (f64, Summary, PathBuf) {
    let out = fresh_dir("prandtl", name);
    let s = run_in_process(scene, &out, 2);
    (
        s.bearing_capacity_factor
            .expect("bearing_capacity_factor in summary"),
        s,
        out,
    )
}

#[test]
fn prandtl_tresca_within_one_percent_and_vtk_reads_back() {
    let path = Path::new("configs/footing_tresca.toml");
    let scene = Scene::load(path).unwrap();
    let (n, summary, out) = nc(&scene, "tresca");
    let prandtl = &reference().prandtl;
    let exact = prandtl.n_c;
    let err = (n - exact) / exact;
    println!(
        "Tresca N_c = {n:.5} (exact {exact:.5}, error {:+.3} %)",
        100.0 * err
    );
    assert!(
        err.abs() < 0.01,
        "N_c = {n} against {exact} ({}): error {:.3} %",
        prandtl.source,
        100.0 * err
    );

    // The VTK file loads in an independent reader with the expected counts.
    let vtu = out.join("particles_00001.vtu");
    assert!(vtu.exists());
    let ok = std::process::Command::new("python3")
        .arg("scripts/read_vtk.py")
        .arg(&vtu)
        .args(["--points", &summary.particles.to_string()])
        .args(["--cells", &summary.elements.to_string()])
        .args(["--field", "velocity"])
        .status()
        .expect("python3 runs");
    assert!(ok.success(), "independent VTK reader disagrees");
}

#[test]
fn prandtl_reissner_mc30_within_two_percent() {
    let mut scene = Scene::load(Path::new("configs/footing_mc30.toml")).unwrap();
    scene.output.vtk = false;
    let (n, _, _) = nc(&scene, "mc30");
    let table = &reference().prandtl_reissner;
    let exact = table.n_c(scene.materials[0].friction_angle);
    let err = (n - exact) / exact;
    println!(
        "MC φ=30° N_c = {n:.4} (exact {exact:.4}, error {:+.3} %)",
        100.0 * err
    );
    assert!(
        err.abs() < 0.02,
        "N_c = {n} against {exact} ({}): error {:.3} %",
        table.source,
        100.0 * err
    );
}

/// A rough footing on weightless Tresca soil carries the same 2 + π as a
/// smooth one (Prandtl's rough and Hill's smooth mechanisms): the adaptive
/// scene with a rough footing, within 0.2 % (measured +0.11 % after 8
/// cycles). Rough contact tied every candidate node before, also those
/// beside the corners within the detection tolerance, and this read
/// +12.5 % however far the cloud was refined.
#[test]
fn adaptive_rough_tresca_footing_reads_the_same_factor() {
    let mut scene = Scene::load(Path::new("configs/footing_tresca_adaptive.toml")).unwrap();
    scene.output.vtk = false;
    let footing = scene
        .rigid_bodies
        .iter_mut()
        .find(|b| b.name == "footing")
        .unwrap();
    footing.interface = pfem::scene::Interface::Rough;
    let (n, _, _) = nc(&scene, "tresca_adaptive_rough");
    let exact = reference().prandtl.n_c;
    let err = (n - exact) / exact;
    println!(
        "adaptive rough Tresca N_c = {n:.5} (error {:+.3} %)",
        100.0 * err
    );
    assert!(err.abs() < 2e-3, "N_c = {n}: error {:.3} %", 100.0 * err);
}

/// Mohr–Coulomb φ = 30° from a uniform cloud with `[adapt]`
/// (configs/footing_mc30_adaptive.toml, h = 0.5, no hand-placed zones):
/// within 0.3 % of the tabulated exact N_c (measured −0.18 % on 7,066
/// particles after 11 cycles, against −0.76 % for the hand-graded cloud),
/// the area of the layer unchanged.
#[test]
fn adaptive_mc30_from_a_uniform_cloud_within_three_tenths_of_a_percent() {
    let mut scene = Scene::load(Path::new("configs/footing_mc30_adaptive.toml")).unwrap();
    scene.output.vtk = false;
    let (n, summary, _) = nc(&scene, "mc30_adaptive");
    let table = &reference().prandtl_reissner;
    let exact = table.n_c(scene.materials[0].friction_angle);
    let err = (n - exact) / exact;
    println!(
        "adaptive MC φ=30° N_c = {n:.4} (exact {exact:.4}, error {:+.3} %, {} particles)",
        100.0 * err,
        summary.particles
    );
    assert!(err.abs() < 3e-3, "N_c = {n}: error {:.3} %", 100.0 * err);
    let area = 14.0 * 4.0;
    assert!((summary.area_final - area).abs() < 1e-12 * area);
}

/// The pressure iteration with ψ = φ flows by the φ-cone itself (the
/// ψ-cone through each lagged yield point is the yield cone): it must give
/// the associated N_c, and the pressure iteration must settle.
#[test]
fn pressure_iteration_with_psi_equal_phi_is_associated() {
    let mut scene = Scene::load(Path::new("configs/footing_mc30.toml")).unwrap();
    scene.output.vtk = false;
    let (assoc, _, _) = nc(&scene, "mc30_assoc");
    let m = &mut scene.materials[0];
    m.dilation_angle = Some(m.friction_angle);
    m.nonassociated = pfem::scene::NonAssociated::PressureIteration;
    let (lagged, _, out) = nc(&scene, "mc30_lagged");
    println!("N_c associated {assoc:.12}, pressure iteration ψ = φ {lagged:.12}");
    assert!(
        ((lagged - assoc) / assoc).abs() < 1e-9,
        "{lagged} vs {assoc}"
    );
    // The strength does not depend on the pressure: the second solve
    // confirms the first.
    let history = pfem::output::HistoryFile::read(&out.join("history.csv")).unwrap();
    assert_eq!(history.records[0].pressure_iterations, 2);
}

/// The strain rate read back at every stress point obeys the flow rule the
/// cone imposes: Tresca flows without volume change (ε̇v = 0, a zero cone),
/// Mohr–Coulomb φ = 30° dilates at least at ε̇v = sin φ·γ̇ (γ̇ the largest
/// engineering shear rate), and the fast-shearing points lie on that cone.
#[test]
fn stress_point_strain_rates_obey_the_flow_rule() {
    for (file, phi) in [
        ("configs/footing_tresca.toml", 0.0f64),
        ("configs/footing_mc30.toml", 30.0),
    ] {
        let scene = Scene::load(Path::new(file)).unwrap();
        let state = pfem::state::State::new(&scene);
        let ctx = pfem::step::Context::new(&scene, 1, &pfem::parallel::Serial);
        let solved = pfem::step::solve_step(&ctx, &state).unwrap();
        let rates = &solved.fields.strain_rate;
        assert_eq!(rates.len(), 3 * solved.mesh.elements.len());
        let shear = |r: &[f64; 3]| (r[0] - r[1]).hypot(2.0 * r[2]);
        let scale = rates.iter().map(shear).fold(0.0, f64::max);
        assert!(scale > 0.0);
        let s = phi.to_radians().sin();
        let mut tight = 0;
        for r in rates {
            let excess = r[0] + r[1] - s * shear(r);
            assert!(excess >= -1e-6 * scale, "{file}: ε̇v − sinφ·γ̇ = {excess:e}");
            if phi == 0.0 {
                assert!(
                    (r[0] + r[1]).abs() <= 1e-6 * scale,
                    "{file}: ε̇v = {:e}",
                    r[0] + r[1]
                );
            }
            if shear(r) > 0.1 * scale && excess <= 1e-6 * scale {
                tight += 1;
            }
        }
        println!("{file}: {tight} of {} points flow on the cone", rates.len());
        assert!(tight > 0, "{file}: no stress point flows on the cone");
    }
}

/// Resolution that follows the dissipation (`[adapt]`,
/// configs/footing_tresca_adaptive.toml): from a uniform cloud with no
/// hand-placed zones (h = 0.25, N_c +7.2 %), cycles of refinement where
/// the dissipation density jumps reach `N_c = 2 + π` within 0.1 %
/// (measured −0.05 % on 1,432 particles after 8 cycles), the error at
/// least 50 times below the uniform start's, the particles growing every
/// cycle, the area of the layer unchanged (no boundary triangle lost to
/// the alpha test next to a refined one); the refined cloud and the answer
/// are the same bytes on 2 parts as on 1. The cycles' values need not fall
/// monotonically: a Delaunay cloud with more particles is not a refinement
/// of the last mesh, so its space of velocities does not contain the old one.
#[test]
fn adaptive_tresca_from_a_uniform_cloud_within_a_tenth_of_a_percent() {
    let path = Path::new("configs/footing_tresca_adaptive.toml");
    let scene = Scene::load(path).unwrap();
    let (n, summary, out) = nc(&scene, "tresca_adaptive");
    let exact = reference().prandtl.n_c;
    let err = (n - exact) / exact;
    println!("adaptive Tresca N_c = {n:.5} (error {:+.3} %)", 100.0 * err);
    assert!(err.abs() < 1e-3, "N_c = {n}: error {:.3} %", 100.0 * err);
    let rows = read_adapt(&out);
    assert!(rows.len() >= 3, "{rows:?}");
    let first = rows[0].1 / exact - 1.0;
    assert!(
        first > 0.05,
        "the uniform start is {:.2} % off",
        100.0 * first
    );
    assert!(err.abs() < first / 50.0, "{rows:?}");
    for w in rows.windows(2) {
        assert!(w[1].0 > w[0].0, "{w:?}");
    }
    assert_eq!(summary.particles, rows.last().unwrap().0);
    let area = 6.0 * 2.0;
    assert!((summary.area_final - area).abs() < 1e-12 * area);
    let one = fresh_dir("prandtl", "tresca_adaptive_one_part");
    run_in_process(&scene, &one, 1);
    for file in ["adapt.csv", "summary.json", "history.csv"] {
        assert_eq!(
            std::fs::read(out.join(file)).unwrap(),
            std::fs::read(one.join(file)).unwrap(),
            "{file} differs between 2 parts and 1"
        );
    }
}
