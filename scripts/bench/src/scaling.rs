//! `pfem-bench scaling`.

use crate::common::{create_dir, power_law, run_scene, runs_dir, write_file, write_table};
use crate::records::{History, Summary, Timings};
use crate::table::Markdown;
use pfem::output::{line_chart, Curve};
use pfem::scene::Scene;
use pfem::state::State;
use std::path::{Path, PathBuf};

/// Time per step and per phase against particle count.
///
/// Two scenes, each on uniform clouds of about 1,000, 2,000, 4,000 …
/// particles up to --max-particles (the first body's spacing is searched
/// for each count; its refinement zones are dropped): the quasi-static
/// footing for one step, the dynamic scene for --dynamic-steps steps. Each
/// size is one run through the driver with a VTK frame every step, so the
/// output phase is the one production runs pay. Per size one row: the
/// last step's program (unknowns n, rows m, non-zeros of A), then per step
/// (the mean over the steps): solver calls (pressure passes of the
/// accepted attempt), interior-point iterations, Clarabel factorisations,
/// seconds of each phase (mesh = partition + remesh, assemble, solve =
/// Clarabel with its set-up + recovery of the fields, output = the VTK
/// frame), solve seconds per iteration and the step's seconds (the four
/// phases).
///
/// Clarabel has no factorisation counter: it factorises the KKT matrix once
/// per interior-point iteration and once more for the initial point (every
/// cone here is symmetric), so a solve of k iterations is k + 1
/// factorisations. A step's iterations are those of its accepted solve
/// only (history.csv), so where a step made several solves (a pressure
/// iteration, Δt retries) its factorisations and seconds per iteration are
/// not known and print as "–".
///
/// Then t = a·N^b is fitted (least squares on log–log, N the particles
/// filled) over the sizes of at least --fit-from particles asked for, for
/// the step and the solve of each scene.
/// Runs in OUT/runs; writes OUT/scaling.md (table and fits),
/// OUT/scaling.csv and OUT/scaling.png (log–log seconds per step against
/// particles, one curve per phase and scene, the exponents in the legend).
#[derive(clap::Args)]
pub struct Args {
    /// Quasi-static scene, one step per size.
    #[arg(long, default_value = "configs/footing_tresca.toml")]
    static_scene: PathBuf,
    /// Dynamic scene (a Tresca soil: one solve a step).
    #[arg(long, default_value = "configs/dropped_penetrator.toml")]
    dynamic_scene: PathBuf,
    /// Steps of the dynamic scene per size.
    #[arg(long, default_value_t = 2)]
    dynamic_steps: usize,
    /// Largest particle count: the sizes double from 1,000 up to it, and it
    /// is the last size.
    #[arg(long, default_value_t = 32_000)]
    max_particles: usize,
    /// Particle counts instead of the doubling list (comma-separated; those
    /// above --max-particles are left out).
    #[arg(long, value_delimiter = ',')]
    sizes: Vec<usize>,
    /// Fit the exponents over the sizes of at least this many particles.
    #[arg(long, default_value_t = 2_000)]
    fit_from: usize,
}

/// One scene of the benchmark.
struct Case {
    path: PathBuf,
    base: Scene,
    steps: usize,
}

/// One measured size of a scene: figures of the whole run.
struct Measured {
    particles: usize,
    unknowns: usize,
    rows: usize,
    nonzeros: usize,
    steps: usize,
    solves: f64,
    retries: u64,
    iterations: f64,
    /// Seconds per phase over the run.
    seconds: pfem::step::Timings,
}

impl Measured {
    fn per_step(&self, x: f64) -> f64 {
        x / self.steps as f64
    }

    /// Whether every step was a single solve, so that its iterations are
    /// all the solver did.
    fn one_solve_a_step(&self) -> bool {
        self.solves == self.steps as f64 && self.retries == 0
    }

    /// Clarabel's factorisations per step: iterations + 1 a solve.
    fn factorisations(&self) -> Option<f64> {
        self.one_solve_a_step()
            .then(|| self.per_step(self.iterations) + 1.0)
    }

    /// Solve seconds per interior-point iteration.
    fn solve_per_iteration(&self) -> Option<f64> {
        (self.one_solve_a_step() && self.iterations > 0.0)
            .then(|| self.seconds.solve / self.iterations)
    }

    /// Seconds per step: the four phases.
    fn step_seconds(&self) -> f64 {
        self.per_step(self.seconds.as_array().iter().sum())
    }
}

/// A row of the table: a scene, a size and what it gave.
struct Row {
    scene: String,
    /// The particle count asked for.
    target: usize,
    spacing: f64,
    result: Result<Measured, String>,
}

const PHASES: [&str; 4] = ["mesh", "assemble", "solve", "output"];

pub fn run(args: &Args, out: &Path) -> Result<(), pfem::Error> {
    let cases = [
        (&args.static_scene, 1),
        (&args.dynamic_scene, args.dynamic_steps.max(1)),
    ]
    .into_iter()
    .map(|(path, steps)| {
        Ok(Case {
            path: path.clone(),
            base: Scene::load(path)?,
            steps,
        })
    })
    .collect::<Result<Vec<_>, pfem::Error>>()?;
    let sizes = targets(&args.sizes, args.max_particles);
    create_dir(out)?;
    let mut table = Markdown::new(&[
        "scene",
        "h",
        "particles",
        "unknowns n",
        "rows m",
        "nnz(A)",
        "steps",
        "solves / step",
        "retries",
        "IPM its / step",
        "factorisations / step",
        "mesh s",
        "assemble s",
        "solve s",
        "output s",
        "solve s / IPM it",
        "step s",
    ]);
    // Rows print as they come: a large size takes minutes.
    print!("{table}");
    let mut rows = Vec::new();
    for case in &cases {
        for &target in &sizes {
            let (spacing, _) = spacing_for(&case.base, target);
            let scene = sized(&case.base, spacing, case.steps);
            let (result, _) = run_scene(out, &scene, &case.path);
            let result = match result {
                Ok(sum) => measure(out, &sum).map_err(|e| e.to_string()),
                Err(e) => Err(e.to_string()),
            };
            if let Err(e) = &result {
                eprintln!("{} at {target} particles: {e}", scene.name);
            }
            let row = Row {
                scene: scene.name.clone(),
                target,
                spacing,
                result,
            };
            println!("{}", table.row(&cells(&row)));
            rows.push(row);
        }
    }
    let fits = fit_lines(&rows, args.fit_from);
    println!();
    for line in &fits {
        println!("{line}");
    }
    let md = write_table(out, "scaling", &format!("{table}\n{}\n", fits.join("\n")))?;
    let csv_path = out.join("scaling.csv");
    write_file(&csv_path, csv(&rows))?;
    let png = out.join("scaling.png");
    line_chart(
        &png,
        &format!(
            "Seconds per step against particles (b: t ∝ N^b over N ≥ {})",
            args.fit_from
        ),
        "particles",
        "seconds per step",
        &curves(&rows, args.fit_from),
        true,
        true,
    )?;
    println!(
        "wrote {}, {} and {}",
        md.display(),
        csv_path.display(),
        png.display()
    );
    Ok(())
}

/// The particle counts to run: `sizes` up to `max`, or 1,000 doubling up
/// to `max` and `max` itself; ascending, without repeats.
fn targets(sizes: &[usize], max: usize) -> Vec<usize> {
    let mut t: Vec<usize> = if sizes.is_empty() {
        let doubling = std::iter::successors(Some(1000usize), |n| n.checked_mul(2));
        doubling
            .take_while(|&n| n < max)
            .chain([max.max(1)])
            .collect()
    } else {
        sizes
            .iter()
            .copied()
            .filter(|&n| n > 0 && n <= max)
            .collect()
    };
    t.sort_unstable();
    t.dedup();
    t
}

/// The spacing of `base`'s first body, as a uniform cloud, that fills the
/// scene with about `target` particles, and the count it gives: N ∝ h⁻²,
/// corrected on the counts of trial fills (within 1 %, or the closest of
/// eight).
fn spacing_for(base: &Scene, target: usize) -> (f64, usize) {
    let mut s = base.clone();
    s.bodies[0].refine.clear();
    let mut h = s.bodies[0].spacing;
    let mut best = (h, usize::MAX);
    for _ in 0..8 {
        s.bodies[0].spacing = h;
        let n = State::new(&s).particles.len().max(1);
        if n.abs_diff(target) < best.1.abs_diff(target) {
            best = (h, n);
        }
        if n.abs_diff(target) * 100 <= target {
            break;
        }
        h *= (n as f64 / target as f64).sqrt();
    }
    best
}

/// `base` on a uniform cloud of spacing `spacing`, run for `steps` steps
/// (no stop at rest) with a VTK frame every step and no checkpoints.
fn sized(base: &Scene, spacing: f64, steps: usize) -> Scene {
    let mut s = base.clone();
    s.bodies[0].spacing = spacing;
    s.bodies[0].refine.clear();
    s.time.steps = steps;
    s.time.stop_at_rest = None;
    s.output.vtk = true;
    s.output.every = 1;
    s.output.checkpoint_every = 0;
    s
}

/// The figures of the run just made in [`runs_dir`].
fn measure(out: &Path, sum: &Summary) -> Result<Measured, pfem::Error> {
    let dir = runs_dir(out);
    let hist = History::read(&dir)?;
    let times = Timings::read(&dir)?;
    Ok(Measured {
        particles: sum.particles(),
        unknowns: sum.unknowns(),
        rows: sum.rows(),
        nonzeros: sum.nonzeros(),
        steps: hist.steps().max(1),
        solves: hist.pressure_solves(),
        retries: hist.retries(),
        iterations: hist.ipm_iterations(),
        seconds: times.phases(),
    })
}

/// An optional figure, or "–".
fn or_dash(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "–".into(), |x| format!("{x:.digits$}"))
}

fn cells(row: &Row) -> Vec<String> {
    let head = [row.scene.clone(), format!("{:.5}", row.spacing)];
    let rest: Vec<String> = match &row.result {
        Ok(m) => {
            let phase = m
                .seconds
                .as_array()
                .map(|t| format!("{:.3}", m.per_step(t)));
            [
                m.particles.to_string(),
                m.unknowns.to_string(),
                m.rows.to_string(),
                m.nonzeros.to_string(),
                m.steps.to_string(),
                format!("{}", m.per_step(m.solves)),
                m.retries.to_string(),
                format!("{}", m.per_step(m.iterations)),
                or_dash(m.factorisations(), 0),
            ]
            .into_iter()
            .chain(phase)
            .chain([
                or_dash(m.solve_per_iteration(), 4),
                format!("{:.3}", m.step_seconds()),
            ])
            .collect()
        }
        Err(_) => {
            let mut dashes = vec!["–".to_string(); 15];
            dashes[14] = "failed".into();
            dashes
        }
    };
    head.into_iter().chain(rest).collect()
}

/// The table as CSV: plain numbers, seconds per step, an empty cell for a
/// figure not known, and the run's status.
fn csv(rows: &[Row]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "scene",
        "spacing",
        "particles",
        "unknowns",
        "rows",
        "nonzeros",
        "steps",
        "solves_per_step",
        "retries",
        "ipm_iterations_per_step",
        "factorisations_per_step",
        "mesh_s",
        "assemble_s",
        "solve_s",
        "output_s",
        "solve_s_per_ipm_iteration",
        "step_s",
        "status",
    ])
    .expect(IN_MEMORY);
    let opt = |x: Option<f64>| x.map_or_else(String::new, |x| x.to_string());
    for row in rows {
        let mut record = vec![row.scene.clone(), row.spacing.to_string()];
        match &row.result {
            Ok(m) => {
                record.extend([
                    m.particles.to_string(),
                    m.unknowns.to_string(),
                    m.rows.to_string(),
                    m.nonzeros.to_string(),
                    m.steps.to_string(),
                    m.per_step(m.solves).to_string(),
                    m.retries.to_string(),
                    m.per_step(m.iterations).to_string(),
                    opt(m.factorisations()),
                ]);
                record.extend(m.seconds.as_array().map(|t| m.per_step(t).to_string()));
                record.extend([
                    opt(m.solve_per_iteration()),
                    m.step_seconds().to_string(),
                    "solved".into(),
                ]);
            }
            Err(e) => {
                record.extend(vec![String::new(); 15]);
                // One line, no commas: the status column.
                record.push(e.replace(['\n', ','], " "));
            }
        }
        w.write_record(&record).expect(IN_MEMORY);
    }
    w.into_inner().expect(IN_MEMORY)
}

/// The scenes in order of first appearance.
fn scenes(rows: &[Row]) -> Vec<&str> {
    let mut names: Vec<&str> = Vec::new();
    for r in rows {
        if !names.contains(&r.scene.as_str()) {
            names.push(&r.scene);
        }
    }
    names
}

/// `(particles, seconds per step)` of a scene's solved sizes asked for
/// with at least `from` particles, the seconds read by `f`.
fn points(rows: &[Row], scene: &str, from: usize, f: impl Fn(&Measured) -> f64) -> Vec<(f64, f64)> {
    rows.iter()
        .filter(|r| r.scene == scene && r.target >= from)
        .filter_map(|r| r.result.as_ref().ok())
        .map(|m| (m.particles as f64, f(m)))
        .collect()
}

/// The fitted exponent b of `t = a·N^b`.
fn exponent(points: &[(f64, f64)]) -> Option<f64> {
    power_law(points).map(|(_, b)| b)
}

fn step_points(rows: &[Row], scene: &str, from: usize) -> Vec<(f64, f64)> {
    points(rows, scene, from, Measured::step_seconds)
}

fn solve_points(rows: &[Row], scene: &str, from: usize) -> Vec<(f64, f64)> {
    points(rows, scene, from, |m| m.per_step(m.seconds.solve))
}

/// One line per scene: the exponents of its step and solve seconds.
fn fit_lines(rows: &[Row], from: usize) -> Vec<String> {
    scenes(rows)
        .into_iter()
        .map(|scene| {
            let sizes = step_points(rows, scene, from).len();
            match (
                exponent(&step_points(rows, scene, from)),
                exponent(&solve_points(rows, scene, from)),
            ) {
                (Some(step), Some(solve)) => format!(
                    "{scene}: t = a·N^b over N ≥ {from} ({sizes} sizes): \
                     step b = {step:.3}, solve b = {solve:.3}"
                ),
                _ => format!("{scene}: fewer than two solved sizes with N ≥ {from}, no fit"),
            }
        })
        .collect()
}

/// One curve per scene and phase, and one for the whole step; the step's
/// and the solve's fitted exponents in their names. Seconds ≤ 0 (a phase
/// too short for the clock) are left out, the axes being logarithmic.
fn curves(rows: &[Row], from: usize) -> Vec<Curve> {
    let mut curves = Vec::new();
    for scene in scenes(rows) {
        let named = |name: &str, points: Vec<(f64, f64)>, fit: Option<Vec<(f64, f64)>>| {
            let b = fit.and_then(|fit| exponent(&fit));
            Curve {
                name: match b {
                    Some(b) => format!("{scene} {name} (b = {b:.2})"),
                    None => format!("{scene} {name}"),
                },
                points: points.into_iter().filter(|&(_, t)| t > 0.0).collect(),
            }
        };
        for (k, phase) in PHASES.iter().enumerate() {
            let pts = points(rows, scene, 0, |m| m.per_step(m.seconds.as_array()[k]));
            let fit = (*phase == "solve").then(|| solve_points(rows, scene, from));
            curves.push(named(phase, pts, fit));
        }
        let fit = step_points(rows, scene, from);
        curves.push(named("step", step_points(rows, scene, 0), Some(fit)));
    }
    curves
}

/// The CSV is built in memory and written once all runs are done.
const IN_MEMORY: &str = "a CSV record writes to memory";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_double_from_a_thousand_to_the_largest() {
        assert_eq!(
            targets(&[], 32_000),
            [1000, 2000, 4000, 8000, 16_000, 32_000]
        );
        assert_eq!(targets(&[], 5000), [1000, 2000, 4000, 5000]);
        assert_eq!(targets(&[], 500), [500]);
        assert_eq!(targets(&[4000, 1000, 1000, 90_000], 32_000), [1000, 4000]);
    }

    #[test]
    fn the_spacing_search_hits_the_count() {
        let base = Scene::load(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/footing_tresca.toml"),
        )
        .expect("scene loads");
        let (h, n) = spacing_for(&base, 2000);
        assert!(n.abs_diff(2000) <= 40, "{n} particles at h = {h}");
    }
}
