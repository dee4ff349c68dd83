//! `pfem`: the command-line front end. Parses the CLI, loads the scene and
//! calls the driver; exit code 2 for bad input, 1 for a failed run.

use clap::{Parser, Subcommand};
use pfem::config::Scene;
use pfem::driver::{self, RunOptions, State};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "pfem",
    version,
    about = "Particle Finite Element Method for large-deformation geomechanics"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene: VTK series, history.csv and summary.json in the output directory.
    Run {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Output directory (default: out/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Number of in-process parts of the kd decomposition.
        #[arg(long, default_value_t = 1)]
        parts: usize,
        /// Never draw the progress bar.
        #[arg(long)]
        quiet: bool,
        /// Continue the run in DIR from its latest checkpoint (DIR is also the output directory).
        #[arg(long, value_name = "DIR", conflicts_with = "out")]
        resume: Option<PathBuf>,
    },
    /// Validate a scene and print what would be modelled; writes nothing.
    Check {
        /// Scene file (TOML).
        scene: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            scene,
            out,
            parts,
            quiet,
            resume,
        } => run(scene, out, parts, quiet, resume),
        Command::Check { scene } => check(scene),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            match &e {
                // A scene error renders its own rustc-style header.
                pfem::Error::Scene(_) => eprintln!("{e}"),
                _ => eprintln!("error: {e}"),
            }
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

fn run(
    path: PathBuf,
    out: Option<PathBuf>,
    parts: usize,
    quiet: bool,
    resume: Option<PathBuf>,
) -> Result<(), pfem::Error> {
    let scene = Scene::load(&path)?;
    if parts == 0 {
        return Err(pfem::Error::Scene(pfem::config::SceneError::new(
            &path,
            "--parts",
            "the number of parts must be at least 1",
            "pass --parts 1 or more",
        )));
    }
    let resuming = resume.is_some();
    let out = resume
        .or(out)
        .unwrap_or_else(|| PathBuf::from("out").join(&scene.name));
    let opts = RunOptions {
        out: out.clone(),
        parts,
        progress: !quiet,
        resume: resuming,
    };
    let summary = driver::run(&scene, &path, &opts)?;
    println!(
        "{}",
        serde_json::to_string_pretty(&summary).unwrap_or_default()
    );
    println!("wrote {}", out.display());
    Ok(())
}

fn check(path: PathBuf) -> Result<(), pfem::Error> {
    let scene = Scene::load(&path)?;
    let state = State::new(&scene);
    let prep = driver::prepare(&scene, &state, 1, scene.time.dt, &state.pressure);
    let p = &prep.program;
    println!("scene       {} ({})", scene.name, path.display());
    println!(
        "mode        {:?}, element {:?}, {} step(s) of dt = {}",
        scene.mode, scene.mesh.element, scene.time.steps, scene.time.dt
    );
    println!("particles   {}", state.particles.len());
    println!("elements    {}", prep.elements.len());
    println!("contacts    {}", prep.contacts.len());
    println!("cones       {} blocks", p.cones.len());
    println!("unknowns    {}", p.n());
    println!("rows        {}", p.m());
    println!("nonzeros    {}", p.nnz());
    println!("area        {}", prep.area);
    Ok(())
}
