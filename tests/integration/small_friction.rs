//! Mohr–Coulomb at friction angles near 0 solves fully and tends to Tresca
//! (kernels: `MohrCoulomb`'s near-Tresca dissipation form). With the
//! auxiliary eliminated, the footing below failed numerically at
//! φ ≤ 1e-4° and ended "almost solved" at 1e-2°.

use crate::common::{fresh_dir, run_in_process};
use pfem::scene::{Model, NonAssociated, Scene};
use std::path::Path;

/// Prandtl's exact `N_c(φ) = (N_q − 1)·cotφ`, `N_q = e^{π tanφ} tan²(45° + φ/2)`,
/// φ in degrees (> 0).
fn exact_nc(phi_deg: f64) -> f64 {
    let phi = phi_deg.to_radians();
    let nq = (std::f64::consts::PI * phi.tan()).exp()
        * (std::f64::consts::FRAC_PI_4 + phi / 2.0).tan().powi(2);
    (nq - 1.0) / phi.tan()
}

/// Relative slack for the solver: ten times the scene's tolerance (1e-8).
const SOLVER: f64 = 1e-7;

/// The footing's N_c at friction angle `phi_deg` (0: Tresca), one step,
/// after asserting that the step was solved to full accuracy without a retry.
fn footing_nc(phi_deg: f64, pressure_iteration: bool) -> f64 {
    let mut s = Scene::load(Path::new("tests/scenes/footing_small.toml")).unwrap();
    assert_eq!(s.solver.tolerance, Some(1e-8), "SOLVER is sized for it");
    s.time.steps = 1;
    let m = &mut s.materials[0];
    if phi_deg > 0.0 {
        m.model = Model::MohrCoulomb;
        m.friction_angle = phi_deg;
    }
    if pressure_iteration {
        m.dilation_angle = Some(0.0);
        m.nonassociated = NonAssociated::PressureIteration;
    }
    s.name = format!("footing_phi{phi_deg:e}_pi{pressure_iteration}");
    let sum = run_in_process(&s, &fresh_dir("small_friction", &s.name), 1);
    assert_eq!(sum.almost_solved_steps, 0, "{}: almost solved", s.name);
    assert_eq!(sum.retries, 0, "{}: retried", s.name);
    sum.bearing_capacity_factor
        .expect("bearing-capacity report")
}

/// N_c at φ = 1e-5° and 1e-2° within the friction's own effect of the same
/// scene's Tresca N_c: the exact relative rise `N_c(φ)/(2 + π) − 1`
/// (4.5e-7 and 4.5e-4), doubled for the coarse mesh, plus the solver's
/// slack. At 1e-2° the rise itself must show (it is 2.7e-4 here, over a
/// thousand times the solver's noise). The ψ = 0 pressure iteration, whose
/// cut-off at c·cotφ had the same 1/φ coefficient, as well at 1e-5°.
#[test]
fn mohr_coulomb_near_zero_friction_solves_fully_and_tends_to_tresca() {
    let tresca = footing_nc(0.0, false);
    assert!(tresca > 4.0, "the footing carries load: N_c = {tresca}");
    let rise = |phi: f64| 2.0 * (exact_nc(phi) / (2.0 + std::f64::consts::PI) - 1.0) + SOLVER;
    for (phi, pressure_iteration) in [(1e-5, false), (1e-2, false), (1e-5, true)] {
        let nc = footing_nc(phi, pressure_iteration);
        let rel = nc / tresca - 1.0;
        assert!(
            rel.abs() <= rise(phi),
            "φ = {phi}° (pressure iteration {pressure_iteration}): N_c = {nc} against \
             Tresca's {tresca}, relative {rel:e}, bound {:e}",
            rise(phi)
        );
        if phi >= 1e-2 {
            assert!(
                rel > 100.0 * SOLVER,
                "φ = {phi}°: no rise over Tresca ({rel:e})"
            );
        }
    }
}
