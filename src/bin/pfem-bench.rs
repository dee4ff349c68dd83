//! `pfem-bench`: scene benchmarks through the driver, printing a table and
//! writing a CSV and a chart.
//!
//! `pfem-bench footing [--out DIR]`: error of the Tresca footing's N_c
//! against 2 + π versus wall time, for T3 and T6 elements on uniform and
//! graded clouds at several resolutions.
//!
//! `pfem-bench column [--out DIR]`: the granular column collapse
//! (`configs/column_collapse.toml`): error of the normalised runout against
//! Lube et al.'s 1.2·a, against wall time, for three particle spacings and
//! three time steps (0.004, 0.002, 0.001 s), each run to rest, with the
//! area change and the pressure iteration's solves and unconverged steps.
//!
//! `pfem-bench failure-plane [--out DIR]`: the column's early failure plane
//! (first step) against particle spacing, for ψ = 0 and ψ = φ, against
//! Roscoe's 45° + ψ/2 and Rankine's 45° + φ/2.
//!
//! `pfem-bench aspect [--out DIR] [--full]`: the column's runout and final
//! height against its aspect ratio a = H0/L0, against Lube et al.'s
//! scaling laws: (L∞ − L0)/L0 = λ·a below a = 1.8 and λ'·a^(2/3) above 2.8
//! (exponents robust, prefactors material-dependent: 1.2 and 1.9 for Lube's
//! materials, up to about 1.8 for the first in other experiments), H∞/L0 = a
//! below 1.15 and a^0.4 beyond. Every column has the same L0/h, so the
//! resolution is the same in L0 units; each is run to rest. Fits the
//! prefactors and the exponents. a = 0.5 … 4 at L0/h = 10; with --full,
//! a = 0.25 … 1.5 at L0/h = 20.
//!
//! `pfem-bench repose [--out DIR] [--full]`: the repose angle of the
//! column's material: a heap (`configs/heap_repose.toml`) with its faces
//! at β = 15° … 24° on a rough floor, released from rest for 0.08 s; its
//! kinetic energy over M·g·H says whether it stands (round-off), creeps or
//! slides, against φ and Davis's φ* = atan(sin φ). h = 0.02 and 0.01; with
//! --full also 0.005 and 0.0025 (β = 16° … 21°).
//!
//! `pfem-bench solvers [--out DIR]`: Clarabel's QDLDL against faer's sparse
//! LDLᵀ on the same footing programs (uniform clouds), solve time against
//! problem size.
//!
//! `pfem-bench ranks [--max-ranks R] [--pfem BIN]`: MPI scaling of the
//! column collapse on a finer cloud (h = 0.005, 10 steps): wall time, mesh +
//! assembly (slowest rank) and the gathered solve on rank 0 for 1 … R ranks
//! (`mpirun -n r BIN`, one rayon thread per rank). BIN must be built with
//! `cargo build --release --features mpi`.

// Errors are the cold path (see the library crate).
#![allow(clippy::result_large_err)]

use clap::Parser;
use pfem::config::{ElementKind, Refinement, Scene};
use pfem::driver::{run, RunOptions};
use pfem::output::{line_chart, Series2};
use pfem::report::{lube_height, repose_friction, static_deposit_bounds};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(
    name = "pfem-bench",
    about = "pfem scene benchmarks: accuracy against wall time"
)]
struct Cli {
    /// Benchmark: `footing`.
    which: String,
    /// Output directory for the CSV and the chart.
    #[arg(long, default_value = "out/bench")]
    out: PathBuf,
    /// Base scene.
    #[arg(long, default_value = "configs/footing_tresca.toml")]
    scene: PathBuf,
    /// Include the largest resolutions (slow).
    #[arg(long)]
    full: bool,
    /// `ranks`: most MPI ranks (default: the number of cores).
    #[arg(long)]
    max_ranks: Option<usize>,
    /// `ranks`: the pfem binary, built with the `mpi` feature.
    #[arg(long, default_value = "target/release/pfem")]
    pfem: PathBuf,
}

struct Case {
    element: ElementKind,
    graded: bool,
    spacing: f64,
    fine: f64,
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.which.as_str() {
        "footing" => footing(&cli),
        "solvers" => solvers(&cli),
        "column" => column(&cli),
        "failure-plane" => failure_plane(&cli),
        "ranks" => ranks(&cli),
        "aspect" => aspect(&cli),
        "repose" => repose(&cli),
        other => {
            eprintln!(
                "error: unknown benchmark '{other}'; available: footing, solvers, column, failure-plane, aspect, repose, ranks"
            );
            return std::process::ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(e.exit_code() as u8)
        }
    }
}

fn footing(cli: &Cli) -> Result<(), pfem::Error> {
    let base = Scene::load(&cli.scene)?;
    let exact = 2.0 + std::f64::consts::PI;
    let mut cases = Vec::new();
    for element in [ElementKind::T3, ElementKind::T6] {
        let uniform: &[f64] = if cli.full {
            &[0.2, 0.1, 0.05, 0.035]
        } else {
            &[0.2, 0.1, 0.05]
        };
        for &h in uniform {
            cases.push(Case {
                element,
                graded: false,
                spacing: h,
                fine: h,
            });
        }
        let graded: &[(f64, f64)] = if cli.full {
            &[(0.5, 0.08), (0.25, 0.04), (0.25, 0.02), (0.25, 0.01)]
        } else {
            &[(0.5, 0.08), (0.25, 0.04), (0.25, 0.02)]
        };
        for &(h, f) in graded {
            cases.push(Case {
                element,
                graded: true,
                spacing: h,
                fine: f,
            });
        }
    }
    std::fs::create_dir_all(&cli.out).map_err(|e| pfem::Error::Io {
        path: cli.out.clone(),
        source: e,
    })?;
    let mut table = String::from(
        "| element | cloud | h | h_fine | particles | elements | unknowns | N_c | error % | wall s |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut csv =
        String::from("element,cloud,h,h_fine,particles,elements,unknowns,nc,error,wall_s,status\n");
    let mut series: Vec<Series2> = Vec::new();
    for c in &cases {
        let mut s = base.clone();
        s.mesh.element = c.element;
        s.output.vtk = false;
        s.bodies[0].spacing = c.spacing;
        if c.graded {
            for z in &mut s.bodies[0].refine {
                z.spacing = c.fine;
            }
        } else {
            s.bodies[0].refine = Vec::<Refinement>::new();
        }
        let dir = cli.out.join("runs");
        let opts = RunOptions {
            out: dir,
            parts: 1,
            progress: false,
            resume: false,
        };
        let t = std::time::Instant::now();
        let result = run(&s, Path::new(&cli.scene), &opts, &pfem::parallel::Serial);
        let wall = t.elapsed().as_secs_f64();
        let el = format!("{:?}", c.element);
        let cloud = if c.graded { "graded" } else { "uniform" };
        match result {
            Ok(sum) => {
                let sum = summary_json(sum);
                let nc = num(&sum["bearing_capacity_factor"]);
                let err = (nc - exact) / exact;
                let _ = writeln!(
                    table,
                    "| {el} | {cloud} | {} | {} | {} | {} | {} | {nc:.4} | {:+.2} | {wall:.2} |",
                    c.spacing,
                    c.fine,
                    sum["particles"],
                    sum["elements"],
                    sum["unknowns"],
                    100.0 * err
                );
                let _ = writeln!(
                    csv,
                    "{el},{cloud},{},{},{},{},{},{nc},{err},{wall},solved",
                    c.spacing, c.fine, sum["particles"], sum["elements"], sum["unknowns"]
                );
                let name = format!("{el} {cloud}");
                match series.iter_mut().find(|s| s.name == name) {
                    Some(s) => s.points.push((wall, 100.0 * err.abs())),
                    None => series.push(Series2 {
                        name,
                        points: vec![(wall, 100.0 * err.abs())],
                    }),
                }
            }
            Err(e) => {
                let msg = e.to_string().replace(['\n', ','], " ");
                let _ = writeln!(
                    table,
                    "| {el} | {cloud} | {} | {} | – | – | – | locked | – | {wall:.2} |",
                    c.spacing, c.fine
                );
                let _ = writeln!(
                    csv,
                    "{el},{cloud},{},{},,,,,,{wall},{msg}",
                    c.spacing, c.fine
                );
            }
        }
        eprint!(".");
    }
    eprintln!();
    println!("{table}");
    let csv_path = cli.out.join("footing_tresca.csv");
    std::fs::write(&csv_path, csv).map_err(|e| pfem::Error::Io {
        path: csv_path.clone(),
        source: e,
    })?;
    let png = cli.out.join("footing_tresca.png");
    line_chart(
        &png,
        "Tresca strip footing: |N_c error| against wall time",
        "wall time per run [s]",
        "|N_c − (2+π)| / (2+π) [%]",
        &series,
        true,
        true,
    )?;
    println!("wrote {} and {}", csv_path.display(), png.display());
    Ok(())
}

fn solvers(cli: &Cli) -> Result<(), pfem::Error> {
    use pfem::config::LinearSolver;
    use pfem::state::State;
    use pfem::step::{prepare, Context};
    let base = Scene::load(&cli.scene)?;
    let sizes: &[f64] = if cli.full {
        &[0.2, 0.1, 0.07, 0.05]
    } else {
        &[0.2, 0.1, 0.07]
    };
    std::fs::create_dir_all(&cli.out).map_err(|e| pfem::Error::Io {
        path: cli.out.clone(),
        source: e,
    })?;
    let mut table = String::from(
        "| h | elements | unknowns | rows | solver | iterations | solve s | N_c |\n|---|---|---|---|---|---|---|---|\n",
    );
    let mut series = vec![
        Series2 {
            name: "qdldl".into(),
            points: vec![],
        },
        Series2 {
            name: "faer".into(),
            points: vec![],
        },
    ];
    for &h in sizes {
        let mut s = base.clone();
        s.bodies[0].spacing = h;
        s.bodies[0].refine.clear();
        let state = State::new(&s);
        let ctx = Context::new(&s, 1, &pfem::parallel::Serial);
        let (mesh, prep) = prepare(&ctx, &state, s.time.dt, &state.pressure);
        for (k, ls) in [LinearSolver::Qdldl, LinearSolver::Faer]
            .into_iter()
            .enumerate()
        {
            s.solver.linear_solver = ls;
            let sol =
                pfem::solve::solve(&prep.program, &s.solver).map_err(|e| pfem::Error::Solve {
                    step: 1,
                    time: 0.0,
                    source: e,
                })?;
            let _ = writeln!(
                table,
                "| {h} | {} | {} | {} | {:?} | {} | {:.2} | {:.4} |",
                mesh.elements.len(),
                prep.program.n(),
                prep.program.m(),
                ls,
                sol.iterations,
                sol.seconds,
                sol.objective
            );
            series[k]
                .points
                .push((prep.program.n() as f64, sol.seconds));
            eprint!(".");
        }
    }
    eprintln!();
    println!("{table}");
    let png = cli.out.join("solvers.png");
    line_chart(
        &png,
        "Clarabel linear solvers on the footing program",
        "unknowns",
        "solve time [s]",
        &series,
        true,
        true,
    )?;
    let md = write_table(cli, "solvers", &table)?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}

fn column(cli: &Cli) -> Result<(), pfem::Error> {
    let path = PathBuf::from("configs/column_collapse.toml");
    let base = Scene::load(&path)?;
    std::fs::create_dir_all(&cli.out).map_err(|e| pfem::Error::Io {
        path: cli.out.clone(),
        source: e,
    })?;
    // The scene's cap on time; each run ends at rest (`time.stop_at_rest`).
    let duration = base.time.dt * base.time.steps as f64;
    let mut table = String::from(
        "| spacing | dt | particles | steps | end time s | at rest | runout (L−L0)/L0 | Lube 1.2a | error % | static least | H∞/H0 | deposit slope ° | failure angle ° | area change % | solves | unconverged steps | wall s |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut series = Vec::new();
    for dt in [0.004, 0.002, 0.001] {
        let mut s2 = Series2 {
            name: format!("dt = {dt} s"),
            points: vec![],
        };
        for h in [0.02, 0.015, 0.01] {
            let mut s = quiet(&base, h);
            s.time.dt = dt;
            s.time.steps = (duration / dt).round() as usize;
            let (sum, wall) = run_timed(cli, &s, &path)?;
            let g = &sum["granular_column"];
            let r = num(&g["normalised_runout"]);
            let lube = num(&g["lube_normalised_runout"]);
            let err = (r - lube) / lube;
            let area = area_change(&sum);
            // Solves of the pressure iteration, and steps that ended on its cap.
            let hist = last_history(cli)?;
            let solves: f64 = hist
                .records
                .iter()
                .map(|r| f64::from(r.pressure_iterations))
                .sum();
            let unconverged = hist
                .records
                .iter()
                .filter(|r| r.pressure_change > pfem::step::PRESSURE_TOLERANCE)
                .count();
            let _ = writeln!(
                table,
                "| {h} | {dt} | {} | {} | {:.3} | {} | {r:.3} | {lube:.3} | {:+.1} | {:.3} | {:.3} | {:.1} | {:.1} | {:+.2} | {solves} | {unconverged} | {wall:.1} |",
                sum["particles"],
                sum["steps"],
                num(&sum["time"]),
                sum["stopped_at_rest"],
                100.0 * err,
                num(&g["static_bound_normalised_runout"]),
                num(&g["final_height_over_initial"]),
                num(&g["deposit_slope_deg"]),
                num(&g["failure_angle_deg"]),
                100.0 * area,
            );
            s2.points.push((wall, 100.0 * err.abs().max(1e-3)));
            eprint!(".");
        }
        series.push(s2);
    }
    eprintln!();
    println!("{table}");
    let md = write_table(cli, "column", &table)?;
    let png = cli.out.join("column.png");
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

fn failure_plane(cli: &Cli) -> Result<(), pfem::Error> {
    let path = PathBuf::from("configs/column_collapse.toml");
    let base = Scene::load(&path)?;
    std::fs::create_dir_all(&cli.out).map_err(io_err(&cli.out))?;
    let phi = base.materials[0].friction_angle;
    let spacings = [0.02, 0.015, 0.01, 0.0075, 0.005, 0.0035, 0.0025];
    let mut table = format!(
        "| spacing | particles | ψ = 0: angle ° | ψ = φ = {phi}°: angle ° | wall s (both) |\n|---|---|---|---|---|\n"
    );
    let mut curves = [
        Series2 {
            name: "ψ = 0".into(),
            points: vec![],
        },
        Series2 {
            name: format!("ψ = φ = {phi}°"),
            points: vec![],
        },
    ];
    for h in spacings {
        let mut angles = [f64::NAN; 2];
        let mut particles = serde_json::Value::Null;
        let t = std::time::Instant::now();
        for (k, psi) in [0.0, phi].into_iter().enumerate() {
            let mut s = quiet(&base, h);
            s.time.steps = 1;
            s.materials[0].dilation_angle = Some(psi);
            let (sum, _) = run_timed(cli, &s, &path)?;
            angles[k] = num(&sum["granular_column"]["failure_angle_deg"]);
            particles = sum["particles"].clone();
            curves[k].points.push((h, angles[k]));
            eprint!(".");
        }
        let _ = writeln!(
            table,
            "| {h} | {particles} | {:.1} | {:.1} | {:.1} |",
            angles[0],
            angles[1],
            t.elapsed().as_secs_f64()
        );
    }
    eprintln!();
    let (lo, hi) = (spacings[spacings.len() - 1], spacings[0]);
    let mut series = curves.to_vec();
    series.push(Series2 {
        name: format!("Rankine 45° + φ/2 = {:.1}°", 45.0 + 0.5 * phi),
        points: vec![(lo, 45.0 + 0.5 * phi), (hi, 45.0 + 0.5 * phi)],
    });
    series.push(Series2 {
        name: "Roscoe 45° + ψ/2, ψ = 0".into(),
        points: vec![(lo, 45.0), (hi, 45.0)],
    });
    println!("{table}");
    let md = write_table(cli, "failure_plane", &table)?;
    let png = cli.out.join("failure_plane.png");
    line_chart(
        &png,
        "Column a = 0.5: early failure plane (first step) against spacing",
        "particle spacing h [m]",
        "failure-plane angle [°]",
        &series,
        true,
        false,
    )?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}

/// Least-squares `y = λ·x^n` through the origin for fixed `n`: `λ`.
fn prefactor(points: &[(f64, f64)], n: f64) -> f64 {
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + x.powf(n) * y, b + x.powf(2.0 * n))
    });
    sxy / sxx
}

/// Least-squares slope of `ln y` against `ln x`: the exponent of a power law.
fn exponent(points: &[(f64, f64)]) -> f64 {
    let m = points.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = points.iter().map(|&(x, y)| (x.ln(), y.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / m, ly.iter().sum::<f64>() / m);
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

fn aspect(cli: &Cli) -> Result<(), pfem::Error> {
    use pfem::config::Shape;
    let path = PathBuf::from("configs/column_collapse.toml");
    let base = Scene::load(&path)?;
    std::fs::create_dir_all(&cli.out).map_err(io_err(&cli.out))?;
    // L0/h = 10 (coarse; --full: 20) for every column.
    let per_width = if cli.full { 20.0 } else { 10.0 };
    let l0 = 0.1;
    let h = l0 / per_width;
    // At least five rows of particles in the shortest column. At L0/h = 20
    // the columns of a ≥ 3 (1,260 particles and more, run to rest) take
    // hours on two cores: --full covers the first regime only.
    let ratios: &[f64] = if cli.full {
        &[0.25, 0.5, 0.75, 1.0, 1.5]
    } else {
        &[0.5, 0.75, 1.0, 1.5, 3.0, 4.0]
    };
    let mut table = format!(
        "L0 = {l0} m, h = L0/{per_width} = {h} m, Δt = {} s, φ = {}°, ψ = 0, run to rest (kinetic energy < {:e} of its peak)\n\n\
         Static bounds (report::static_deposit_bounds): no deposit at rest of the column's area, no higher than H0 and nowhere steeper than φ, \
         runs out less or stands higher than these.\n\n\
         Deposit slope: the free surface's between 20 % and 80 % of its height (report::deposit_slope).\n\n\
         | a | particles | steps | end time s | at rest | (L∞−L0)/L0 | Lube | static least | H∞/L0 | Lube | static most | deposit slope ° | area change % | wall s |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        base.time.dt, base.materials[0].friction_angle, REST
    );
    let (mut low, mut high, mut heights) = (vec![], vec![], vec![]);
    for &a in ratios {
        let h0 = a * l0;
        let mut s = quiet(&base, h);
        s.bodies[0].shape = Shape::Rectangle {
            min: [0.0, 0.0],
            max: [l0, h0],
        };
        // Wall above the column, floor past any runout of the laws × 2.
        s.rigid_bodies[0].shape = Shape::Rectangle {
            min: [-0.05, -0.05],
            max: [0.0, 1.5 * h0 + 0.1],
        };
        s.rigid_bodies[1].shape = Shape::Rectangle {
            min: [-0.05, -0.05],
            max: [l0 * (2.0 + 8.0 * a), 0.0],
        };
        // Free fall of the column's height twice over, and the spreading:
        // at most 1.5 s × √(H0 / 0.1 m), ended at rest.
        s.time.steps = (1.5 * (h0 / 0.1).sqrt() / s.time.dt).ceil() as usize;
        s.time.stop_at_rest = Some(REST);
        let (sum, wall) = run_timed(cli, &s, &path)?;
        let g = &sum["granular_column"];
        let r = num(&g["normalised_runout"]);
        let lube = num(&g["lube_normalised_runout"]);
        let height = num(&g["final_height"]) / l0;
        let lube_h = lube_height(a);
        let bound_r = num(&g["static_bound_normalised_runout"]);
        let bound_h = num(&g["static_bound_final_height"]) / l0;
        let slope = num(&g["deposit_slope_deg"]);
        let area = area_change(&sum);
        let row = format!(
            "| {a} | {} | {} | {:.3} | {} | {r:.3} | {lube:.3} | {bound_r:.3} | {height:.3} | {lube_h:.3} | {bound_h:.3} | {slope:.1} | {:+.2} | {wall:.1} |",
            sum["particles"],
            sum["steps"],
            num(&sum["time"]),
            sum["stopped_at_rest"],
            100.0 * area,
        );
        eprintln!("{row}");
        let _ = writeln!(table, "{row}");
        if a < 1.8 {
            low.push((a, r));
        } else if a > 2.8 {
            high.push((a, r));
        }
        heights.push((a, height));
    }
    let (lam1, n1) = (prefactor(&low, 1.0), exponent(&low));
    let (lam2, n2) = if high.len() >= 2 {
        (prefactor(&high, 2.0 / 3.0), exponent(&high))
    } else {
        (f64::NAN, f64::NAN)
    };
    let spread = |pts: &[(f64, f64)], lam: f64, n: f64| {
        pts.iter()
            .map(|&(a, r)| (r / (lam * a.powf(n)) - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let _ = write!(
        table,
        "\nFits (least squares): a < 1.8: (L∞−L0)/L0 = {lam1:.3}·a (Lube 1.2, up to ~1.8 in other experiments), \
         largest deviation from the fit {:.1} %, free exponent {n1:.3} (Lube 1)",
        100.0 * spread(&low, lam1, 1.0),
    );
    if high.len() >= 2 {
        let _ = write!(
            table,
            "; a > 2.8: {lam2:.3}·a^(2/3) (Lube 1.9), largest deviation {:.1} %, free exponent {n2:.3} (Lube 2/3)",
            100.0 * spread(&high, lam2, 2.0 / 3.0),
        );
    }
    let _ = writeln!(table, ".");
    println!("{table}");
    let md = write_table(cli, "aspect", &table)?;
    let png = cli.out.join("aspect.png");
    let (lo, hi) = (ratios[0], ratios[ratios.len() - 1]);
    let phi_deg = base.materials[0].friction_angle;
    let tan_phi = repose_friction(&base.materials[0])
        .expect("the column is cohesionless")
        .tan();
    let curve = |name: String, f: &dyn Fn(f64) -> f64, from: f64, to: f64| Series2 {
        name,
        points: (0..=20)
            .map(|k| from * (to / from).powf(k as f64 / 20.0))
            .map(|a| (a, f(a)))
            .collect(),
    };
    let mut series = vec![
        Series2 {
            name: "pfem runout (L∞−L0)/L0".into(),
            points: low.iter().chain(&high).cloned().collect(),
        },
        curve("Lube 1.2·a".into(), &|a| 1.2 * a, lo, 1.8),
        curve(
            format!("static least runout, φ = {phi_deg}°"),
            &|a| static_deposit_bounds(a, tan_phi).0,
            lo,
            hi,
        ),
        curve(format!("fit {lam1:.2}·a"), &|a| lam1 * a, lo, 1.8),
    ];
    if hi > 2.8 {
        series.push(curve(
            "Lube 1.9·a^(2/3)".into(),
            &|a| 1.9 * a.powf(2.0 / 3.0),
            2.8,
            hi,
        ));
    }
    series.extend([
        Series2 {
            name: "pfem H∞/L0".into(),
            points: heights.clone(),
        },
        curve("Lube H∞/L0 = a, a^0.4".into(), &lube_height, lo, hi),
        curve(
            "static greatest H∞/L0".into(),
            &|a| static_deposit_bounds(a, tan_phi).1,
            lo,
            hi,
        ),
    ]);
    line_chart(
        &png,
        &format!("Column collapse against aspect ratio (L0/h = {per_width}, ψ = 0)"),
        "aspect ratio a = H0/L0",
        "(L∞ − L0)/L0, H∞/L0",
        &series,
        true,
        true,
    )?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}

fn repose(cli: &Cli) -> Result<(), pfem::Error> {
    use pfem::config::Shape;
    let path = PathBuf::from("configs/heap_repose.toml");
    let base = Scene::load(&path)?;
    std::fs::create_dir_all(&cli.out).map_err(io_err(&cli.out))?;
    let m = &base.materials[0];
    let phi = m.friction_angle;
    let phi_star = phi.to_radians().sin().atan().to_degrees();
    let t_end = 0.08;
    let half = 0.2;
    let g = base.gravity[0].hypot(base.gravity[1]);
    // (spacing, Δt, angles)
    let coarse: Vec<f64> = (15..=24).map(f64::from).collect();
    let mut cases = vec![(0.02, 0.004, coarse.clone()), (0.01, 0.002, coarse)];
    if cli.full {
        cases.push((0.005, 0.002, (15..=24).map(f64::from).collect()));
        cases.push((0.0025, 0.002, (16..=21).map(f64::from).collect()));
    }
    let mut table = format!(
        "Heap 0.4 m wide on a rough floor, faces at β, φ = {phi}°, ψ = 0 (pressure iteration), \
         released from rest for {t_end} s. KE/MgH: kinetic energy over M·g·H (M its mass, H its height); \
         it stands where KE/MgH < {STANDS:e} (round-off). φ* = atan(sin φ) = {phi_star:.2}°.\n\n\
         | h | Δt | β ° | particles | KE/MgH at t/2 | KE/MgH at t | stands | wall s |\n|---|---|---|---|---|---|---|---|\n"
    );
    let mut series = Vec::new();
    let mut summary = String::new();
    for (h, dt, angles) in cases {
        let mut points = Vec::new();
        let (mut stands_to, mut slides_from) = (f64::NAN, f64::NAN);
        for beta in angles {
            let mut s = quiet(&base, h);
            let top = half * f64::tan(beta.to_radians());
            s.bodies[0].shape = Shape::Polygon {
                points: vec![[-half, 0.0], [half, 0.0], [0.0, top]],
            };
            s.time.dt = dt;
            s.time.steps = (t_end / dt).round() as usize;
            let (sum, wall) = run_timed(cli, &s, &path)?;
            let hist = last_history(cli)?;
            let ke: Vec<f64> = hist.records.iter().map(|r| r.kinetic_energy).collect();
            let mgh = num(&sum["area_initial"]) * m.density * g * top;
            let (mid, end) = (ke[ke.len() / 2 - 1] / mgh, ke[ke.len() - 1] / mgh);
            let stands = end < STANDS;
            if stands {
                stands_to = beta;
            } else if slides_from.is_nan() {
                slides_from = beta;
            }
            let row = format!(
                "| {h} | {dt} | {beta} | {} | {mid:.2e} | {end:.2e} | {stands} | {wall:.1} |",
                sum["particles"]
            );
            eprintln!("{row}");
            let _ = writeln!(table, "{row}");
            points.push((beta, end.max(1e-24)));
        }
        let _ = writeln!(
            summary,
            "- h = {h}: stands up to {stands_to}°, moves from {slides_from}° (φ* = {phi_star:.2}°, φ = {phi}°)"
        );
        series.push(Series2 {
            name: format!("h = {h}"),
            points,
        });
    }
    let _ = write!(table, "\n{summary}");
    println!("{table}");
    let md = write_table(cli, "repose", &table)?;
    let png = cli.out.join("repose.png");
    let ys = series.iter().flat_map(|c| c.points.iter().map(|p| p.1));
    let (y0, y1) = ys.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
    for (name, x) in [
        (format!("φ* = {phi_star:.1}°"), phi_star),
        (format!("φ = {phi}°"), phi),
    ] {
        series.push(Series2 {
            name,
            points: vec![(x, y0), (x, y1)],
        });
    }
    line_chart(
        &png,
        &format!("Heap on a rough floor: kinetic energy after {t_end} s against slope (φ = {phi}°, ψ = 0)"),
        "slope β (degrees)",
        "KE / (M g H)",
        &series,
        false,
        true,
    )?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}

/// Kinetic energy over M·g·H below which `repose` calls a heap standing:
/// round-off (a standing heap reads 1e-21, the slowest creep 1e-9).
const STANDS: f64 = 1e-12;

/// The history.csv of the last run in [`runs_dir`].
fn last_history(cli: &Cli) -> Result<pfem::output::HistoryFile, pfem::Error> {
    let path = runs_dir(cli).join("history.csv");
    Ok(pfem::output::HistoryFile::read(&path)?)
}

/// A summary as JSON (rank 0's; `Null` elsewhere).
fn summary_json(sum: Option<pfem::report::Summary>) -> serde_json::Value {
    sum.map_or(serde_json::Value::Null, |s| pfem::driver::summary_value(&s))
}

/// Kinetic-energy fraction of its peak below which `aspect` calls a column
/// at rest.
const REST: f64 = 1e-6;

/// A benchmark's copy of `base`: no VTK, no checkpoints, the first body at
/// particle spacing `spacing`.
fn quiet(base: &Scene, spacing: f64) -> Scene {
    let mut s = base.clone();
    s.output.vtk = false;
    s.output.checkpoint_every = 0;
    s.bodies[0].spacing = spacing;
    s
}

/// Where the benchmarks' runs write: `OUT/runs`, each run over the last.
fn runs_dir(cli: &Cli) -> PathBuf {
    cli.out.join("runs")
}

/// Runs `scene` (loaded from `path`) in one process into [`runs_dir`];
/// returns its summary and wall seconds.
fn run_timed(
    cli: &Cli,
    scene: &Scene,
    path: &Path,
) -> Result<(serde_json::Value, f64), pfem::Error> {
    let opts = RunOptions {
        out: runs_dir(cli),
        parts: 1,
        progress: false,
        resume: false,
    };
    let t = std::time::Instant::now();
    let sum = summary_json(run(scene, path, &opts, &pfem::parallel::Serial)?);
    Ok((sum, t.elapsed().as_secs_f64()))
}

/// A summary number, NaN where it is missing or null.
fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// Relative change of the mesh area over a run, from its summary.
fn area_change(sum: &serde_json::Value) -> f64 {
    num(&sum["area_final"]) / num(&sum["area_initial"]) - 1.0
}

/// Writes a benchmark's markdown table to `OUT/NAME.md`; returns the path.
fn write_table(cli: &Cli, name: &str, table: &str) -> Result<PathBuf, pfem::Error> {
    let md = cli.out.join(format!("{name}.md"));
    std::fs::write(&md, table).map_err(io_err(&md))?;
    Ok(md)
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> pfem::Error + '_ {
    move |e| pfem::Error::Io {
        path: path.to_path_buf(),
        source: e,
    }
}

fn ranks(cli: &Cli) -> Result<(), pfem::Error> {
    let path = PathBuf::from("configs/column_collapse.toml");
    let mut scene = Scene::load(&path)?;
    scene.bodies[0].spacing = 0.005;
    scene.time.steps = 10;
    scene.output.vtk = false;
    scene.output.checkpoint_every = 0;
    let dir = cli.out.join("ranks");
    std::fs::create_dir_all(&dir).map_err(io_err(&dir))?;
    let scene_file = dir.join("column_h0.005.toml");
    let text = toml::to_string(&scene).expect("a scene serialises");
    std::fs::write(&scene_file, text).map_err(io_err(&scene_file))?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let max = cli.max_ranks.unwrap_or(cores).max(1);
    let mut table = String::from(
        "| ranks | particles | wall s | mesh + assembly s (slowest rank) | solve s (rank 0) | solve share of wall | speed-up mesh + assembly | speed-up wall |\n|---|---|---|---|---|---|---|---|\n",
    );
    let (mut wall_curve, mut local_curve) = (Vec::new(), Vec::new());
    let mut base: Option<(f64, f64)> = None;
    let mut r = 1;
    while r <= max {
        let out = dir.join(format!("r{r}"));
        let _ = std::fs::remove_dir_all(&out);
        let status = std::process::Command::new("mpirun")
            .args(["-n", &r.to_string(), "--oversubscribe", "--bind-to", "none"])
            .arg(&cli.pfem)
            .arg("run")
            .arg(&scene_file)
            .arg("--out")
            .arg(&out)
            .arg("--quiet")
            .env("RAYON_NUM_THREADS", "1")
            .env("OMPI_MCA_mpi_yield_when_idle", "1")
            .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
            .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
            .stdout(std::process::Stdio::null())
            .status()
            .map_err(io_err(Path::new("mpirun")))?;
        if !status.success() {
            return Err(pfem::Error::Mesh {
                step: 0,
                message: format!("mpirun -n {r} {} failed: {status}", cli.pfem.display()),
            });
        }
        let tf = out.join("timings.json");
        let t: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&tf).map_err(io_err(&tf))?)
                .expect("timings.json parses");
        let sf = out.join("summary.json");
        let sum: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&sf).map_err(io_err(&sf))?)
                .expect("summary.json parses");
        let wall = num(&t["wall_seconds"]);
        let per_rank = t["per_rank"].as_array().cloned().unwrap_or_default();
        let local = per_rank
            .iter()
            .map(|p| {
                p["seconds_mesh"].as_f64().unwrap_or(0.0)
                    + p["seconds_assemble"].as_f64().unwrap_or(0.0)
            })
            .fold(0.0, f64::max);
        let solve = num(&t["seconds_solve"]);
        let (w1, l1) = *base.get_or_insert((wall, local));
        let _ = writeln!(
            table,
            "| {r} | {} | {wall:.2} | {local:.2} | {solve:.2} | {:.0} % | {:.2} | {:.2} |",
            sum["particles"],
            100.0 * solve / wall,
            l1 / local,
            w1 / wall
        );
        wall_curve.push((r as f64, w1 / wall));
        local_curve.push((r as f64, l1 / local));
        eprint!(".");
        r *= 2;
        if r > max && r / 2 < max {
            r = max;
        }
    }
    eprintln!();
    println!("{table}");
    let md = write_table(cli, "ranks", &table)?;
    let png = cli.out.join("ranks.png");
    line_chart(
        &png,
        "MPI ranks: speed-up of the column collapse (h = 0.005, 10 steps)",
        "ranks",
        "speed-up over 1 rank",
        &[
            Series2 {
                name: "mesh + assembly (slowest rank)".into(),
                points: local_curve,
            },
            Series2 {
                name: "whole run (wall)".into(),
                points: wall_curve,
            },
        ],
        false,
        false,
    )?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}
