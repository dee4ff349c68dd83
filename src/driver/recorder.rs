//! What a run keeps and writes of each step: the step record (history.csv),
//! its seconds (timings.csv), the VTK frame and series, the running figures
//! for the summary, checkpoints and the progress bar.

use super::frame::{write_rigid, write_soil};
use super::{Checkpoint, RunOptions};
use crate::adapt::Cycle;
use crate::error::Error;
use crate::output::{write_json_atomic, History, Series, TimingLog};
use crate::record::{AdaptRecord, BodyRecord, EnergyRecord, SeriesEntry, StepRecord, TimingRecord};
use crate::report::{Accumulated, ColumnReport, LastStep};
use crate::solve::Accuracy;
use crate::state::State;
use crate::step::{Context, Solved, Timings};
use std::path::PathBuf;
use std::time::Instant;

/// The run's records and output files.
pub(super) struct Recorder<'a> {
    ctx: &'a Context<'a>,
    out: PathBuf,
    parts: usize,
    /// The scene's digest, written into every checkpoint.
    digest: String,
    column: Option<&'a ColumnReport>,
    /// history.csv and timings.csv (rank 0).
    logs: Option<(History, TimingLog)>,
    series: Series,
    bar: indicatif::ProgressBar,
    /// Every step's record (rank 0), a resumed run's earlier ones included.
    pub records: Option<Vec<StepRecord>>,
    /// The running figures.
    pub acc: Accumulated,
    /// This rank's seconds per phase over the run.
    pub timings: Timings,
    /// Whether the last step ended the run at rest.
    pub at_rest: bool,
}

impl<'a> Recorder<'a> {
    /// Opens (or, resuming, re-opens at the checkpoint's step) the run's logs.
    pub fn open(
        ctx: &'a Context<'a>,
        opts: &RunOptions,
        state: &State,
        acc: Accumulated,
        column: Option<&'a ColumnReport>,
    ) -> Result<Self, Error> {
        let names: Vec<String> = state.rigid.iter().map(|r| r.name.clone()).collect();
        let (history, timings) = (opts.out.join("history.csv"), opts.out.join("timings.csv"));
        let (logs, records) = match (ctx.comm.is_root(), opts.resume) {
            (false, _) => (None, None),
            (true, true) => {
                let (log, earlier) = History::resume(&history, &names, state.step)?;
                let logs = (log, TimingLog::resume(&timings, state.step)?);
                (Some(logs), Some(earlier))
            }
            (true, false) => {
                let logs = (
                    History::create(&history, &names)?,
                    TimingLog::create(&timings)?,
                );
                (Some(logs), Some(Vec::new()))
            }
        };
        // Every rank writes into the directory rank 0 made.
        ctx.comm.barrier();
        let mut series = Series::default();
        for e in &acc.series {
            series.push_part(e.time, e.file.clone(), e.part);
        }
        let bar = progress_bar(
            ctx.scene.time.steps as u64,
            opts.progress && ctx.comm.is_root(),
        );
        bar.set_position(state.step as u64);
        Ok(Recorder {
            ctx,
            out: opts.out.clone(),
            parts: opts.parts,
            digest: super::scene_digest(ctx.scene),
            column,
            logs,
            series,
            bar,
            records,
            acc,
            timings: Timings::default(),
            at_rest: false,
        })
    }

    /// Sees a solved step before the update, with the solves of its
    /// adaptive cycles (none where it does not adapt): decides whether the
    /// run is at rest, writes the step's frame and records; returns whether
    /// this is the run's last step.
    pub fn observe(
        &mut self,
        state: &State,
        solved: &Solved,
        cycles: &[Cycle],
    ) -> Result<bool, Error> {
        let scene = self.ctx.scene;
        let res = &solved.fields;
        let step = state.step + 1;
        // Every rank holds the same broadcast kinetic energy, so every rank
        // stops at the same step. Rest counts only once no prescribed body
        // moves any more.
        let quiet = scene.time.stop_at_rest.is_some_and(|r| {
            res.kinetic_energy < r * self.acc.max_kinetic_energy.max(res.kinetic_energy)
        }) && state.rigid.iter().all(|b| b.still_from(state.time));
        self.acc.quiet_steps = if quiet { self.acc.quiet_steps + 1 } else { 0 };
        self.at_rest = quiet && self.acc.quiet_steps >= scene.time.rest_window;
        let last_step = step == scene.time.steps || self.at_rest;
        let t_output = Instant::now();
        if scene.output.vtk && (step.is_multiple_of(scene.output.every) || last_step) {
            self.write_frame(step, state, solved)?;
        }
        let mut timings = solved.timings;
        timings.output = t_output.elapsed().as_secs_f64();
        let record = step_record(step, state, solved);
        if let Some((history, times)) = &mut self.logs {
            history.push(&record)?;
            times.push(&TimingRecord {
                step,
                t_mesh: timings.mesh,
                t_assemble: timings.assemble,
                t_solve: timings.solve,
                t_output: timings.output,
            })?;
        }
        self.timings.add(&timings);
        self.account(state, solved, cycles);
        if let Some(records) = &mut self.records {
            records.push(record);
        }
        Ok(last_step)
    }

    /// The VTK frame of a step and the series naming it.
    fn write_frame(&mut self, step: usize, state: &State, solved: &Solved) -> Result<(), Error> {
        let (comm, res) = (self.ctx.comm, &solved.fields);
        let compress = self.ctx.scene.output.compress;
        let file = write_soil(
            &self.out,
            step,
            state,
            &solved.mesh,
            res,
            (self.parts, comm),
            compress,
        )?;
        self.series.push(state.time, &file);
        self.acc.series.push(SeriesEntry {
            time: state.time,
            file,
            part: 0,
        });
        if comm.is_root() {
            if !state.rigid.is_empty() {
                let rfile = format!("rigid_{step:05}.vtu");
                write_rigid(&self.out.join(&rfile), &state.rigid, res)?;
                self.series.push_part(state.time, &rfile, 1);
                self.acc.series.push(SeriesEntry {
                    time: state.time,
                    file: rfile,
                    part: 1,
                });
            }
            self.series.write(&self.out.join("series.pvd"))?;
        }
        Ok(())
    }

    /// The step's share of the running figures.
    fn account(&mut self, state: &State, solved: &Solved, cycles: &[Cycle]) {
        let (res, acc) = (&solved.fields, &mut self.acc);
        let first_step = acc.first_forces.is_empty();
        if first_step {
            acc.first_forces = res.forces.clone();
            acc.first_velocities = state.rigid.iter().map(|r| r.velocity).collect();
            acc.area_initial = Some(solved.mesh.area);
            acc.failure_angle = self.column.and_then(|c| c.failure_angle(state, res));
        }
        acc.max_kinetic_energy = acc.max_kinetic_energy.max(res.kinetic_energy);
        let step = state.step + 1;
        let root = self.ctx.comm.is_root();
        for (k, c) in cycles.iter().enumerate() {
            acc.adapt.push(AdaptRecord {
                step,
                cycle: k,
                particles: c.particles,
                objective: c.objective,
            });
            if root {
                eprintln!(
                    "adapt: step {step} cycle {k}: {} particles, objective {:.9}, {:.2} s",
                    c.particles, c.objective, c.seconds
                );
            }
        }
        acc.retries += solved.retries as u64;
        if solved.pressure.unconverged() {
            acc.pressure_unconverged += 1;
        }
        if res.accuracy == Accuracy::Reduced {
            acc.almost_solved += 1;
        }
        let program = &solved.assembled.program;
        acc.last = Some(LastStep {
            elements: solved.mesh.elements.len(),
            unknowns: program.n(),
            rows: program.m(),
            nonzeros: program.nnz(),
            cones: program.cones.len(),
            iterations: res.iterations,
            objective: res.objective,
            area: solved.mesh.area,
            kinetic_energy: res.kinetic_energy,
            forces: res.forces.clone(),
        });
    }

    /// After the update: a checkpoint every `output.checkpoint_every` steps
    /// (rank 0; not after the last step).
    pub fn checkpoint(&mut self, state: &State, last_step: bool) -> Result<(), Error> {
        self.bar.inc(1);
        let every = self.ctx.scene.output.checkpoint_every;
        if self.ctx.comm.is_root() && every > 0 && state.step.is_multiple_of(every) && !last_step {
            let ck = serde_json::to_value(Checkpoint {
                format: super::CHECKPOINT_FORMAT,
                scene: self.digest.clone(),
                state: state.clone(),
                acc: self.acc.clone(),
            })
            .expect("checkpoint serialises");
            write_json_atomic(&self.out.join("checkpoint.json"), &ck)?;
        }
        Ok(())
    }

    /// Clears the progress bar.
    pub fn finish_progress(&self) {
        self.bar.finish_and_clear();
    }
}

/// The history record of a step: the state at its start, its solved fields.
fn step_record(step: usize, state: &State, solved: &Solved) -> StepRecord {
    let res = &solved.fields;
    StepRecord {
        step,
        time: state.time,
        dt: solved.dt,
        retries: solved.retries,
        particles: state.particles.len(),
        elements: solved.mesh.elements.len(),
        area: solved.mesh.area,
        kinetic_energy: res.kinetic_energy,
        ipm_iterations: res.iterations,
        pressure_iterations: solved.pressure.passes,
        pressure_change: solved.pressure.change,
        bodies: state
            .rigid
            .iter()
            .zip(&res.forces)
            .zip(&res.bodies)
            .map(|((r, f), s)| BodyRecord {
                x: r.shape.bbox().0,
                force: *f,
                centroid: r.reference,
                displacement: r.displacement,
                velocity: s.velocity,
                omega: s.omega,
                angle: r.angle,
                moment: s.moment,
            })
            .collect(),
        energy: EnergyRecord::of(&res.energy),
    }
}

fn progress_bar(n: u64, show: bool) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} steps, ETA {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}
