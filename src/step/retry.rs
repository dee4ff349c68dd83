//! Step-size control: after a solver failure, or (dynamic mode) a particle
//! moving more than `time.max_crossing` of its spacing, the step is retried
//! with Δt/2, up to `time.max_retries` times; a step that still moves a
//! particle too far is not accepted, and the run stops naming it. A
//! dynamic step starts from the last accepted Δt — [`GROWTH`] times it
//! when that step needed no retry — and at most the scene's: jumping back to the full Δt right after a
//! step that needed Δt/16 let one implicit step take up the whole
//! deceleration of a moving column — its kinetic energy 0.51 → 4e-5 in one
//! step at 50× the column's Δt, accelerating again at Δt/16 the next, every
//! other step frozen (docs/design.md §2.4 "Step size"). Every rank takes the same
//! decisions from the same broadcast fields.

use super::recover::StepResult;
use super::remesh::Mesh;
use super::solve::Unsolved;
use super::Context;
use crate::config::Mode;
use crate::error::Error;
use crate::state::State;

/// The accepted attempt of a step.
#[derive(Debug, Clone)]
pub struct Accepted<T> {
    /// What the attempt produced beside its fields.
    pub value: T,
    /// Its fields.
    pub fields: StepResult,
    /// Δt used.
    pub dt: f64,
    /// Retries needed.
    pub retries: u32,
}

/// Most a dynamic step's Δt grows over the last accepted one.
pub const GROWTH: f64 = 2.0;

/// The Δt a step is first tried with: the scene's, or in dynamic mode at
/// most `state.next_dt` (the last accepted Δt, × [`GROWTH`] when it needed
/// no retry).
pub fn first_dt(ctx: &Context, state: &State) -> f64 {
    let dt = ctx.scene.time.dt;
    match ctx.scene.mode {
        Mode::Dynamic if state.next_dt > 0.0 => dt.min(state.next_dt),
        _ => dt,
    }
}

/// Runs `attempt` at [`first_dt`], halving it after a failure or an
/// excessive crossing while retries remain.
///
/// # Errors
/// [`Error::Mesh`] when the mesh has no elements; the last solver failure,
/// with the step, when every retry failed.
pub fn halving<T>(
    ctx: &Context,
    state: &State,
    mesh: &Mesh,
    mut attempt: impl FnMut(f64) -> Result<(T, StepResult), Unsolved>,
) -> Result<Accepted<T>, Error> {
    let scene = ctx.scene;
    let mut dt = first_dt(ctx, state);
    let mut retries = 0;
    loop {
        let can_retry = retries < scene.time.max_retries;
        match attempt(dt) {
            Err(Unsolved::NoElements) => {
                return Err(Error::Mesh {
                    step: state.step + 1,
                    message: "the mesh has no elements".into(),
                })
            }
            Err(Unsolved::Failed(source)) if !can_retry => {
                return Err(Error::Solve {
                    step: state.step + 1,
                    time: state.time,
                    source,
                })
            }
            Err(Unsolved::Failed(_)) => {}
            Ok((value, fields)) => {
                let crossing = match scene.mode {
                    Mode::QuasiStatic => 0.0,
                    Mode::Dynamic => max_crossing(state, mesh, &fields, dt),
                };
                if crossing <= scene.time.max_crossing {
                    return Ok(Accepted {
                        value,
                        fields,
                        dt,
                        retries,
                    });
                }
                if !can_retry {
                    return Err(Error::Crossing {
                        step: state.step + 1,
                        time: state.time,
                        crossing,
                        dt,
                        max_crossing: scene.time.max_crossing,
                        retries,
                    });
                }
            }
        }
        retries += 1;
        dt *= 0.5;
    }
}

/// Largest move of a meshed particle in one step, in units of its nominal
/// spacing.
fn max_crossing(state: &State, mesh: &Mesh, res: &StepResult, dt: f64) -> f64 {
    mesh.triangles
        .iter()
        .flatten()
        .map(|&id| {
            let v = res.velocity[id as usize];
            dt * v[0].hypot(v[1]) / state.particles.spacing[id as usize]
        })
        .fold(0.0, f64::max)
}
