//! The run's energy budget: each term summed over the steps, and how well
//! the step identity closed.

use crate::record::StepRecord;

/// The `energy` block of summary.json: every term of the steps' budgets
/// summed over the run (see `crate::energy`), with the largest relative
/// residual over the steps whose terms exceed 1e-6 of the run's largest
/// step (the others are at rest, their terms solver noise), how many steps
/// were at rest, and the largest absolute misfit of any step.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnergyTotals {
    /// Σ (v − vₙ)ᵀMv.
    pub energy_inertia: f64,
    /// Σ change of ½vᵀMv.
    pub energy_kinetic_change: f64,
    /// Σ backward Euler's ½(v − vₙ)ᵀM(v − vₙ).
    pub energy_numerical: f64,
    /// Σ work of gravity on the soil.
    pub work_gravity_soil: f64,
    /// Σ work of gravity on free bodies.
    pub work_gravity_bodies: f64,
    /// Σ work of applied loads.
    pub work_applied: f64,
    /// Σ work of prescribed bodies on the soil.
    pub work_driven: f64,
    /// Σ plastic dissipation.
    pub dissipation_plastic: f64,
    /// Σ contact dissipation.
    pub dissipation_contact: f64,
    /// Σ energy let in by the solver's complementarity gap.
    #[serde(default)]
    pub energy_solver_gap: f64,
    /// Largest relative residual of a moving step.
    pub energy_residual_max: f64,
    /// Steps at rest (terms below 1e-6 of the largest step's).
    pub steps_at_rest: usize,
    /// Largest absolute misfit of any step.
    pub energy_misfit_max: f64,
}

/// Sums the energy records of `records`.
pub fn energy_totals(records: &[StepRecord]) -> EnergyTotals {
    let scale: Vec<f64> = records.iter().map(|r| r.energy.scale()).collect();
    let largest = scale.iter().cloned().fold(0.0, f64::max);
    let moving = |s: f64| s >= 1e-6 * largest;
    let sum = |f: fn(&StepRecord) -> f64| records.iter().map(f).sum::<f64>();
    EnergyTotals {
        energy_inertia: sum(|r| r.energy.budget.inertia),
        energy_kinetic_change: sum(|r| r.energy.budget.kinetic_change),
        energy_numerical: sum(|r| r.energy.budget.numerical_dissipation),
        work_gravity_soil: sum(|r| r.energy.budget.work_gravity_soil),
        work_gravity_bodies: sum(|r| r.energy.budget.work_gravity_bodies),
        work_applied: sum(|r| r.energy.budget.work_applied),
        work_driven: sum(|r| r.energy.budget.work_driven),
        dissipation_plastic: sum(|r| r.energy.budget.dissipation_plastic),
        dissipation_contact: sum(|r| r.energy.budget.dissipation_contact),
        energy_solver_gap: sum(|r| r.energy.budget.solver_gap),
        energy_residual_max: records
            .iter()
            .zip(&scale)
            .filter(|(_, s)| moving(**s))
            .map(|(r, _)| r.energy.residual)
            .fold(0.0, f64::max),
        steps_at_rest: scale.iter().filter(|s| !moving(**s)).count(),
        energy_misfit_max: records.iter().map(|r| r.energy.misfit).fold(0.0, f64::max),
    }
}
