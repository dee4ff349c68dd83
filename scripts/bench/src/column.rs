//! `pfem-bench column`.

use crate::common::{create_dir, quiet, run_timed, runs_dir, write_table};
use crate::records::History;
use crate::table::Markdown;
use pfem::output::{line_chart, Curve};
use pfem::scene::Scene;
use std::path::{Path, PathBuf};

/// Granular column collapse: runout error against wall time.
///
/// The column of `configs/column_collapse.toml`: error of the normalised
/// runout against Lube et al.'s 1.2·a, against wall time, for three particle
/// spacings and three time steps (0.004, 0.002, 0.001 s), each run to rest,
/// with the area change and the pressure iteration's solves and unconverged
/// steps. Then the convergence of the runout, the 95 % area front, H∞/H0
/// and the deposit's slope: the change between the two finest spacings (at
/// the finest Δt) and between the two finest Δt (at the finest spacing),
/// and the finest run's value with an error bar, the larger of the two
/// changes — given only where the three runs that make it came to rest.
/// Writes OUT/column.md and OUT/column.png.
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
    let (dts, hs) = ([0.004, 0.002, 0.001], [0.02, 0.015, 0.01]);
    // (h index, Δt index) → (at rest, [runout, front 95, H∞/H0, slope]).
    let mut grid = std::collections::BTreeMap::new();
    let mut static_least = f64::NAN;
    for (j, &dt) in dts.iter().enumerate() {
        let mut s2 = Curve {
            name: format!("dt = {dt} s"),
            points: vec![],
        };
        for (i, &h) in hs.iter().enumerate() {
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
            static_least = g.static_bound_normalised_runout();
            grid.insert(
                (i, j),
                (
                    sum.stopped_at_rest(),
                    [
                        r,
                        g.normalised_front_95(),
                        g.final_height_over_initial(),
                        g.deposit_slope_deg(),
                    ],
                ),
            );
            eprint!(".");
        }
        series.push(s2);
    }
    eprintln!();
    let (fi, fj) = (hs.len() - 1, dts.len() - 1);
    let finest = &grid[&(fi, fj)];
    let coarser_h = &grid[&(fi - 1, fj)];
    let coarser_dt = &grid[&(fi, fj - 1)];
    let all_at_rest = finest.0 && coarser_h.0 && coarser_dt.0;
    let mut conv = Markdown::new(&[
        "quantity",
        &format!("h = {}, Δt = {}", hs[fi], dts[fj]),
        &format!("change from h = {}", hs[fi - 1]),
        &format!("change from Δt = {}", dts[fj - 1]),
        "value ± error bar",
    ]);
    let names = ["(L∞ − L0)/L0", "95 % front", "H∞/H0", "deposit slope °"];
    for (k, name) in names.iter().enumerate() {
        let v = finest.1[k];
        let dh = v - coarser_h.1[k];
        let ddt = v - coarser_dt.1[k];
        let bar = dh.abs().max(ddt.abs());
        conv.row(&[
            name.to_string(),
            format!("{v:.3}"),
            format!("{:+.1} %", 100.0 * dh / v),
            format!("{:+.1} %", 100.0 * ddt / v),
            if all_at_rest {
                format!("{v:.3} ± {bar:.3}")
            } else {
                "– (a run did not come to rest)".to_string()
            },
        ]);
    }
    let table = format!(
        "{table}\nConvergence at the finest run (at rest: {}, {}, {} for it, the coarser h, the coarser Δt); the static least runout of a deposit at rest is {:.3}:\n\n{conv}",
        finest.0,
        coarser_h.0,
        coarser_dt.0,
        static_least,
    );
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
