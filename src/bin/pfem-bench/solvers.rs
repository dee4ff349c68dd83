//! `pfem-bench solvers`.

use crate::common::{create_dir, write_table};
use crate::table::Markdown;
use pfem::config::{LinearSolver, Scene};
use pfem::output::{line_chart, Curve};
use pfem::state::State;
use pfem::step::{prepare, Context};
use std::path::{Path, PathBuf};

/// Clarabel's QDLDL against faer's sparse LDLᵀ.
///
/// Both linear solvers on the same footing programs (uniform clouds), solve
/// time against problem size. Writes OUT/solvers.md and OUT/solvers.png.
#[derive(clap::Args)]
pub struct Args {
    /// Base scene.
    #[arg(long, default_value = "configs/footing_tresca.toml")]
    scene: PathBuf,
    /// Include the largest program (slow): h = 0.05.
    #[arg(long)]
    full: bool,
}

pub fn run(args: &Args, out: &Path) -> Result<(), pfem::Error> {
    let base = Scene::load(&args.scene)?;
    let sizes: &[f64] = if args.full {
        &[0.2, 0.1, 0.07, 0.05]
    } else {
        &[0.2, 0.1, 0.07]
    };
    create_dir(out)?;
    let mut table = Markdown::new(&[
        "h",
        "elements",
        "unknowns",
        "rows",
        "solver",
        "iterations",
        "solve s",
        "N_c",
    ]);
    let mut series = vec![
        Curve {
            name: "qdldl".into(),
            points: vec![],
        },
        Curve {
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
        let (mesh, prep) = prepare(&ctx, &state, s.time.dt, &state.particles.mean_stress);
        let units = ctx.units;
        for (k, ls) in [LinearSolver::Qdldl, LinearSolver::Faer]
            .into_iter()
            .enumerate()
        {
            s.solver.linear_solver = ls;
            let sol =
                pfem::solve::solve(&prep.program, &s.solver, &units).map_err(|e| pfem::Error::Solve {
                    step: 1,
                    time: 0.0,
                    source: e,
                })?;
            table.row(&[
                format!("{h}"),
                format!("{}", mesh.elements.len()),
                format!("{}", prep.program.n()),
                format!("{}", prep.program.m()),
                format!("{ls:?}"),
                format!("{}", sol.iterations),
                format!("{:.2}", sol.seconds),
                format!("{:.4}", sol.objective),
            ]);
            series[k]
                .points
                .push((prep.program.n() as f64, sol.seconds));
            eprint!(".");
        }
    }
    eprintln!();
    let table = table.to_string();
    println!("{table}");
    let png = out.join("solvers.png");
    line_chart(
        &png,
        "Clarabel linear solvers on the footing program",
        "unknowns",
        "solve time [s]",
        &series,
        true,
        true,
    )?;
    let md = write_table(out, "solvers", &table)?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}
