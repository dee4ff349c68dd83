//! Materials as the assembly sees them: a dissipation form and a density.

use crate::config::{Material, Model};
use pfem_kernels::{DissipationForm, DruckerPrager, MohrCoulomb, YieldCone, D2};

/// What the assembly needs of a material.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialForm {
    /// The dissipation form of its yield cone.
    pub dissipation: DissipationForm,
    /// Density ρ.
    pub density: f64,
}

/// The yield cone of a material: the one place where the scene's model
/// becomes a kernel.
pub fn yield_cone(m: &Material) -> Box<dyn YieldCone<D2>> {
    let phi = m.friction_angle.to_radians();
    match m.model {
        Model::Tresca => Box::new(MohrCoulomb::tresca(m.cohesion)),
        Model::MohrCoulomb => Box::new(MohrCoulomb::new(m.cohesion, phi)),
        Model::DruckerPrager => Box::new(DruckerPrager::plane_strain_match(m.cohesion, phi)),
    }
}

impl MaterialForm {
    /// The assembly's view of a material.
    pub fn new(m: &Material) -> Self {
        Self {
            dissipation: yield_cone(m).dissipation_form(),
            density: m.density,
        }
    }
}
