//! The pressure iteration of non-associated materials: the strength of a
//! pressure-dependent stress point is set by the mean stress it is lagged
//! from, so a step is re-solved with each pass's recovered mean stress until
//! it changes by no more than [`PRESSURE_TOLERANCE`] of its largest
//! magnitude, or [`MAX_PRESSURE_ITERATIONS`] passes.

use super::recover::StepResult;
use super::Context;
use crate::state::State;

/// Most solves per step of the pressure iteration.
pub const MAX_PRESSURE_ITERATIONS: u32 = 6;

/// The pressure iteration has converged when the lagged pressure changes
/// by no more than this fraction of its largest magnitude.
pub const PRESSURE_TOLERANCE: f64 = 0.01;

/// How the pressure iteration of one attempt ended.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PressureIteration {
    /// Solves (1 without non-associated materials).
    pub passes: u32,
    /// The last change of the lagged pressure relative to its largest
    /// magnitude (0 without non-associated materials).
    pub change: f64,
}

impl PressureIteration {
    /// Whether the iteration ended on its cap with the pressure still moving.
    pub fn unconverged(&self) -> bool {
        self.change > PRESSURE_TOLERANCE
    }
}

/// Runs `pass` with the state's lagged pressure, then (non-associated
/// materials only) again with each pass's recovered mean stress until it
/// converges or the cap is reached; returns the last pass's value.
///
/// # Errors
/// The error of the pass that failed, as it is.
pub fn iterate<T, E>(
    ctx: &Context,
    state: &State,
    mut pass: impl FnMut(&[f64]) -> Result<(T, StepResult), E>,
) -> Result<(T, StepResult, PressureIteration), E> {
    let mut pressure = state.particles.mean_stress.clone();
    let mut passes = 0;
    loop {
        let (value, res) = pass(&pressure)?;
        passes += 1;
        if !ctx.lagged {
            return Ok((
                value,
                res,
                PressureIteration {
                    passes,
                    change: 0.0,
                },
            ));
        }
        let scale = res
            .mean_stress
            .iter()
            .fold(0.0f64, |m, p| m.max(p.abs()))
            .max(1e-300);
        let change = res
            .mean_stress
            .iter()
            .zip(&pressure)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let change = change / scale;
        if change <= PRESSURE_TOLERANCE || passes >= MAX_PRESSURE_ITERATIONS {
            return Ok((value, res, PressureIteration { passes, change }));
        }
        pressure.clone_from(&res.mean_stress);
    }
}
