//! history.csv's record: [`StepRecord`], with a [`BodyRecord`] per rigid
//! body and an [`EnergyRecord`], each through a serde form whose field
//! names are the columns.

use super::columns;
use crate::energy::EnergyBudget;
use serde::de::{self, DeserializeOwned, Deserializer, MapAccess, Visitor};
use serde::ser::{SerializeTuple, Serializer};
use serde::{Deserialize, Serialize};

/// A real as Rust's `{}` writes it, for `#[serde(serialize_with)]`.
fn real<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(x)
}

/// One row of history.csv: the step's columns, then each rigid body's
/// (named `NAME_x`, … after the body, see [`BodyRecord`]), then the energy
/// columns ([`EnergyRecord`]). Its serde form is that row: written as the
/// cells in order, read as a map from column name to cell (a row that
/// `csv` reads with its header), bodies in the order of their first
/// column.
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

/// The step's own columns of history.csv (those of [`StepRecord`] before
/// the bodies').
#[derive(Serialize, Deserialize)]
struct StepColumns {
    step: usize,
    #[serde(serialize_with = "real")]
    time: f64,
    #[serde(serialize_with = "real")]
    dt: f64,
    retries: u32,
    particles: usize,
    elements: usize,
    #[serde(serialize_with = "real")]
    area: f64,
    #[serde(serialize_with = "real")]
    kinetic_energy: f64,
    ipm_iterations: u32,
    pressure_iterations: u32,
    #[serde(serialize_with = "real")]
    pressure_change: f64,
}

impl StepColumns {
    fn of(r: &StepRecord) -> Self {
        StepColumns {
            step: r.step,
            time: r.time,
            dt: r.dt,
            retries: r.retries,
            particles: r.particles,
            elements: r.elements,
            area: r.area,
            kinetic_energy: r.kinetic_energy,
            ipm_iterations: r.ipm_iterations,
            pressure_iterations: r.pressure_iterations,
            pressure_change: r.pressure_change,
        }
    }

    fn record(self, bodies: Vec<BodyRecord>, energy: EnergyRecord) -> StepRecord {
        StepRecord {
            step: self.step,
            time: self.time,
            dt: self.dt,
            retries: self.retries,
            particles: self.particles,
            elements: self.elements,
            area: self.area,
            kinetic_energy: self.kinetic_energy,
            ipm_iterations: self.ipm_iterations,
            pressure_iterations: self.pressure_iterations,
            pressure_change: self.pressure_change,
            bodies,
            energy,
        }
    }
}

/// A rigid body's columns of a step, `NAME_` and the names of its serde
/// form: bounding-box lower-left corner `x`, `y`, force of the soil `fx`,
/// `fy`, reference-point (centroid) position `cx`, `cy`, displacement
/// `dx`, `dy`, velocity `vx`, `vy`, angular velocity `omega`, rotation
/// `angle`, moment `moment`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(from = "BodyColumns", into = "BodyColumns")]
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

/// The serde form of [`BodyRecord`]: one field per column.
#[derive(Serialize, Deserialize)]
struct BodyColumns {
    #[serde(serialize_with = "real")]
    x: f64,
    #[serde(serialize_with = "real")]
    y: f64,
    #[serde(serialize_with = "real")]
    fx: f64,
    #[serde(serialize_with = "real")]
    fy: f64,
    #[serde(serialize_with = "real")]
    cx: f64,
    #[serde(serialize_with = "real")]
    cy: f64,
    #[serde(serialize_with = "real")]
    dx: f64,
    #[serde(serialize_with = "real")]
    dy: f64,
    #[serde(serialize_with = "real")]
    vx: f64,
    #[serde(serialize_with = "real")]
    vy: f64,
    #[serde(serialize_with = "real")]
    omega: f64,
    #[serde(serialize_with = "real")]
    angle: f64,
    #[serde(serialize_with = "real")]
    moment: f64,
}

impl From<BodyRecord> for BodyColumns {
    fn from(b: BodyRecord) -> Self {
        let [x, y] = b.x;
        let [fx, fy] = b.force;
        let [cx, cy] = b.centroid;
        let [dx, dy] = b.displacement;
        let [vx, vy] = b.velocity;
        BodyColumns {
            x,
            y,
            fx,
            fy,
            cx,
            cy,
            dx,
            dy,
            vx,
            vy,
            omega: b.omega,
            angle: b.angle,
            moment: b.moment,
        }
    }
}

impl From<BodyColumns> for BodyRecord {
    fn from(c: BodyColumns) -> Self {
        BodyRecord {
            x: [c.x, c.y],
            force: [c.fx, c.fy],
            centroid: [c.cx, c.cy],
            displacement: [c.dx, c.dy],
            velocity: [c.vx, c.vy],
            omega: c.omega,
            angle: c.angle,
            moment: c.moment,
        }
    }
}

/// The energy columns of a step: the budget's terms (`energy_inertia`,
/// `energy_kinetic_change`, `energy_numerical`, `work_gravity_soil`,
/// `work_gravity_bodies`, `work_applied`, `work_driven`,
/// `dissipation_plastic`, `dissipation_contact`, `energy_solver_gap`), then `energy_residual`
/// (relative to the step's own terms) and `energy_misfit` (the absolute
/// |inertia − right side|: at rest every term is solver noise and only
/// the latter means anything).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(from = "EnergyColumns", into = "EnergyColumns")]
pub struct EnergyRecord {
    /// The step's budget.
    pub budget: EnergyBudget,
    /// Misfit relative to the step's terms.
    pub residual: f64,
    /// Absolute misfit.
    pub misfit: f64,
}

/// The serde form of [`EnergyRecord`]: one field per column.
#[derive(Serialize, Deserialize)]
struct EnergyColumns {
    #[serde(serialize_with = "real")]
    energy_inertia: f64,
    #[serde(serialize_with = "real")]
    energy_kinetic_change: f64,
    #[serde(serialize_with = "real")]
    energy_numerical: f64,
    #[serde(serialize_with = "real")]
    work_gravity_soil: f64,
    #[serde(serialize_with = "real")]
    work_gravity_bodies: f64,
    #[serde(serialize_with = "real")]
    work_applied: f64,
    #[serde(serialize_with = "real")]
    work_driven: f64,
    #[serde(serialize_with = "real")]
    dissipation_plastic: f64,
    #[serde(serialize_with = "real")]
    dissipation_contact: f64,
    #[serde(serialize_with = "real", default)]
    energy_solver_gap: f64,
    #[serde(serialize_with = "real")]
    energy_residual: f64,
    #[serde(serialize_with = "real")]
    energy_misfit: f64,
}

impl From<EnergyRecord> for EnergyColumns {
    fn from(e: EnergyRecord) -> Self {
        let b = e.budget;
        EnergyColumns {
            energy_inertia: b.inertia,
            energy_kinetic_change: b.kinetic_change,
            energy_numerical: b.numerical_dissipation,
            work_gravity_soil: b.work_gravity_soil,
            work_gravity_bodies: b.work_gravity_bodies,
            work_applied: b.work_applied,
            work_driven: b.work_driven,
            dissipation_plastic: b.dissipation_plastic,
            dissipation_contact: b.dissipation_contact,
            energy_solver_gap: b.solver_gap,
            energy_residual: e.residual,
            energy_misfit: e.misfit,
        }
    }
}

impl From<EnergyColumns> for EnergyRecord {
    fn from(c: EnergyColumns) -> Self {
        EnergyRecord {
            budget: EnergyBudget {
                inertia: c.energy_inertia,
                kinetic_change: c.energy_kinetic_change,
                numerical_dissipation: c.energy_numerical,
                work_gravity_soil: c.work_gravity_soil,
                work_gravity_bodies: c.work_gravity_bodies,
                work_applied: c.work_applied,
                work_driven: c.work_driven,
                dissipation_plastic: c.dissipation_plastic,
                dissipation_contact: c.dissipation_contact,
                solver_gap: c.energy_solver_gap,
            },
            residual: c.energy_residual,
            misfit: c.energy_misfit,
        }
    }
}

impl EnergyRecord {
    /// The record of a budget.
    pub fn of(budget: &EnergyBudget) -> Self {
        EnergyRecord {
            budget: *budget,
            residual: budget.residual(),
            misfit: budget.misfit(),
        }
    }

    /// The sum of the magnitudes of the budget's terms.
    pub fn scale(&self) -> f64 {
        self.budget.scale()
    }
}

/// The part of a history.csv row a column belongs to.
enum Column<'a> {
    Step,
    /// A rigid body's column: its name and the column of [`BodyRecord`].
    Body(&'a str, &'a str),
    Energy,
}

impl<'a> Column<'a> {
    /// The part of column `name`; `None` for a column no history has.
    fn of(name: &'a str) -> Option<Self> {
        if columns::<StepColumns>().contains(&name) {
            Some(Column::Step)
        } else if columns::<EnergyRecord>().contains(&name) {
            Some(Column::Energy)
        } else {
            let (body, column) = name.rsplit_once('_')?;
            columns::<BodyRecord>()
                .contains(&column)
                .then_some(Column::Body(body, column))
        }
    }
}

/// Some of a row's cells with their column names, to deserialize a record
/// from by name.
#[derive(Default)]
struct Cells {
    names: csv::StringRecord,
    cells: csv::StringRecord,
}

impl Cells {
    fn push(&mut self, name: &str, cell: &str) {
        self.names.push_field(name);
        self.cells.push_field(cell);
    }

    fn read<T: DeserializeOwned>(&self) -> Result<T, csv::Error> {
        self.cells.deserialize(Some(&self.names))
    }
}

impl Serialize for StepRecord {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut row = s.serialize_tuple(self.bodies.len() + 2)?;
        row.serialize_element(&StepColumns::of(self))?;
        for b in &self.bodies {
            row.serialize_element(b)?;
        }
        row.serialize_element(&self.energy)?;
        row.end()
    }
}

impl<'de> Deserialize<'de> for StepRecord {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Row;

        impl<'de> Visitor<'de> for Row {
            type Value = StepRecord;

            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a history.csv row, by column name")
            }

            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<StepRecord, A::Error> {
                let (mut step, mut energy) = (Cells::default(), Cells::default());
                let mut bodies: Vec<(String, Cells)> = Vec::new();
                while let Some((name, cell)) = map.next_entry::<String, String>()? {
                    match Column::of(&name) {
                        Some(Column::Step) => step.push(&name, &cell),
                        Some(Column::Energy) => energy.push(&name, &cell),
                        Some(Column::Body(body, column)) => {
                            match bodies.iter_mut().find(|(b, _)| b == body) {
                                Some((_, cells)) => cells.push(column, &cell),
                                None => {
                                    let mut cells = Cells::default();
                                    cells.push(column, &cell);
                                    bodies.push((body.to_string(), cells));
                                }
                            }
                        }
                        None => {
                            return Err(de::Error::custom(format!(
                                "no history has a column {name:?}"
                            )))
                        }
                    }
                }
                let bodies = bodies
                    .iter()
                    .map(|(_, cells)| cells.read())
                    .collect::<Result<_, _>>()
                    .map_err(de::Error::custom)?;
                let energy = energy.read().map_err(de::Error::custom)?;
                let step: StepColumns = step.read().map_err(de::Error::custom)?;
                Ok(step.record(bodies, energy))
            }
        }

        d.deserialize_map(Row)
    }
}

impl StepRecord {
    /// Number of columns of a history with `bodies` rigid bodies.
    pub fn width(bodies: usize) -> usize {
        columns::<StepColumns>().len()
            + bodies * columns::<BodyRecord>().len()
            + columns::<EnergyRecord>().len()
    }

    /// The header of a history with rigid bodies `names`.
    pub fn header(names: &[String]) -> Vec<String> {
        let mut h: Vec<String> = columns::<StepColumns>()
            .iter()
            .map(|s| s.to_string())
            .collect();
        for n in names {
            h.extend(columns::<BodyRecord>().iter().map(|c| format!("{n}_{c}")));
        }
        h.extend(columns::<EnergyRecord>().iter().map(|s| s.to_string()));
        h
    }

    /// The rigid bodies of a history's header, in the order of their first
    /// column; `None` if a column is none that a history has.
    pub fn bodies_of(header: &[String]) -> Option<Vec<String>> {
        let mut names: Vec<String> = Vec::new();
        for h in header {
            if let Column::Body(body, _) = Column::of(h)? {
                if !names.iter().any(|n| n == body) {
                    names.push(body.to_string());
                }
            }
        }
        Some(names)
    }
}
