//! Resolution that follows the mechanism (`[adapt]`, docs/design.md §11).
//!
//! On a step that adapts ([`adapts`]) the run loop hands the solved step
//! to [`cycles`], which changes the cloud from what the step just solved
//! and solves the same step again on it, cycle by cycle:
//!
//! - [`mark`]: each element's error indicator `η_e`, the jump of the
//!   density of its dissipation at unit strength (a function of its strain
//!   rates alone: the same rule for every material, cohesionless soil
//!   included) across its edges weighted by its size,
//!   and the elements it marks. The first adapted step marks the fewest
//!   elements that together carry `share` of the indicator (Dörfler
//!   marking) and records the level its last marking cut at, as a share of
//!   the step's total of that measure (`State::adapt_level`); later adapted steps
//!   mark every element above that level, so they refine only where the
//!   mechanism has moved to an unresolved place; with `adapt.marking =
//!   "share"` they mark by share too, for a mechanism that grows as a
//!   body goes deeper (docs/design.md §11, item 7). Resolution goes to the
//!   borders of the plastic zones and the singular points of the mechanism
//!   — the fan and the shear bands of a footing — and nowhere else.
//! - [`mod@refine`]: a particle at the midpoint of every edge of a marked
//!   element longer than `2·h_min`, up to `max_particles`, and at the
//!   midpoints of the boundary edges a new particle encroaches on, so that
//!   the alpha shape opens no notch in the surface. A midpoint of a
//!   boundary edge lies on that straight edge: the domain and its area are
//!   unchanged.
//! - [`mod@coarsen`]: interior particles in quiet elements (the 1 % of the
//!   indicator carried by the smallest) whose cloud is finer than their
//!   nominal spacing go, one of any two neighbours at a time — if they
//!   were quiet in the last adapted step's final solve too
//!   (`Particles::quiet`, set at the end of every adapted step), so that
//!   one step's transient mechanism thins nothing. A particle that solve
//!   looked at is judged at the step's first cycle only; later cycles
//!   remove only what the step itself inserted, so that cycles re-solving
//!   one instant do not compound one look's verdict. Quiet elements are
//!   never marked, so refining and coarsening touch different particles.
//! - [`transfer`]: a new particle takes the mean of its edge's ends —
//!   velocity, lagged mean stress, plastic strain — and a yardstick bounded
//!   by theirs; in a dynamic scene each body's momentum is restored on the
//!   new cloud before the re-solve, since each cycle re-solves the same
//!   step from the same start.
//!
//! **Stop.** The cycles end when the objective changes by less than
//! `tolerance` (relative) from one solve to the next, after `cycles`
//! re-solves, or when a cycle neither adds nor removes a particle (at
//! `h_min` everywhere marked, or at `max_particles`). The stop reads one
//! change, so a scene states a share that refines enough per cycle
//! (docs/design.md §11, item 6).
//!
//! **Determinism.** Marking and insertion read only the step's triangles
//! and strain rates, which are the same on every rank and for any number of
//! parts; edges are taken in the order of their id pairs and new ids follow
//! the last, so the adapted cloud is the same too. Each new particle is
//! moved along its edge by up to `mesh.jitter·h`, by an amount hashed from
//! its id (as the initial fill moves its boundary particles), so that
//! midpoints of a lattice do not fall co-circular while boundary midpoints
//! stay on the boundary. Removal renumbers the particles (ids are
//! indices), so an id names the same particle only between adapted steps.

pub mod coarsen;
pub mod mark;
pub mod refine;
pub mod transfer;

pub use coarsen::{coarsen, ACTIVE_SHARE, OVER_RESOLVED};
pub use mark::{flow_measure, indicator, Marking};
pub use refine::refine;
pub use transfer::{lumped_masses, momentum, restore_momentum, Momentum};

use crate::error::Error;
use crate::mesh::element_body;
use crate::scene::{Adapt, MarkingRule, Mode};
use crate::state::State;
use crate::step::{solve_step, Context, Solved};
use std::time::Instant;

/// One solve of an adapted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    /// Particles of the cloud solved.
    pub particles: usize,
    /// The solve's objective.
    pub objective: f64,
    /// Wall seconds of the solve (remesh, assembly, solve; in a dynamic
    /// scene also the mesh its momentum is restored on).
    pub seconds: f64,
}

/// Whether step `step` (1-based) of a run adapts: every `adapt.every`-th
/// step, the first included.
pub fn adapts(adapt: &Adapt, step: usize) -> bool {
    adapt.every >= 1 && (step - 1).is_multiple_of(adapt.every)
}

/// The adaptive cycles of the step from `state`, whose first solve is
/// `solved`, begun at `started`: where the scene adapts this step, the
/// cloud of `state` is refined and coarsened after each solve and the step
/// solved again (see the module docs). Returns the step's last solve and
/// every solve's figures, the first being `solved`'s; a step that does not
/// adapt returns `solved` and no cycles.
///
/// # Errors
/// As [`solve_step`].
pub fn cycles(
    ctx: &Context,
    state: &mut State,
    solved: Solved,
    started: Instant,
) -> Result<(Solved, Vec<Cycle>), Error> {
    match &ctx.scene.adapt {
        Some(adapt) if adapts(adapt, state.step + 1) => {
            let first_seconds = started.elapsed().as_secs_f64();
            adapt_step(ctx, state, solved, first_seconds, adapt)
        }
        _ => Ok((solved, Vec::new())),
    }
}

/// The cycles of an adapted step: mark, refine, coarsen, (dynamic: restore
/// the momentum), solve again, until the stop.
fn adapt_step(
    ctx: &Context,
    state: &mut State,
    solved: Solved,
    first_seconds: f64,
    adapt: &Adapt,
) -> Result<(Solved, Vec<Cycle>), Error> {
    let mut solved = solved;
    let mut cycles = vec![Cycle {
        particles: state.particles.len(),
        objective: solved.fields.objective,
        seconds: first_seconds,
    }];
    let mut learned = 0.0;
    let dynamic = ctx.scene.mode == Mode::Dynamic;
    // Each body's flow angle, for the indicator's measure.
    let body_sine: Vec<f64> = ctx
        .scene
        .bodies
        .iter()
        .map(|b| mark::flow_sine(crate::step::material_of(ctx.scene, b)))
        .collect();
    // The indicator of the final solve, where the loop has it already.
    let mut final_eta = None;
    // The particles the last adapted step's final solve looked at: the
    // first `looked` (insertion appends and removal keeps the order), all
    // of the cloud but at step 1, which always adapts and where none has
    // been looked at. Coarsening judges them once per adapted step, at its
    // first cycle: the cycles re-solve one instant, and judging them again
    // at each would compound one look's verdict (a re-solve whose flow
    // gathers in a few elements thinned the cone's cloud by half in four
    // cycles). What this step inserted goes by this step's solves, at any
    // cycle, as on the first adapted step.
    let mut looked = if state.step > 0 {
        state.particles.len()
    } else {
        0
    };
    let mut judged = 0;
    for _ in 0..adapt.cycles {
        let Some((measure, eta)) = measured(state, &solved, &body_sine) else {
            break;
        };
        let tris = &solved.mesh.triangles;
        // Dynamic mode: each body's momentum on the cloud the step started
        // with, which the adapted cloud must carry.
        let start_momentum = dynamic.then(|| Momentum::at_start(ctx, &state.particles, tris));
        let total: f64 = measure.iter().sum();
        let level = (state.adapt_level > 0.0).then_some(state.adapt_level * total);
        let marking = Marking::of(&state.particles, tris, &eta, level, adapt);
        if level.is_none() && marking.cut > 0.0 && total > 0.0 {
            learned = marking.cut / total;
        }
        let added = refine(
            &mut state.particles,
            tris,
            marking.edges,
            adapt,
            ctx.scene.mesh.jitter,
            dynamic,
        );
        let keep = coarsen(&mut state.particles, tris, &eta, judged);
        looked = keep[..looked].iter().filter(|&&k| k).count();
        judged = looked;
        let removed = keep.iter().filter(|&&k| !k).count();
        if added + removed == 0 {
            final_eta = Some(eta);
            break;
        }
        // The last step's triangles (alpha-shape memory) name the old cloud.
        state.mesh.clear();
        let start = Instant::now();
        if let Some(momentum) = &start_momentum {
            momentum.restore(ctx, state, &keep);
        }
        let next = solve_step(ctx, state)?;
        let (before, after) = (solved.fields.objective, next.fields.objective);
        cycles.push(Cycle {
            particles: state.particles.len(),
            objective: after,
            seconds: start.elapsed().as_secs_f64(),
        });
        solved = next;
        if (after - before).abs() <= adapt.tolerance * before.abs().max(f64::MIN_POSITIVE) {
            break;
        }
    }
    // `marking = "share"` never learns a level: every adapted step marks
    // by share.
    if state.adapt_level == 0.0 && adapt.marking == MarkingRule::Level {
        state.adapt_level = learned;
    }
    // What the next adapted step's coarsening reads: where the mechanism
    // has left the cloud in this step's final solve.
    let final_eta = final_eta.or_else(|| measured(state, &solved, &body_sine).map(|(_, eta)| eta));
    if let Some(eta) = final_eta {
        let n = state.particles.len();
        state.particles.quiet = coarsen::quiet(n, &solved.mesh.triangles, &eta);
    }
    Ok((solved, cycles))
}

/// The flow measure of each element of `solved`'s mesh and its error
/// indicator ([`flow_measure`], [`indicator`]), `body_sine` each body's
/// flow angle; none where the solve has no mesh or its strain rates do not
/// fit it.
fn measured(state: &State, solved: &Solved, body_sine: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    let tris = &solved.mesh.triangles;
    if tris.is_empty() || !solved.fields.strain_rate.len().is_multiple_of(tris.len()) {
        return None;
    }
    let sine: Vec<f64> = tris
        .iter()
        .map(|t| body_sine[element_body(t.map(|id| state.particles.body[id as usize])) as usize])
        .collect();
    let measure = flow_measure(
        &state.particles.pos,
        tris,
        (&solved.fields.strain_rate, &solved.fields.hoop),
        &sine,
    );
    let eta = indicator(&state.particles.pos, tris, &measure);
    Some((measure, eta))
}

/// The three edges of triangle `t`, each as (lower id, higher id).
fn sides(t: [u64; 3]) -> [(u64, u64); 3] {
    [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])].map(|(a, b)| (a.min(b), a.max(b)))
}

/// Length of the segment between particles `a` and `b`.
fn len(pos: &[[f64; 2]], a: u64, b: u64) -> f64 {
    let (pa, pb) = (pos[a as usize], pos[b as usize]);
    (pb[0] - pa[0]).hypot(pb[1] - pa[1])
}

#[cfg(test)]
mod tests;
