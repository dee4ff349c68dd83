//! Top-level error: the layers' errors with the context a user needs.

use crate::config::SceneError;
use crate::solve::SolveError;
use std::path::PathBuf;

/// Anything that ends a run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scene file is invalid (exit code 2).
    #[error("{0}")]
    Scene(#[from] SceneError),
    /// The solver failed at a step.
    #[error("step {step} (t = {time}): {source}")]
    Solve {
        /// Step number (1-based).
        step: usize,
        /// Time at the start of the step.
        time: f64,
        /// Cause.
        source: SolveError,
    },
    /// Writing output failed.
    #[error("output: {0}")]
    Output(#[from] crate::output::OutputError),
    /// An I/O error on a path.
    #[error("{}: {source}", path.display())]
    Io {
        /// Path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// A dynamic step still moves a particle too far at the smallest Δt
    /// the step-size control may try.
    #[error("step {step} (t = {time}): a particle moves {crossing:.3} of its spacing at Δt = {dt:e}, more than time.max_crossing = {max_crossing} after {retries} halvings of Δt; the step is not accepted — lower time.dt or raise time.max_retries")]
    Crossing {
        /// Step number (1-based).
        step: usize,
        /// Time at the start of the step.
        time: f64,
        /// Largest move, in units of the particle's spacing.
        crossing: f64,
        /// The last Δt tried.
        dt: f64,
        /// `time.max_crossing`.
        max_crossing: f64,
        /// Halvings done (`time.max_retries`).
        retries: u32,
    },
    /// The mesh of a step is unusable.
    #[error("step {step}: {message}")]
    Mesh {
        /// Step number.
        step: usize,
        /// What is wrong.
        message: String,
    },
}

impl Error {
    /// Process exit code: 2 for bad input, 1 for everything else.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Scene(_) => 2,
            _ => 1,
        }
    }
}
