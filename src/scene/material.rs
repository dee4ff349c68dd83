//! Materials: yield criterion, strength, flow rule and density.

use super::{non_negative, Mode, Problems};
use serde::{Deserialize, Serialize};

/// Yield criterion.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// Tresca (φ = 0), cohesion = undrained strength.
    Tresca,
    /// Plane-strain Mohr–Coulomb.
    MohrCoulomb,
    /// Drucker–Prager matched to plane-strain Mohr–Coulomb.
    DruckerPrager,
}

/// A material.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name referenced by bodies.
    pub name: String,
    /// Yield criterion.
    pub model: Model,
    /// Cohesion c in Pa (≥ 0).
    pub cohesion: f64,
    /// Friction angle φ in degrees (0 ≤ φ < 90; must be 0 for Tresca).
    #[serde(default)]
    pub friction_angle: f64,
    /// Dilation angle ψ in degrees (0 ≤ ψ ≤ φ); defaults to φ (associated flow).
    #[serde(default)]
    pub dilation_angle: Option<f64>,
    /// How a dilation angle ψ < φ is handled.
    #[serde(default)]
    pub nonassociated: NonAssociated,
    /// Plastic shear strain γ_c over which the dilation angle falls
    /// linearly from ψ to 0 (the critical state): ψ(γp) = ψ·max(0, 1 − γp/γ_c),
    /// γp the particle's accumulated plastic shear strain. Pressure
    /// iteration only; without it ψ stays constant.
    #[serde(default)]
    pub dilatancy_strain: Option<f64>,
    /// Density ρ in kg/m³ (≥ 0; > 0 in dynamic mode).
    #[serde(default)]
    pub density: f64,
}

/// Treatment of non-associated flow (ψ < φ).
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum NonAssociated {
    /// Davis's reduction: associated flow with reduced (c*, φ*).
    #[default]
    Davis,
    /// Flow by the Mohr–Coulomb cone of angle ψ through each stress point's
    /// yield point at `p`, the mean stress of the previous iterate
    /// (Krabbenhoft et al.): strength `k = c·cosφ − p·sinφ`, and for ψ = 0
    /// incompressible flow (a Tresca problem of strength `k`). Each step is
    /// re-solved with the updated pressure until it changes by < 1 %.
    PressureIteration,
}

impl Material {
    /// The problems of the material at `at` (e.g. `materials[0]`) in a
    /// scene of `mode`.
    pub(crate) fn check(&self, mode: Mode, at: &str, p: &mut Problems) {
        let (c, phi, rho) = (self.cohesion, self.friction_angle, self.density);
        p.require(
            non_negative(c),
            &format!("{at}.cohesion"),
            || format!("cohesion must be ≥ 0, got {c:?}"),
            "use a cohesion ≥ 0 (in Pa)",
        );
        let phi_ok = non_negative(phi) && phi < 90.0;
        p.require(
            phi_ok,
            &format!("{at}.friction_angle"),
            || format!("the friction angle φ must satisfy 0 ≤ φ < 90 degrees, got {phi:?}"),
            "use a friction angle in degrees, 0 ≤ φ < 90",
        );
        if phi_ok && self.model == Model::Tresca && phi != 0.0 {
            p.fail(
                format!("{at}.friction_angle"),
                format!("the Tresca model has no friction, but friction_angle = {phi:?}"),
                "remove friction_angle, or use model = \"mohr-coulomb\"",
            );
        }
        if let Some(psi) = self.dilation_angle {
            let ok = non_negative(psi) && psi <= phi;
            p.require(
                ok,
                &format!("{at}.dilation_angle"),
                || format!("the dilation angle ψ must satisfy 0 ≤ ψ ≤ φ = {phi:?}, got {psi:?}"),
                "use a dilation angle between 0 and the friction angle, or omit it (ψ = φ)",
            );
        }
        if self.nonassociated == NonAssociated::PressureIteration {
            p.require(
                self.dilation_angle.is_some() && phi > 0.0,
                &format!("{at}.nonassociated"),
                || "nonassociated = \"pressure-iteration\" needs friction_angle > 0 and a dilation_angle (0 ≤ ψ ≤ φ)".into(),
                "set dilation_angle (for example 0.0), or use nonassociated = \"davis\"",
            );
        }
        if let Some(gc) = self.dilatancy_strain {
            p.require(
                gc.is_finite() && gc > 0.0,
                &format!("{at}.dilatancy_strain"),
                || format!("dilatancy_strain must be a plastic shear strain > 0, got {gc:?}"),
                "use a strain > 0 (for example 0.2), or remove the key to keep ψ constant",
            );
            p.require(
                self.nonassociated == NonAssociated::PressureIteration
                    && self.dilation_angle.is_some_and(|psi| psi > 0.0),
                &format!("{at}.dilatancy_strain"),
                || "dilatancy_strain needs nonassociated = \"pressure-iteration\" and a dilation_angle > 0".into(),
                "set nonassociated = \"pressure-iteration\" and dilation_angle > 0, or remove dilatancy_strain",
            );
        }
        p.require(
            non_negative(rho),
            &format!("{at}.density"),
            || format!("density must be ≥ 0, got {rho:?}"),
            "use a density ≥ 0 (in kg/m³)",
        );
        // `density` defaults to `f64::default()` (`#[serde(default)]`).
        let unset = f64::default();
        if mode == Mode::Dynamic && rho == unset {
            p.fail(
                format!("{at}.density"),
                format!("a dynamic scene needs a density > 0 (got {unset}, the default)"),
                "set density > 0 (in kg/m³), or use mode = \"quasi-static\"",
            );
        }
    }
}
