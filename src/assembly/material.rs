//! Materials as the assembly sees them: a dissipation form and a density.

use crate::config::{Material, Model, NonAssociated};
use pfem_kernels::{DissipationForm, DruckerPrager, MohrCoulomb, YieldCone, D2};

/// What the assembly needs of a material.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialForm {
    /// The dissipation form of its yield cone.
    pub dissipation: DissipationForm,
    /// Density ρ.
    pub density: f64,
    /// `Some((c, φ))` for non-associated flow by pressure iteration: the
    /// dissipation form is Tresca's and each stress point's strength is
    /// `k = max(0, c·cosφ − p·sinφ)`, `p` the lagged mean stress.
    pub pressure_dependent: Option<(f64, f64)>,
}

/// Davis's reduction for non-associated flow (dilation angle ψ < φ):
///
/// `tan φ* = sinφ·cosψ / (1 − sinφ·sinψ)`,  `c* = c·tanφ*/tanφ`
///
/// (Davis 1968; DESIGN.md §3). The material is then solved as associated
/// with (c*, φ*). Returns `(c*, φ*)` with φ in radians; unchanged for
/// ψ = φ or φ = 0.
pub fn davis(cohesion: f64, phi: f64, psi: f64) -> (f64, f64) {
    if phi == 0.0 || psi >= phi {
        return (cohesion, phi);
    }
    let tan_star = phi.sin() * psi.cos() / (1.0 - phi.sin() * psi.sin());
    (cohesion * tan_star / phi.tan(), tan_star.atan())
}

/// The yield cone of a material: the one place where the scene's model
/// becomes a kernel. A dilation angle below the friction angle is handled
/// by [`davis`].
pub fn yield_cone(m: &Material) -> Box<dyn YieldCone<D2>> {
    let phi = m.friction_angle.to_radians();
    let psi = m.dilation_angle.map_or(phi, f64::to_radians);
    let (c, phi) = davis(m.cohesion, phi, psi);
    match m.model {
        Model::Tresca => Box::new(MohrCoulomb::tresca(m.cohesion)),
        Model::MohrCoulomb => Box::new(MohrCoulomb::new(c, phi)),
        Model::DruckerPrager => Box::new(DruckerPrager::plane_strain_match(c, phi)),
    }
}

impl MaterialForm {
    /// The assembly's view of a material.
    pub fn new(m: &Material) -> Self {
        if m.nonassociated == NonAssociated::PressureIteration {
            return Self {
                dissipation: MohrCoulomb::tresca(1.0).dissipation_form(),
                density: m.density,
                pressure_dependent: Some((m.cohesion, m.friction_angle.to_radians())),
            };
        }
        Self {
            dissipation: yield_cone(m).dissipation_form(),
            density: m.density,
            pressure_dependent: None,
        }
    }

    /// Strength `k` at a stress point with lagged mean stress `p` (tension
    /// positive), for pressure-dependent materials.
    pub fn strength(&self, p: f64) -> Option<f64> {
        self.pressure_dependent
            .map(|(c, phi)| (c * phi.cos() - p * phi.sin()).max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn davis_reduction_matches_its_formula_and_limits() {
        let (phi, psi) = (30f64.to_radians(), 0.0);
        let (c, p) = davis(10.0, phi, psi);
        // ψ = 0: tan φ* = sin φ = 0.5.
        assert!((p.tan() - 0.5).abs() < 1e-15);
        assert!((c - 10.0 * 0.5 / phi.tan()).abs() < 1e-12);
        // Associated flow is unchanged.
        assert_eq!(davis(10.0, phi, phi), (10.0, phi));
        // φ* < φ for ψ < φ.
        let (_, p2) = davis(0.0, 20f64.to_radians(), 10f64.to_radians());
        assert!(p2 < 20f64.to_radians() && p2 > 0.0);
    }
}
