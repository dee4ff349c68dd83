//! `pfem-bench atlas`.

mod charts;
mod runs;
mod sweeps;

use crate::common::{create_dir, write_file, write_table};
use crate::records::Summary;
use crate::table::Markdown;
use pfem::scene::Scene;
use runs::run_case;
use std::path::{Path, PathBuf};
use sweeps::cases;

/// Where the method fails: a stability atlas.
///
/// Sweeps, each a small grid of runs of small scenes, and for every run
/// whether it finished or failed (and with which error), its Δt retries,
/// area drift, worst energy residual, its answer against a reference, and
/// its wall time:
///
/// * `dt` — the time step from the accuracy-limited value to 100× it at a
///   fixed end time: column a = 0.5 to rest (runout; also with mesh
///   memory, `alpha_keep = 2`), a footing pushed
///   0.3·B (force at the end), a cylinder dropped on clay (embedment at
///   rest); the reference is the smallest Δt's answer;
/// * `alpha` — the alpha-shape parameter from 1.05 to 2.5 (footing N_c,
///   column runout);
/// * `disorder` — lattice jitter 0 … 0.3·h (footing, column);
/// * `random` — random clouds of the lattice's density (Poisson-disk fill,
///   five seeds) against the lattice, on a uniform footing and the column;
/// * `element` — T3 against T6 on Tresca, Mohr–Coulomb ψ = φ and ψ = 0;
/// * `material` — the column with ψ = 0, with ψ = φ falling to 0 over a
///   plastic shear strain of 0.2 (critical state), and with ψ = φ;
/// * `interface` — a footing smooth, rough and Coulomb μ = 0.1 … 1 (on
///   weightless soil all give the same N_c);
/// * `deformation` — tall columns, a = 2 and 4 (6 with `--full`); a smooth
///   footing pushed to 1·B and 2·B; a rough pipe pushed to 6·D into soil
///   with weight;
/// * `blade` — a smooth blade 1, 2 and 4 spacings wide cutting a layer in
///   two (F/(c·B) at the end, and the area it keeps), without and with the
///   boundary-flux rows;
/// * `slope` — a vertical cut of height H at γH/c = 3.5 … 4.5, across its
///   critical height (the classical upper bound is 3.83).
///
/// Prints the table; writes OUT/atlas.md, OUT/atlas.csv and per sweep
/// OUT/atlas_SWEEP.png (answer against the swept value, one curve per
/// scene) and OUT/atlas_SWEEP_drift.png (area drift).
#[derive(clap::Args)]
pub struct Args {
    /// Sweeps to run (comma-separated; default all): dt, alpha, disorder,
    /// random, element, material, interface, deformation, blade, slope.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Add the largest cases (a = 6 column).
    #[arg(long)]
    full: bool,
}

/// What a run's answer is read from.
#[derive(Clone, Copy)]
enum Answer {
    /// The footing's bearing-capacity factor (first step).
    BearingFactor,
    /// The column's (L∞ − L0)/L0.
    Runout,
    /// F/(c·B) of the penetrating body at the last step.
    FinalFactor,
    /// How deep the penetrating body ends.
    FinalDepth,
}

impl Answer {
    fn name(self) -> &'static str {
        match self {
            Answer::BearingFactor => "N_c",
            Answer::Runout => "(L∞−L0)/L0",
            Answer::FinalFactor => "F/(c·B) at the end",
            Answer::FinalDepth => "final depth",
        }
    }

    fn read(self, s: &Summary) -> f64 {
        match self {
            Answer::BearingFactor => s.bearing_capacity_factor(),
            Answer::Runout => s.column().normalised_runout(),
            Answer::FinalFactor => s.final_factor(),
            Answer::FinalDepth => s.final_depth(),
        }
    }
}

/// Where a case's reference value comes from.
#[derive(Clone, Copy)]
enum Reference {
    /// A published or exact value.
    Value(f64),
    /// Lube et al.'s runout for the column's aspect ratio (from the run).
    Lube,
    /// The answer of the sweep's first case of the same scene.
    First,
    /// None (no exact value).
    None,
}

struct Case {
    sweep: &'static str,
    scene_label: String,
    /// The swept value, as printed and as plotted.
    value: String,
    x: f64,
    scene: Scene,
    path: PathBuf,
    answer: Answer,
    reference: Reference,
}

/// One run's outcome.
struct Outcome {
    error: Option<String>,
    steps: usize,
    retries: u64,
    at_rest: bool,
    area_drift: f64,
    energy_residual: f64,
    answer: f64,
    reference: f64,
    wall: f64,
}

pub fn run(args: &Args, out: &Path) -> Result<(), pfem::Error> {
    create_dir(out)?;
    let cases = cases(args.full, &args.only)?;
    let header = [
        "sweep",
        "scene",
        "value",
        "outcome",
        "steps",
        "retries",
        "at rest",
        "area drift %",
        "energy residual",
        "answer",
        "reference",
        "vs reference %",
        "wall s",
    ];
    let mut table = Markdown::new(&header);
    let mut csv = csv::Writer::from_writer(Vec::new());
    csv.write_record(header).expect(IN_MEMORY);
    let mut outcomes: Vec<Outcome> = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        // The first finished run of the same sweep and scene.
        let first = cases[..k]
            .iter()
            .zip(&outcomes)
            .find(|(d, o)| {
                d.sweep == c.sweep && d.scene_label == c.scene_label && o.error.is_none()
            })
            .map(|(_, o)| o.answer);
        let o = run_case(out, c, first);
        let outcome = match &o.error {
            None => "finished".to_string(),
            Some(e) => format!("failed: {}", e.chars().take(160).collect::<String>()),
        };
        let rel = 100.0 * (o.answer - o.reference) / o.reference;
        let row = [
            c.sweep.to_string(),
            c.scene_label.clone(),
            c.value.clone(),
            outcome,
            o.steps.to_string(),
            o.retries.to_string(),
            o.at_rest.to_string(),
            format!("{:+.3}", 100.0 * o.area_drift),
            format!("{:.1e}", o.energy_residual),
            format!("{:.4} ({})", o.answer, c.answer.name()),
            format!("{:.4}", o.reference),
            format!("{rel:+.2}"),
            format!("{:.2}", o.wall),
        ];
        table.row(&row);
        csv.write_record(&row).expect(IN_MEMORY);
        outcomes.push(o);
        eprint!(".");
    }
    eprintln!();
    let failed = outcomes.iter().filter(|o| o.error.is_some()).count();
    let text = format!(
        "{table}\n{} runs, {} finished, {failed} failed.\n",
        outcomes.len(),
        outcomes.len() - failed
    );
    println!("{text}");
    let md = write_table(out, "atlas", &text)?;
    write_file(&out.join("atlas.csv"), csv.into_inner().expect(IN_MEMORY))?;
    charts::write(out, &cases, &outcomes)?;
    println!("wrote {} and the charts beside it", md.display());
    Ok(())
}

/// The CSV is built in memory and written once all runs are done.
const IN_MEMORY: &str = "a CSV record writes to memory";
