//! The typed records of a run: one [`StepRecord`] per step (history.csv)
//! and one [`TimingRecord`] per step (timings.csv). The driver makes them,
//! `crate::output` writes and reads them, `crate::report` and the tests
//! read their fields, never column names.

use crate::energy::{EnergyBudget, HISTORY_ENERGY_COLUMNS};

/// Per-body history.csv columns, in order, after `NAME_`: bounding-box
/// lower-left corner, force of the soil, reference-point (centroid)
/// position, displacement, velocity, angular velocity, rotation, moment.
pub const HISTORY_BODY_COLUMNS: [&str; 13] = [
    "x", "y", "fx", "fy", "cx", "cy", "dx", "dy", "vx", "vy", "omega", "angle", "moment",
];

/// The step-independent columns of history.csv, in order.
pub const HISTORY_STEP_COLUMNS: [&str; 11] = [
    "step",
    "time",
    "dt",
    "retries",
    "particles",
    "elements",
    "area",
    "kinetic_energy",
    "ipm_iterations",
    "pressure_iterations",
    "pressure_change",
];

/// One row of history.csv.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepRecord {
    /// Step number (1-based).
    pub step: usize,
    /// Time at the start of the step.
    pub time: f64,
    /// Δt used.
    pub dt: f64,
    /// Retries with Δt/2.
    pub retries: u32,
    /// Particles.
    pub particles: usize,
    /// Elements.
    pub elements: usize,
    /// Mesh area.
    pub area: f64,
    /// Kinetic energy `½vᵀMv` of the solved velocities.
    pub kinetic_energy: f64,
    /// Interior-point iterations of the last solve.
    pub ipm_iterations: u32,
    /// Solves of the pressure iteration.
    pub pressure_iterations: u32,
    /// The pressure iteration's last relative change.
    pub pressure_change: f64,
    /// One record per rigid body, in scene order.
    pub bodies: Vec<BodyRecord>,
    /// The step's energy budget.
    pub energy: EnergyRecord,
}

/// A rigid body's columns of a step (named `NAME_x`, … in the header; see
/// [`HISTORY_BODY_COLUMNS`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BodyRecord {
    /// Lower-left corner of its bounding box at the start of the step.
    pub x: [f64; 2],
    /// Force of the soil on it.
    pub force: [f64; 2],
    /// Reference point (centroid).
    pub centroid: [f64; 2],
    /// Displacement since the start.
    pub displacement: [f64; 2],
    /// Velocity in the step.
    pub velocity: [f64; 2],
    /// Angular velocity.
    pub omega: f64,
    /// Rotation since the start.
    pub angle: f64,
    /// Moment of the soil about the centroid.
    pub moment: f64,
}

impl BodyRecord {
    /// The values in the order of [`HISTORY_BODY_COLUMNS`].
    pub fn values(&self) -> [f64; 13] {
        let (x, f, c, d, v) = (
            self.x,
            self.force,
            self.centroid,
            self.displacement,
            self.velocity,
        );
        [
            x[0],
            x[1],
            f[0],
            f[1],
            c[0],
            c[1],
            d[0],
            d[1],
            v[0],
            v[1],
            self.omega,
            self.angle,
            self.moment,
        ]
    }

    /// The record of the values in the order of [`HISTORY_BODY_COLUMNS`].
    pub fn from_values(v: &[f64]) -> Self {
        BodyRecord {
            x: [v[0], v[1]],
            force: [v[2], v[3]],
            centroid: [v[4], v[5]],
            displacement: [v[6], v[7]],
            velocity: [v[8], v[9]],
            omega: v[10],
            angle: v[11],
            moment: v[12],
        }
    }
}

/// The energy columns of a step (see [`HISTORY_ENERGY_COLUMNS`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergyRecord {
    /// The step's budget.
    pub budget: EnergyBudget,
    /// Misfit relative to the step's terms.
    pub residual: f64,
    /// Absolute misfit.
    pub misfit: f64,
}

impl EnergyRecord {
    /// The record of a budget.
    pub fn of(budget: &EnergyBudget) -> Self {
        let v = budget.history_values();
        EnergyRecord {
            budget: *budget,
            residual: v[9],
            misfit: v[10],
        }
    }

    /// The values in the order of [`HISTORY_ENERGY_COLUMNS`].
    pub fn values(&self) -> [f64; 11] {
        let mut v = self.budget.history_values();
        v[9] = self.residual;
        v[10] = self.misfit;
        v
    }

    /// The record of the values in the order of [`HISTORY_ENERGY_COLUMNS`].
    pub fn from_values(v: &[f64]) -> Self {
        EnergyRecord {
            budget: EnergyBudget {
                inertia: v[0],
                kinetic_change: v[1],
                numerical_dissipation: v[2],
                work_gravity_soil: v[3],
                work_gravity_bodies: v[4],
                work_applied: v[5],
                work_driven: v[6],
                dissipation_plastic: v[7],
                dissipation_contact: v[8],
            },
            residual: v[9],
            misfit: v[10],
        }
    }

    /// The sum of the magnitudes of the budget's terms.
    pub fn scale(&self) -> f64 {
        self.budget.scale()
    }
}

impl StepRecord {
    /// Number of columns of a history with `bodies` rigid bodies.
    pub fn width(bodies: usize) -> usize {
        HISTORY_STEP_COLUMNS.len()
            + bodies * HISTORY_BODY_COLUMNS.len()
            + HISTORY_ENERGY_COLUMNS.len()
    }

    /// The header of a history with rigid bodies `names`.
    pub fn header(names: &[String]) -> Vec<String> {
        let mut h: Vec<String> = HISTORY_STEP_COLUMNS.iter().map(|s| s.to_string()).collect();
        for n in names {
            h.extend(HISTORY_BODY_COLUMNS.iter().map(|c| format!("{n}_{c}")));
        }
        h.extend(HISTORY_ENERGY_COLUMNS.iter().map(|s| s.to_string()));
        h
    }

    /// The record of one row of numbers with `bodies` rigid bodies.
    pub fn from_values(v: &[f64], bodies: usize) -> Self {
        let nb = HISTORY_BODY_COLUMNS.len();
        let e = HISTORY_STEP_COLUMNS.len() + bodies * nb;
        StepRecord {
            step: v[0] as usize,
            time: v[1],
            dt: v[2],
            retries: v[3] as u32,
            particles: v[4] as usize,
            elements: v[5] as usize,
            area: v[6],
            kinetic_energy: v[7],
            ipm_iterations: v[8] as u32,
            pressure_iterations: v[9] as u32,
            pressure_change: v[10],
            bodies: (0..bodies)
                .map(|b| {
                    let s = HISTORY_STEP_COLUMNS.len() + b * nb;
                    BodyRecord::from_values(&v[s..s + nb])
                })
                .collect(),
            energy: EnergyRecord::from_values(&v[e..]),
        }
    }
}

/// One row of timings.csv: the wall seconds of a step's phases, every
/// retried attempt and pressure pass included.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TimingRecord {
    /// Step number (1-based).
    pub step: usize,
    /// Partition, Delaunay, alpha shape, elements.
    pub t_mesh: f64,
    /// Assembly and gather.
    pub t_assemble: f64,
    /// Solve and recovery (other ranks: waiting for rank 0).
    pub t_solve: f64,
    /// VTK and CSV.
    pub t_output: f64,
}

impl TimingRecord {
    /// The header of timings.csv.
    pub fn header() -> Vec<String> {
        ["step", "t_mesh", "t_assemble", "t_solve", "t_output"]
            .map(String::from)
            .to_vec()
    }
}
