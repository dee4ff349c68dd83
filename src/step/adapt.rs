//! Resolution that follows the dissipation (`[adapt]`, quasi-static).
//!
//! After a step's solve the elements are ranked by their plastic
//! dissipation `D_e` (the power the mechanism spends in them), and the
//! fewest that together carry `share` of the total are marked (Dörfler
//! marking: with `D_e` as the indicator, resolution goes where the
//! mechanism spends its work, the fan and the shear bands of a footing,
//! and nowhere else). Every edge of a marked element longer than
//! `2·h_min` gets a particle at its midpoint; the step is solved again on
//! the new cloud, until the objective changes by less than `tolerance`
//! (relative), `cycles` re-solves are done, or `max_particles` is reached.
//!
//! A new particle takes the mean of its edge's ends — velocity, lagged
//! mean stress, plastic strain — and the body of the lower id; its nominal
//! spacing, the alpha-shape yardstick, is half the edge length (at least
//! `h_min`). The ends keep theirs: lowering them would shrink the yardstick
//! of the coarse triangles next to the refined ones, which the alpha test
//! then removes (the footing's N_c fell from 5.5 to 1.4 in eight cycles as
//! holes opened round the fan). A
//! midpoint of a boundary edge lies on that straight edge, so the domain
//! and its area are unchanged. Edges are taken in the order of their id
//! pairs and new ids follow the last: the triangles and the dissipation
//! are the same on every rank and for any number of parts, and so is the
//! refined cloud. Each new particle is moved along its edge by up to
//! `mesh.jitter·h`, by an amount hashed from its id (as the initial fill
//! moves its boundary particles), so that midpoints of a lattice do not
//! fall co-circular while boundary midpoints stay on the boundary.
//!
//! Particles are only added: a mechanism that moves (a footing pushed
//! on) leaves its refined trail behind.

use super::{solve_step, Context, Solved};
use crate::error::Error;
use crate::particles::{jitter_angle, ParticleId};
use crate::scene::Adapt;
use crate::state::State;
use std::collections::BTreeSet;
use std::time::Instant;

/// One solve of an adapted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    /// Particles of the cloud solved.
    pub particles: usize,
    /// The solve's objective.
    pub objective: f64,
    /// Wall seconds of the solve (remesh, assembly, solve).
    pub seconds: f64,
}

/// Whether step `step` (1-based) of a run adapts.
pub fn adapts(adapt: &Adapt, step: usize) -> bool {
    adapt.every >= 1 && (step - 1).is_multiple_of(adapt.every)
}

/// Refines `state` after `solved` and solves again, cycle by cycle (see
/// the module docs); returns the last solve and every cycle's figures, the
/// first being `solved`'s.
///
/// # Errors
/// As [`solve_step`].
pub fn cycles(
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
    for _ in 0..adapt.cycles {
        let added = refine(state, &solved, adapt, ctx.scene.mesh.jitter);
        if added == 0 {
            break;
        }
        let start = Instant::now();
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
    Ok((solved, cycles))
}

/// Adds a particle at the midpoint of every edge longer than `2·h_min` of
/// the elements carrying `adapt.share` of `solved`'s dissipation, up to
/// `adapt.max_particles`; returns how many it added.
pub fn refine(state: &mut State, solved: &Solved, adapt: &Adapt, jitter: f64) -> usize {
    let tris = &solved.mesh.triangles;
    let d = &solved.fields.dissipation;
    if d.len() != tris.len() {
        return 0;
    }
    let p = &mut state.particles;
    let refinable = |t: [u64; 3]| {
        [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]
            .iter()
            .any(|&(a, b)| len(&p.pos, a, b) >= 2.0 * adapt.h_min)
    };
    // Elements already at h_min cannot take more particles: the share is
    // of what the others dissipate, or it would stay spent on them. With
    // nothing left to dissipate in, nothing is marked.
    let mut order: Vec<usize> = (0..tris.len())
        .filter(|&e| d[e] > 0.0 && refinable(tris[e]))
        .collect();
    let total: f64 = order.iter().map(|&e| d[e]).sum();
    order.sort_by(|&i, &j| d[j].total_cmp(&d[i]).then(i.cmp(&j)));
    let mut edges = BTreeSet::new();
    let mut carried = 0.0;
    for e in order {
        if carried >= adapt.share * total {
            break;
        }
        carried += d[e];
        let t = tris[e];
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            let (a, b) = (a.min(b), a.max(b));
            if len(&p.pos, a, b) >= 2.0 * adapt.h_min {
                edges.insert((a, b));
            }
        }
    }
    let room = adapt.max_particles.saturating_sub(p.len());
    let mut added = 0;
    for (a, b) in edges.into_iter().take(room) {
        let (ia, ib) = (a as usize, b as usize);
        let l = len(&p.pos, a, b);
        let h = (0.5 * l).max(adapt.h_min);
        let yardstick = p.spacing[ia].min(p.spacing[ib]);
        let mid = |u: [f64; 2], v: [f64; 2]| [0.5 * (u[0] + v[0]), 0.5 * (u[1] + v[1])];
        let id = ParticleId(p.len() as u64);
        let m = mid(p.pos[ia], p.pos[ib]);
        let t = [
            (p.pos[ib][0] - p.pos[ia][0]) / l,
            (p.pos[ib][1] - p.pos[ia][1]) / l,
        ];
        let shift = jitter * h * jitter_angle(id).cos();
        let pos = [m[0] + shift * t[0], m[1] + shift * t[1]];
        let vel = mid(p.vel[ia], p.vel[ib]);
        let body = p.body[ia];
        p.push(id, pos, vel, body, yardstick);
        let k = p.len() - 1;
        p.mean_stress[k] = 0.5 * (p.mean_stress[ia] + p.mean_stress[ib]);
        p.plastic_strain[k] = 0.5 * (p.plastic_strain[ia] + p.plastic_strain[ib]);
        added += 1;
    }
    if added > 0 {
        // The last step's triangles (alpha-shape memory) name the old cloud.
        state.mesh.clear();
    }
    added
}

/// Length of the segment between particles `a` and `b`.
fn len(pos: &[[f64; 2]], a: u64, b: u64) -> f64 {
    let (pa, pb) = (pos[a as usize], pos[b as usize]);
    (pb[0] - pa[0]).hypot(pb[1] - pa[1])
}
