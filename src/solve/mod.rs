//! Clarabel: settings, the call, and every `SolverStatus` mapped to an
//! outcome or a typed error.

use crate::config::{LinearSolver, SolverSettings};
use crate::program::ConicProgram;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use pfem_kernels::ConeKind;
use std::time::Instant;

/// Maps a kernel cone block to Clarabel's cone type (the one place this happens).
pub fn make_cone(c: &ConeKind) -> SupportedConeT<f64> {
    match *c {
        ConeKind::Zero(n) => SupportedConeT::ZeroConeT(n),
        ConeKind::Nonnegative(n) => SupportedConeT::NonnegativeConeT(n),
        ConeKind::SecondOrder(n) => SupportedConeT::SecondOrderConeT(n),
    }
}

/// How accurately the program was solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Accuracy {
    /// Within the requested tolerances.
    Full,
    /// Clarabel's "almost solved": within its reduced tolerances.
    Reduced,
}

/// A solved program: primal `x`, dual `z` (`P x + q + Aᵀ z = 0`), slacks `s`.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Primal unknowns, one per program column.
    pub x: Vec<f64>,
    /// Multipliers, one per program row.
    pub z: Vec<f64>,
    /// Slacks, one per program row.
    pub s: Vec<f64>,
    /// Primal objective value.
    pub objective: f64,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Wall seconds in Clarabel (set-up and solve).
    pub seconds: f64,
    /// Accuracy reached.
    pub accuracy: Accuracy,
}

/// Why a program has no usable solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The kinematic constraints admit no velocity field (primal infeasible):
    /// bodies locked against each other with no admissible mechanism.
    #[error("no admissible velocity field: the contact and flow constraints cannot all hold (Clarabel: {0:?}); the soil is locked — check the rigid bodies' velocities and the boundary conditions")]
    NoMechanism(SolverStatus),
    /// Dual infeasible: the dissipation is unbounded below, i.e. in a
    /// quasi-static step no static equilibrium exists.
    #[error("the scene has no static equilibrium — it collapses (Clarabel: {0:?}); run it in dynamic mode")]
    NoEquilibrium(SolverStatus),
    /// Iteration or time limit reached.
    #[error("the interior-point solver stopped at its limit after {iterations} iterations (Clarabel: {status:?}); raise solver.max_iter or loosen solver.tolerance")]
    Limit {
        /// Status.
        status: SolverStatus,
        /// Iterations done.
        iterations: u32,
    },
    /// Numerical trouble.
    #[error("the interior-point solver failed numerically (Clarabel: {0:?}); the mesh may contain degenerate elements")]
    Numerical(SolverStatus),
    /// Clarabel rejected its input.
    #[error("Clarabel rejected the program: {0}")]
    BadInput(String),
    /// The solve failed on rank 0 (as seen by the other ranks): its message.
    #[error("{0}")]
    OnRoot(String),
}

/// Solves a program with the given settings.
///
/// # Errors
/// A [`SolveError`] for every status other than solved / almost solved.
pub fn solve(prog: &ConicProgram, settings: &SolverSettings) -> Result<Solution, SolveError> {
    let t0 = Instant::now();
    let method = match settings.linear_solver {
        LinearSolver::Qdldl => "qdldl",
        LinearSolver::Faer => "faer",
    };
    let tol = settings.tolerance;
    let s = DefaultSettingsBuilder::default()
        .verbose(std::env::var_os("PFEM_SOLVER_VERBOSE").is_some())
        .max_iter(settings.max_iter)
        .tol_gap_abs(tol)
        .tol_gap_rel(tol)
        .tol_feas(tol)
        .tol_ktratio(tol.sqrt().min(1e-4))
        .direct_solve_method(method.to_string())
        .build()
        .map_err(|e| SolveError::BadInput(e.to_string()))?;
    let cones: Vec<_> = prog.cones.iter().map(make_cone).collect();
    let mut solver = DefaultSolver::new(&prog.p, &prog.q, &prog.a, &prog.b, &cones, s)
        .map_err(|e| SolveError::BadInput(e.to_string()))?;
    solver.solve();
    let sol = &solver.solution;
    let accuracy = match sol.status {
        SolverStatus::Solved => Accuracy::Full,
        SolverStatus::AlmostSolved => Accuracy::Reduced,
        st @ (SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible) => {
            return Err(SolveError::NoMechanism(st))
        }
        st @ (SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible) => {
            return Err(SolveError::NoEquilibrium(st))
        }
        st @ (SolverStatus::MaxIterations | SolverStatus::MaxTime) => {
            return Err(SolveError::Limit {
                status: st,
                iterations: sol.iterations,
            })
        }
        st @ (SolverStatus::NumericalError
        | SolverStatus::InsufficientProgress
        | SolverStatus::CallbackTerminated
        | SolverStatus::Unsolved) => return Err(SolveError::Numerical(st)),
    };
    if sol.x.iter().chain(&sol.z).any(|v| !v.is_finite()) {
        return Err(SolveError::Numerical(sol.status));
    }
    Ok(Solution {
        x: sol.x.clone(),
        z: sol.z.clone(),
        s: sol.s.clone(),
        objective: sol.obj_val,
        iterations: sol.iterations,
        seconds: t0.elapsed().as_secs_f64(),
        accuracy,
    })
}
