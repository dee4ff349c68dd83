//! `pfem-bench column`.

use crate::common::{create_dir, quiet, run_timed, runs_dir, write_table};
use crate::records::History;
use crate::table::Markdown;
use pfem::config::Scene;
use pfem::output::{line_chart, Curve};
use std::path::{Path, PathBuf};

/// Granular column collapse: runout error against wall time.
///
/// The column of `configs/column_collapse.toml`: error of the normalised
/// runout against Lube et al.'s 1.2·a, against wall time, for three particle
/// spacings and three time steps (0.004, 0.002, 0.001 s), each run to rest,
/// with the area change and the pressure iteration's solves and unconverged
/// steps. Writes OUT/column.md and OUT/column.png.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_: &Args, out: &Path) -> Result<(), pfem::Error> {
    let path = PathBuf::from("configs/column_collapse.toml");
    let base = Scene::load(&path)?;
    create_dir(out)?;
    // The scene's cap on time; each run ends at rest (`time.stop_at_rest`).
    let duration = base.time.dt * base.time.steps as f64;
    let mut table = Markdown::new(&[
        "spacing",
        "dt",
        "particles",
        "steps",
        "end time s",
        "at rest",
        "runout (L−L0)/L0",
        "Lube 1.2a",
        "error %",
        "static least",
        "H∞/H0",
        "deposit slope °",
        "failure angle °",
        "area change %",
        "solves",
        "unconverged steps",
        "wall s",
    ]);
    let mut series = Vec::new();
    for dt in [0.004, 0.002, 0.001] {
        let mut s2 = Curve {
            name: format!("dt = {dt} s"),
            points: vec![],
        };
        for h in [0.02, 0.015, 0.01] {
            let mut s = quiet(&base, h);
            s.time.dt = dt;
            s.time.steps = (duration / dt).round() as usize;
            let (sum, wall) = run_timed(out, &s, &path)?;
            let g = sum.column();
            let r = g.normalised_runout();
            let lube = g.lube_normalised_runout();
            let err = (r - lube) / lube;
            // Solves of the pressure iteration, and steps that ended on its cap.
            let hist = History::read(&runs_dir(out))?;
            let solves = hist.pressure_solves();
            let unconverged = hist.unconverged_steps(pfem::step::PRESSURE_TOLERANCE);
            table.row(&[
                format!("{h}"),
                format!("{dt}"),
                format!("{}", sum.particles()),
                format!("{}", sum.steps()),
                format!("{:.3}", sum.time()),
                format!("{}", sum.stopped_at_rest()),
                format!("{r:.3}"),
                format!("{lube:.3}"),
                format!("{:+.1}", 100.0 * err),
                format!("{:.3}", g.static_bound_normalised_runout()),
                format!("{:.3}", g.final_height_over_initial()),
                format!("{:.1}", g.deposit_slope_deg()),
                format!("{:.1}", g.failure_angle_deg()),
                format!("{:+.2}", 100.0 * sum.area_change()),
                format!("{solves}"),
                format!("{unconverged}"),
                format!("{wall:.1}"),
            ]);
            s2.points.push((wall, 100.0 * err.abs().max(1e-3)));
            eprint!(".");
        }
        series.push(s2);
    }
    eprintln!();
    let table = table.to_string();
    println!("{table}");
    let md = write_table(out, "column", &table)?;
    let png = out.join("column.png");
    line_chart(
        &png,
        "Granular column (a = 0.5): runout error against wall time",
        "wall time per run [s]",
        "|runout − Lube 1.2a| / (1.2a) [%]",
        &series,
        true,
        true,
    )?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}
