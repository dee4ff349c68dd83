//! The run loop: a scene's steps from its initial state (or the latest
//! checkpoint) to its end, with the records, VTK series, checkpoints and
//! summary of every step. One step is solved ([`step::solve_step`]),
//! re-solved on an adapted cloud where the scene adapts it
//! ([`adapt::cycles`]), recorded — what is written of it is
//! [`recorder::Recorder`]'s — and the state advanced ([`step::update()`]).

mod charts;
mod frame;
mod recorder;

use crate::adapt;
use crate::config::Scene;
use crate::error::Error;
use crate::output::write_json_atomic;
use crate::parallel::{self, Comm};
use crate::report::{self, Accumulated, ColumnReport, RunRecords, Summary};
use crate::state::State;
use crate::step::{self, Context, Timings};
use recorder::Recorder;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of a run that are not part of the scene.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Number of in-process parts.
    pub parts: usize,
    /// Draw a progress bar.
    pub progress: bool,
    /// Continue from the latest checkpoint in `out`.
    pub resume: bool,
}

/// Version of the checkpoint format; a checkpoint of another is refused.
pub const CHECKPOINT_FORMAT: u32 = 2;

/// A checkpoint: everything a resumed run needs to continue bit for bit.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Checkpoint {
    /// [`CHECKPOINT_FORMAT`] of the run that wrote it.
    pub format: u32,
    /// [`scene_digest`] of the scene it was written for.
    pub scene: String,
    /// The state after `state.step` steps.
    pub state: State,
    /// The accumulated figures.
    pub acc: Accumulated,
}

/// SHA-256 of what a scene's results depend on: the scene as parsed, less
/// its name, its step count and its output settings (a run may be resumed
/// to go further, or to write differently).
pub fn scene_digest(scene: &Scene) -> String {
    use sha2::Digest;
    let mut s = scene.clone();
    s.name.clear();
    s.time.steps = 0;
    s.output = Default::default();
    s.limits = Default::default();
    let bytes = serde_json::to_vec(&s).expect("a scene serialises");
    sha2::Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Why `ck` cannot continue a run of `scene`, if it cannot: another
/// format, another scene, or a state that does not fit the scene (array
/// lengths, body indices, non-finite values, a step beyond the run).
fn foreign(ck: &Checkpoint, scene: &Scene) -> Option<String> {
    if ck.format != CHECKPOINT_FORMAT {
        return Some(format!(
            "it has format {}, this pfem reads format {CHECKPOINT_FORMAT}",
            ck.format
        ));
    }
    if ck.scene != scene_digest(scene) {
        return Some("it was written for another scene (the scene's digest differs)".into());
    }
    let p = &ck.state.particles;
    let n = p.id.len();
    let lengths = [
        p.pos.len(),
        p.vel.len(),
        p.body.len(),
        p.spacing.len(),
        p.mean_stress.len(),
        p.plastic_strain.len(),
    ];
    if lengths.iter().any(|&l| l != n) {
        return Some(format!(
            "its particle arrays differ in length ({n} ids, {lengths:?})"
        ));
    }
    if p.body.iter().any(|&b| b as usize >= scene.bodies.len()) {
        return Some("a particle belongs to a body the scene does not have".into());
    }
    if ck.state.rigid.len() != scene.rigid_bodies.len() {
        return Some(format!(
            "it has {} rigid bodies, the scene {}",
            ck.state.rigid.len(),
            scene.rigid_bodies.len()
        ));
    }
    let finite = p
        .pos
        .iter()
        .chain(&p.vel)
        .flatten()
        .chain(&p.spacing)
        .chain(&p.mean_stress)
        .chain(&p.plastic_strain)
        .chain([&ck.state.time, &ck.state.next_dt])
        .all(|x| x.is_finite());
    if !finite {
        return Some("it holds a non-finite value".into());
    }
    if ck.state.mesh.iter().flatten().any(|&i| i as usize >= n) {
        return Some("its mesh names a particle it does not have".into());
    }
    if ck.state.step > scene.time.steps {
        return Some(format!(
            "it is at step {}, beyond the scene's {} steps",
            ck.state.step, scene.time.steps
        ));
    }
    None
}

/// Where a run starts: a fresh state, or the checkpoint in `opts.out`.
fn start(scene: &Scene, opts: &RunOptions) -> Result<Checkpoint, Error> {
    let path = opts.out.join("checkpoint.json");
    if !opts.resume {
        std::fs::create_dir_all(&opts.out).map_err(|e| Error::Io {
            path: opts.out.clone(),
            source: e,
        })?;
        return Ok(Checkpoint {
            format: CHECKPOINT_FORMAT,
            scene: scene_digest(scene),
            state: State::new(scene),
            acc: Accumulated::default(),
        });
    }
    let text = std::fs::read_to_string(&path).map_err(|e| Error::Io {
        path: path.clone(),
        source: e,
    })?;
    // Checked whole before any file of the run is touched.
    let refused = |why: String| {
        Error::Scene(crate::config::SceneError::new(
            &path,
            "--resume",
            format!("the checkpoint cannot continue this run: {why}"),
            "resume with the scene that wrote it, or start afresh without --resume into a new directory",
        ))
    };
    let ck: Checkpoint = serde_json::from_str(&text).map_err(|e| refused(e.to_string()))?;
    match foreign(&ck, scene) {
        Some(why) => Err(refused(why)),
        None => Ok(ck),
    }
}

/// The files a run writes, for [`remove_stale_outputs`].
const OUTPUT_FILES: [&str; 8] = [
    "history.csv",
    "adapt.csv",
    "timings.csv",
    "timings.json",
    "summary.json",
    "checkpoint.json",
    "series.pvd",
    "force_displacement.png",
];

/// Removes what an earlier run left in `out` — its step files, series,
/// records and checkpoint, and nothing else — so that a fresh run into an
/// old directory leaves no file of the old run behind for a reader or a
/// later `--resume` to pick up. Says on stderr how many it removed.
fn remove_stale_outputs(out: &Path) -> Result<(), Error> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Io { path, source }
    };
    let mut removed = 0;
    for entry in std::fs::read_dir(out).map_err(io(out))? {
        let path = entry.map_err(io(out))?.path();
        let Some(name) = path.file_name().and_then(|n| n.to_str()) else {
            continue;
        };
        let step_file = (name.starts_with("particles_") || name.starts_with("rigid_"))
            && (name.ends_with(".vtu") || name.ends_with(".pvtu"));
        if (step_file || OUTPUT_FILES.contains(&name)) && path.is_file() {
            std::fs::remove_file(&path).map_err(io(&path))?;
            removed += 1;
        }
    }
    if removed > 0 {
        eprintln!(
            "removed {removed} file(s) of an earlier run from {} (step files, series, records, \
             checkpoint; other files are left)",
            out.display()
        );
    }
    Ok(())
}

/// Runs a scene to its end, writing VTK series, history.csv, timings.csv,
/// summary.json and checkpoints; with `opts.resume`, continues from the
/// latest checkpoint in `opts.out`.
///
/// With several ranks every rank runs this loop: each writes its VTK piece
/// per output step, rank 0 writes the `.pvtu`, series, history, summary,
/// checkpoints and timings (with every rank's phase seconds) and returns the
/// summary; the other ranks return `None`.
///
/// # Errors
/// A solver failure names the step; nothing is written for a failed step.
pub fn run(
    scene: &Scene,
    scene_path: &Path,
    opts: &RunOptions,
    comm: &dyn Comm,
) -> Result<Option<Summary>, Error> {
    let wall = Instant::now();
    let Checkpoint { mut state, acc, .. } = start(scene, opts)?;
    if !opts.resume && comm.is_root() {
        remove_stale_outputs(&opts.out)?;
    }
    // No rank writes before rank 0 has cleared the directory.
    comm.barrier();
    let ctx = Context::new(scene, opts.parts, comm);
    let column = scene
        .report
        .granular_column
        .as_ref()
        .and_then(|n| ColumnReport::new(scene, n));
    let mut rec = Recorder::open(&ctx, opts, &state, acc, column.as_ref())?;
    while state.step < scene.time.steps && !rec.at_rest {
        let started = Instant::now();
        let solved = step::solve_step(&ctx, &state)?;
        let (solved, cycles) = adapt::cycles(&ctx, &mut state, solved, started)?;
        let last_step = rec.observe(&state, &solved, &cycles)?;
        step::update(&ctx, &mut state, &solved);
        rec.checkpoint(&state, last_step)?;
    }
    rec.finish_progress();
    // Phase seconds of every rank, for timings.json.
    let per_rank = parallel::gather(comm, rec.timings.as_array());
    // Every rank's pieces are on disk before rank 0 reports the run done.
    comm.barrier();
    let Some(per_rank) = per_rank else {
        return Ok(None);
    };
    let records = rec.records.take().unwrap_or_default();
    let curves = report::penetration_curves(scene, &state, &records);
    if !curves.is_empty() {
        charts::force_displacement_chart(
            &opts.out.join("force_displacement.png"),
            &scene.name,
            &curves,
            report::soil_cohesion(scene),
        )?;
    }
    let needs_mesh = column.is_some() || scene.report.penetration.is_some();
    let final_mesh = if needs_mesh {
        step::final_mesh(scene, &state)
    } else {
        Vec::new()
    };
    let summary = report::summarise(&RunRecords {
        scene,
        state: &state,
        acc: &rec.acc,
        records: &records,
        curves: &curves,
        final_mesh: &final_mesh,
        column: column.as_ref(),
        stopped_at_rest: rec.at_rest,
    });
    if scene.adapt.is_some() {
        write_adapt_csv(&opts.out.join("adapt.csv"), &rec.acc.adapt)?;
    }
    write_json_atomic(&opts.out.join("summary.json"), &summary_value(&summary))?;
    write_timings(opts, scene_path, comm, wall, &rec.timings, &per_rank)?;
    Ok(Some(summary))
}

/// adapt.csv: one row per solve of an adapted step — step, cycle (0: the
/// cloud the step started with), particles, objective.
fn write_adapt_csv(path: &Path, rows: &[(usize, usize, usize, f64)]) -> Result<(), Error> {
    let csv_err = |e: csv::Error| Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e),
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["step", "cycle", "particles", "objective"])
        .map_err(csv_err)?;
    for (step, cycle, n, obj) in rows {
        w.serialize((step, cycle, n, obj)).map_err(csv_err)?;
    }
    let bytes = w.into_inner().map_err(|e| Error::Io {
        path: path.to_path_buf(),
        source: e.into_error(),
    })?;
    crate::output::write_bytes_atomic(path, &bytes).map_err(Error::from)
}

/// The rows of an adapt.csv that [`write_adapt_csv`] wrote: step, cycle,
/// particles, objective, in order.
///
/// # Errors
/// [`Error::Io`] if the file does not read or a row does not parse.
pub fn read_adapt_csv(path: &Path) -> Result<Vec<(usize, usize, usize, f64)>, Error> {
    let csv_err = |e: csv::Error| Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e),
    };
    csv::Reader::from_path(path)
        .map_err(csv_err)?
        .deserialize()
        .map(|r| r.map_err(csv_err))
        .collect()
}

/// The summary as JSON with its keys sorted (the form summary.json has).
pub fn summary_value(summary: &Summary) -> serde_json::Value {
    serde_json::to_value(summary).expect("a summary serialises")
}

/// One rank's seconds per phase over a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RankTimings {
    /// The rank.
    pub rank: usize,
    /// Partition, Delaunay, alpha shape, elements.
    pub seconds_mesh: f64,
    /// Assembly and gather.
    pub seconds_assemble: f64,
    /// Solve and recovery on rank 0, waiting for them elsewhere.
    pub seconds_solve_or_wait: f64,
    /// VTK and CSV.
    pub seconds_output: f64,
}

/// timings.json: the wall-clock figures of a run, which vary run to run
/// and so are kept apart from summary.json.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunTimings {
    /// The scene file run.
    pub scene_file: String,
    /// kd parts.
    pub parts: usize,
    /// MPI ranks.
    pub ranks: usize,
    /// Wall seconds of the whole run.
    pub wall_seconds: f64,
    /// Rank 0's seconds per phase.
    pub seconds_mesh: f64,
    /// Rank 0's assembly seconds.
    pub seconds_assemble: f64,
    /// Rank 0's solve seconds.
    pub seconds_solve: f64,
    /// Rank 0's output seconds.
    pub seconds_output: f64,
    /// Every rank's seconds.
    pub per_rank: Vec<RankTimings>,
}

/// Writes timings.json.
fn write_timings(
    opts: &RunOptions,
    scene_path: &Path,
    comm: &dyn Comm,
    wall: Instant,
    total: &Timings,
    per_rank: &[[f64; 4]],
) -> Result<(), Error> {
    let t = RunTimings {
        scene_file: scene_path.display().to_string(),
        parts: opts.parts,
        ranks: comm.size(),
        wall_seconds: wall.elapsed().as_secs_f64(),
        seconds_mesh: total.mesh,
        seconds_assemble: total.assemble,
        seconds_solve: total.solve,
        seconds_output: total.output,
        per_rank: per_rank
            .iter()
            .enumerate()
            .map(|(rank, t)| RankTimings {
                rank,
                seconds_mesh: t[0],
                seconds_assemble: t[1],
                seconds_solve_or_wait: t[2],
                seconds_output: t[3],
            })
            .collect(),
    };
    let value = serde_json::to_value(&t).expect("timings serialise");
    write_json_atomic(&opts.out.join("timings.json"), &value)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{read_adapt_csv, write_adapt_csv};

    #[test]
    fn adapt_csv_reads_back_the_rows_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("adapt.csv");
        let rows = vec![(1, 0, 252, 5.512522056500239), (1, 1, 282, -0.1)];
        write_adapt_csv(&path, &rows).unwrap();
        assert_eq!(read_adapt_csv(&path).unwrap(), rows);
        std::fs::write(&path, "step,cycle,particles,objective\n1,0,x,5.5\n").unwrap();
        assert!(read_adapt_csv(&path).is_err());
    }
}
