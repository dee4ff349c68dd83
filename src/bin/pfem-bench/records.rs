//! Every read of a run's outputs, in one place: its summary (`summary.json`,
//! or the value `driver::run` returns), its `history.csv` and its
//! `timings.json`. The benchmarks see typed accessors only; every JSON key
//! and history column name they depend on is spelt here.
//!
//! A number that is missing (or null) reads as NaN, a count as 0 and a flag
//! as false: the driver writes all of them, so these only matter for a
//! damaged file.

use pfem::output::HistoryTable;
use serde_json::Value;
use std::path::Path;

/// A run's summary.
pub struct Summary(Value);

impl From<Value> for Summary {
    fn from(v: Value) -> Self {
        Summary(v)
    }
}

impl Summary {
    /// `dir/summary.json`.
    pub fn read(dir: &Path) -> Result<Self, pfem::Error> {
        read_json(&dir.join("summary.json")).map(Summary)
    }

    /// Particles at the end of the run.
    pub fn particles(&self) -> usize {
        count(&self.0["particles"])
    }

    /// Elements of the last mesh.
    pub fn elements(&self) -> usize {
        count(&self.0["elements"])
    }

    /// Unknowns of the last program.
    pub fn unknowns(&self) -> usize {
        count(&self.0["unknowns"])
    }

    /// Steps taken.
    pub fn steps(&self) -> usize {
        count(&self.0["steps"])
    }

    /// Time at the end of the run, s.
    pub fn time(&self) -> f64 {
        num(&self.0["time"])
    }

    /// Whether the run ended at rest (`time.stop_at_rest`).
    pub fn stopped_at_rest(&self) -> bool {
        self.0["stopped_at_rest"].as_bool().unwrap_or(false)
    }

    /// N_c of the footing the scene reports on.
    pub fn bearing_capacity_factor(&self) -> f64 {
        num(&self.0["bearing_capacity_factor"])
    }

    /// Mesh area at the first step.
    pub fn area_initial(&self) -> f64 {
        num(&self.0["area_initial"])
    }

    /// Relative change of the mesh area over the run.
    pub fn area_change(&self) -> f64 {
        num(&self.0["area_final"]) / self.area_initial() - 1.0
    }

    /// The granular column's report (all NaN where the scene has none).
    pub fn column(&self) -> Column<'_> {
        Column(&self.0["granular_column"])
    }
}

/// The `granular_column` part of a summary.
pub struct Column<'a>(&'a Value);

impl Column<'_> {
    /// (L∞ − L0)/L0.
    pub fn normalised_runout(&self) -> f64 {
        num(&self.0["normalised_runout"])
    }

    /// Lube et al.'s (L∞ − L0)/L0 for the column's aspect ratio.
    pub fn lube_normalised_runout(&self) -> f64 {
        num(&self.0["lube_normalised_runout"])
    }

    /// The least (L∞ − L0)/L0 of a deposit at rest.
    pub fn static_bound_normalised_runout(&self) -> f64 {
        num(&self.0["static_bound_normalised_runout"])
    }

    /// H∞, m.
    pub fn final_height(&self) -> f64 {
        num(&self.0["final_height"])
    }

    /// The greatest H∞ of a deposit at rest, m.
    pub fn static_bound_final_height(&self) -> f64 {
        num(&self.0["static_bound_final_height"])
    }

    /// H∞/H0.
    pub fn final_height_over_initial(&self) -> f64 {
        num(&self.0["final_height_over_initial"])
    }

    /// The deposit's free-surface slope, degrees.
    pub fn deposit_slope_deg(&self) -> f64 {
        num(&self.0["deposit_slope_deg"])
    }

    /// The failure plane fitted on the first step, degrees.
    pub fn failure_angle_deg(&self) -> f64 {
        num(&self.0["failure_angle_deg"])
    }
}

/// A run's `history.csv`, one row per step.
pub struct History(HistoryTable);

impl History {
    /// `dir/history.csv`.
    pub fn read(dir: &Path) -> Result<Self, pfem::Error> {
        let path = dir.join("history.csv");
        HistoryTable::read(&path)
            .map(History)
            .ok_or_else(|| pfem::Error::Io {
                path: path.clone(),
                source: std::io::Error::other("unreadable history.csv"),
            })
    }

    fn column(&self, name: &str) -> Option<impl Iterator<Item = f64> + '_> {
        let k = self.0.column(name)?;
        Some(self.0.rows.iter().map(move |r| r[k]))
    }

    /// Solves of the pressure iteration over the run; NaN without the column.
    pub fn pressure_solves(&self) -> f64 {
        self.column("pressure_iterations")
            .map_or(f64::NAN, |c| c.sum())
    }

    /// Steps whose pressure iteration ended with the lagged pressure still
    /// moving by more than `tolerance`; 0 without the column.
    pub fn unconverged_steps(&self, tolerance: f64) -> usize {
        self.column("pressure_change")
            .map_or(0, |c| c.filter(|&x| x > tolerance).count())
    }

    /// Kinetic energy at the end of each step.
    pub fn kinetic_energy(&self) -> Vec<f64> {
        self.column("kinetic_energy")
            .expect("history.csv has kinetic_energy")
            .collect()
    }
}

/// A run's `timings.json`.
pub struct Timings(Value);

impl Timings {
    /// `dir/timings.json`.
    pub fn read(dir: &Path) -> Result<Self, pfem::Error> {
        read_json(&dir.join("timings.json")).map(Timings)
    }

    /// Wall seconds of the whole run.
    pub fn wall_seconds(&self) -> f64 {
        num(&self.0["wall_seconds"])
    }

    /// Seconds in the solver on rank 0.
    pub fn seconds_solve(&self) -> f64 {
        num(&self.0["seconds_solve"])
    }

    /// Mesh + assembly seconds of the slowest rank.
    pub fn slowest_mesh_assembly(&self) -> f64 {
        let secs = |p: &Value, key: &str| p[key].as_f64().unwrap_or(0.0);
        self.0["per_rank"]
            .as_array()
            .map_or(&[][..], Vec::as_slice)
            .iter()
            .map(|p| secs(p, "seconds_mesh") + secs(p, "seconds_assemble"))
            .fold(0.0, f64::max)
    }
}

/// Reads a JSON file; a file that does not parse is a bug in the writer.
fn read_json(path: &Path) -> Result<Value, pfem::Error> {
    let bytes = std::fs::read(path).map_err(|source| pfem::Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    Ok(serde_json::from_slice(&bytes).unwrap_or_else(|e| panic!("{name} parses: {e}")))
}

/// A number, NaN where it is missing or null.
fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// A count, 0 where it is missing.
fn count(v: &Value) -> usize {
    v.as_u64().map_or(0, |n| n as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_accessors_read_the_driver_keys() {
        let s = Summary::from(serde_json::json!({
            "particles": 376, "elements": 669, "unknowns": 4847, "steps": 12,
            "time": 0.048, "stopped_at_rest": true,
            "bearing_capacity_factor": 5.3, "area_initial": 2.0, "area_final": 2.1,
            "granular_column": {"normalised_runout": 0.7, "failure_angle_deg": null},
        }));
        assert_eq!(
            (s.particles(), s.elements(), s.unknowns(), s.steps()),
            (376, 669, 4847, 12)
        );
        assert_eq!((s.time(), s.stopped_at_rest()), (0.048, true));
        assert_eq!(s.bearing_capacity_factor(), 5.3);
        assert!((s.area_change() - 0.05).abs() < 1e-12);
        assert_eq!(s.column().normalised_runout(), 0.7);
        assert!(s.column().failure_angle_deg().is_nan());
        assert!(s.column().deposit_slope_deg().is_nan());
    }

    #[test]
    fn a_summary_without_a_column_reads_nan() {
        let s = Summary::from(serde_json::json!({"particles": 3}));
        assert!(s.column().normalised_runout().is_nan());
        assert!(!s.stopped_at_rest());
    }

    #[test]
    fn history_sums_counts_and_lists_its_columns() {
        let dir = std::env::temp_dir().join(format!("pfem-bench-records-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("history.csv"),
            "step,pressure_iterations,pressure_change,kinetic_energy\n1,2,0.5,1e-3\n2,6,0.001,2e-3\n",
        )
        .unwrap();
        let h = History::read(&dir).unwrap();
        assert_eq!(h.pressure_solves(), 8.0);
        assert_eq!(h.unconverged_steps(0.01), 1);
        assert_eq!(h.kinetic_energy(), vec![1e-3, 2e-3]);
        std::fs::write(dir.join("history.csv"), "step\n1\n").unwrap();
        let h = History::read(&dir).unwrap();
        assert!(h.pressure_solves().is_nan());
        assert_eq!(h.unconverged_steps(0.01), 0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn timings_take_the_slowest_rank() {
        let t = Timings(serde_json::json!({
            "wall_seconds": 3.0, "seconds_solve": 1.0,
            "per_rank": [
                {"seconds_mesh": 0.5, "seconds_assemble": 0.25},
                {"seconds_mesh": 1.0, "seconds_assemble": 0.5},
            ],
        }));
        assert_eq!(
            (
                t.wall_seconds(),
                t.seconds_solve(),
                t.slowest_mesh_assembly()
            ),
            (3.0, 1.0, 1.5)
        );
    }
}
