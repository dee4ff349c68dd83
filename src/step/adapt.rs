//! Resolution that follows the mechanism (`[adapt]`).
//!
//! After a step's solve each element gets an error indicator `η_e`, the
//! jump of the plastic dissipation density across its edges weighted by
//! its size ([`indicator`]), and the fewest elements that together carry
//! `share` of the total are marked (Dörfler marking): resolution goes to
//! the borders of the plastic zones and the singular points of the
//! mechanism — the fan and the shear bands of a footing — and nowhere
//! else. Every edge of a marked element longer than `2·h_min` gets a
//! particle at its midpoint, and so does every boundary edge that a new
//! particle encroaches on ([`guard_boundary`]); the step is solved again
//! on the new cloud, until the objective changes by less than `tolerance`
//! (relative), `cycles` re-solves are done, or `max_particles` is reached.
//! The stop reads one change: a cycle whose value happens to land near the
//! last one ends the step early (on the Tresca footing with `share = 0.2`
//! the cycles stopped at +1.4 %), so a scene states a share that refines
//! enough per cycle (docs/design.md §11).
//!
//! A new particle takes the mean of its edge's ends — velocity, lagged
//! mean stress, plastic strain — and the body of the lower id; its nominal
//! spacing, the alpha-shape yardstick, is the smaller of the ends'. The
//! ends keep theirs: lowering them would shrink the yardstick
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
//! The first adapted step marks by share; it also records the level its
//! last marking cut at, as a share of the step's dissipation
//! (`State::adapt_level`). Later adapted steps mark every element above
//! that level instead: a share would refine something at every step, so a
//! penetration run's cloud grew without bound (Tresca footing to 0.6·B,
//! every 5 steps: 815 → 4,683 particles), while a level refines only where
//! the mechanism has moved to an unresolved place.
//!
//! Every cycle also removes what the mechanism has left ([`coarsen`]):
//! interior particles in quiet elements (the 1 % of the indicator carried
//! by the smallest) whose cloud is finer than their nominal spacing, one of
//! any two neighbours at a time. Quiet elements are never marked, so
//! refining and coarsening touch different particles. Removal renumbers
//! the particles (ids are indices), so an id names the same particle only
//! between adapted steps.
//!
//! In a dynamic scene each cycle re-solves the same step from the same
//! start, so the cloud's momentum must survive the change: before the
//! re-solve the new cloud is meshed, and the particles whose lumped mass
//! changed share each body's deficit as one velocity shift
//! ([`restore_momentum`]; docs/design.md §11, item 9). There a new
//! particle's yardstick is its own spacing (half its edge, at least
//! `h_min`), but no less than half its parents' and no more than theirs:
//! a flow stretches the refined cloud, and judged by its parents' spacing
//! a refined zone kept triangles across gaps twice its own spacing wide
//! (the adaptive column gained 9 % of area and ran out 2.41·L0; with its
//! own yardstick, +0.17 % and 0.98). A particle put into a stretched edge
//! does not reach further than its parents (+0.01 % and 0.93).

use super::{solve_step, Context, Solved};
use crate::error::Error;
use crate::particles::Particles;
use crate::particles::{jitter_angle, ParticleId};
use crate::remesh::boundary_edges;
use crate::scene::{Adapt, Mode};
use crate::state::State;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::collections::{BTreeMap, BTreeSet};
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
    let mut learned = 0.0;
    let dynamic = ctx.scene.mode == Mode::Dynamic;
    let density: Vec<f64> = ctx.forms.iter().map(|f| f.density).collect();
    for _ in 0..adapt.cycles {
        let tris = &solved.mesh.triangles;
        if solved.fields.dissipation.len() != tris.len() {
            break;
        }
        // Dynamic mode: the lumped masses and each body's momentum on the
        // cloud the step started with, which the adapted cloud must carry.
        let start_momentum = dynamic.then(|| {
            let mass = lumped_masses(&state.particles, tris, &density);
            let target = momentum(&state.particles, &mass, density.len());
            (mass, target)
        });
        let eta = indicator(&state.particles.pos, tris, &solved.fields.dissipation);
        let total: f64 = solved.fields.dissipation.iter().sum();
        let level = (state.adapt_level > 0.0).then_some(state.adapt_level * total);
        let (added, cut) = refine(
            &mut state.particles,
            tris,
            &eta,
            level,
            adapt,
            ctx.scene.mesh.jitter,
            dynamic,
        );
        if level.is_none() && cut > 0.0 && total > 0.0 {
            learned = cut / total;
        }
        // Quiet elements are never marked: refining and coarsening touch
        // different particles.
        let keep = coarsen(&mut state.particles, tris, &eta);
        let removed = keep.iter().filter(|&&k| !k).count();
        if added + removed == 0 {
            break;
        }
        // The last step's triangles (alpha-shape memory) name the old cloud.
        state.mesh.clear();
        let start = Instant::now();
        if let Some((mass, target)) = &start_momentum {
            // Mass before, by the particles' new indices (0: inserted).
            let before: Vec<f64> = mass
                .iter()
                .copied()
                .chain(std::iter::repeat(0.0))
                .zip(&keep)
                .filter_map(|(m, &k)| k.then_some(m))
                .collect();
            // The new cloud's triangles. The re-solve meshes it again: its
            // elements carry the start-of-step velocities this shift changes.
            let next = super::remesh(ctx, state, super::partition(ctx, state));
            let after = lumped_masses(&state.particles, &next.triangles, &density);
            restore_momentum(&mut state.particles, &before, &after, target);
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
    if state.adapt_level == 0.0 {
        state.adapt_level = learned;
    }
    Ok((solved, cycles))
}

/// Adds a particle at the midpoint of every edge longer than `2·h_min` of
/// the elements of `tris` carrying `adapt.share` of the indicator `eta`, up to
/// `adapt.max_particles`, and at the midpoints of the boundary edges the
/// new particles encroach on ([`guard_boundary`], not counted against the
/// budget: at most a few per boundary edge); returns how many it added.
pub fn refine(
    p: &mut Particles,
    tris: &[[u64; 3]],
    eta: &[f64],
    level: Option<f64>,
    adapt: &Adapt,
    jitter: f64,
    own_yardstick: bool,
) -> (usize, f64) {
    let refinable = |t: [u64; 3]| {
        sides(t)
            .iter()
            .any(|&(a, b)| len(&p.pos, a, b) >= 2.0 * adapt.h_min)
    };
    // Elements already at h_min cannot take more particles: the share is
    // of what the others carry, or it would stay spent on them. With
    // nothing left to carry it, nothing is marked.
    let order = ranked(eta, |e| eta[e] > 0.0 && refinable(tris[e]));
    let total: f64 = order.iter().map(|&e| eta[e]).sum();
    let mut edges = BTreeSet::new();
    let mut carried = 0.0;
    let mut cut = 0.0;
    for e in order {
        let done = match level {
            Some(l) => eta[e] < l,
            None => carried >= adapt.share * total,
        };
        if done {
            break;
        }
        carried += eta[e];
        cut = eta[e];
        for (a, b) in sides(tris[e]) {
            if len(&p.pos, a, b) >= 2.0 * adapt.h_min {
                edges.insert((a, b));
            }
        }
    }
    let room = adapt.max_particles.saturating_sub(p.len());
    let first = p.len();
    let mut mids = BTreeMap::new();
    for (a, b) in edges.into_iter().take(room) {
        mids.insert((a, b), split(p, a, b, adapt.h_min, jitter, own_yardstick));
    }
    let marked = mids.len();
    let guards = guard_boundary(
        p,
        tris,
        &mut mids,
        first,
        adapt.h_min,
        jitter,
        own_yardstick,
    );
    (marked + guards, cut)
}

/// The elements with the largest indicator that together carry this share
/// of it are active; the others — together at most 1 % of the indicator:
/// rigid blocks, zones the mechanism has left — are quiet.
pub const ACTIVE_SHARE: f64 = 0.99;

/// A removable particle's edges are all shorter than this share of its
/// nominal spacing: the cloud round it is finer than the one the scene
/// asked for, and the triangles that fill its place stay within the
/// alpha test's reach.
pub const OVER_RESOLVED: f64 = 0.75;

/// Removes the particles the mechanism no longer needs and renumbers the
/// rest; returns which of the particles it was given it kept. A particle
/// of `tris` (the mesh the indicator `eta` was computed on, whose ids are
/// the first particles')
/// goes when it is interior (on no boundary edge), every element round it
/// is quiet (outside the [`ACTIVE_SHARE`] of the indicator), and every edge from it is shorter than
/// `OVER_RESOLVED` times its nominal spacing; of two neighbours only the
/// newer goes in one call (newest first), so the cloud thins by at most
/// one particle in a neighbourhood at a time and no hole opens. Boundary
/// and contact particles stay, so the domain and its area are kept.
///
/// The survivors keep their order; ids are renumbered to the new indices
/// (ids are indices throughout pfem), so a particle's id can change at an
/// adapted step. What a removed particle carried — its plastic strain,
/// lagged mean stress — goes with it: it lies in a rigid or quiet zone,
/// where neither changes.
pub fn coarsen(p: &mut Particles, tris: &[[u64; 3]], eta: &[f64]) -> Vec<bool> {
    if tris.is_empty() || eta.len() != tris.len() {
        return vec![true; p.len()];
    }
    let total: f64 = eta.iter().sum();
    let mut active = vec![false; eta.len()];
    let mut carried = 0.0;
    for e in ranked(eta, |_| true) {
        if carried >= ACTIVE_SHARE * total {
            break;
        }
        carried += eta[e];
        active[e] = true;
    }
    let n = p.len();
    let mut removable = vec![false; n];
    for t in tris {
        for &v in t {
            removable[v as usize] = true;
        }
    }
    for (t, _) in tris.iter().zip(&active).filter(|(_, &a)| a) {
        for &v in t {
            removable[v as usize] = false;
        }
    }
    for [a, b] in boundary_edges(tris) {
        removable[a as usize] = false;
        removable[b as usize] = false;
    }
    let edges: BTreeSet<(u64, u64)> = tris.iter().flat_map(|&t| sides(t)).collect();
    let mut neighbours: Vec<Vec<u64>> = vec![Vec::new(); n];
    for &(a, b) in &edges {
        let (ia, ib) = (a as usize, b as usize);
        let l = len(&p.pos, a, b);
        removable[ia] &= l < OVER_RESOLVED * p.spacing[ia];
        removable[ib] &= l < OVER_RESOLVED * p.spacing[ib];
        neighbours[ia].push(b);
        neighbours[ib].push(a);
    }
    let mut keep = vec![true; p.len()];
    let mut kept_for_neighbour = vec![false; n];
    for i in (0..n).rev() {
        if removable[i] && !kept_for_neighbour[i] {
            keep[i] = false;
            for &j in &neighbours[i] {
                kept_for_neighbour[j as usize] = true;
            }
        }
    }
    if keep.iter().any(|&k| !k) {
        p.retain_renumbered(&keep);
    }
    keep
}

/// Each particle's lumped mass on the mesh `tris`: a third of `ρ·A` of
/// every triangle round it, `ρ` the density of the body of the triangle's
/// first vertex (the body its element takes its material from). It is the
/// mass the step's inertia sees: T3 lumps in thirds, and T6's HRZ lumping
/// puts `f_v` at each vertex and `f_m` at each midside node
/// (`3·f_v + 3·f_m = 1`), whose velocity at the start of a step is the mean
/// of its edge's ends, so a vertex carries `f_v + 2·f_m/2 = 1/3` of the
/// momentum. Particles in no triangle (free) get 0.
pub fn lumped_masses(p: &Particles, tris: &[[u64; 3]], density: &[f64]) -> Vec<f64> {
    let mut mass = vec![0.0; p.len()];
    for t in tris {
        let [a, b, c] = t.map(|i| p.pos[i as usize]);
        let rho = density[p.body[t[0] as usize] as usize];
        let third = rho * crate::mesh::triangle_area(a, b, c) / 3.0;
        for &i in t {
            mass[i as usize] += third;
        }
    }
    mass
}

/// Each body's momentum `Σ mᵢ vᵢ` over its particles, `bodies` bodies.
pub fn momentum(p: &Particles, mass: &[f64], bodies: usize) -> Vec<[f64; 2]> {
    let mut out = vec![[0.0; 2]; bodies];
    for ((m, v), &b) in mass.iter().zip(&p.vel).zip(&p.body) {
        let o = &mut out[b as usize];
        o[0] += m * v[0];
        o[1] += m * v[1];
    }
    out
}

/// Restores each body's momentum to `target` after the cloud changed
/// (dynamic mode). A removed particle's momentum does not vanish with it:
/// its mass goes to the triangles that fill its place, and an inserted
/// particle takes mass from its neighbours. `before[i]` is particle `i`'s
/// lumped mass on the last mesh (0 for an inserted one), `after[i]` on the
/// new one. The particles whose mass changed (by more than 1e-12 of the
/// larger) are the ones the change touched; they share each body's deficit
/// as one velocity shift `Δv = (P_target − P)/Σ m_after`, which makes the
/// momentum exact to round-off and leaves the rest of the cloud as it was.
pub fn restore_momentum(p: &mut Particles, before: &[f64], after: &[f64], target: &[[f64; 2]]) {
    let now = momentum(p, after, target.len());
    let touched: Vec<bool> = before
        .iter()
        .zip(after)
        .map(|(&b, &a)| (a - b).abs() > 1e-12 * a.abs().max(b.abs()))
        .collect();
    let mut touched_mass = vec![0.0; target.len()];
    for ((&t, &m), &b) in touched.iter().zip(after).zip(&p.body) {
        if t {
            touched_mass[b as usize] += m;
        }
    }
    for i in 0..p.len() {
        let b = p.body[i] as usize;
        if touched[i] && touched_mass[b] > 0.0 {
            for c in 0..2 {
                p.vel[i][c] += (target[b][c] - now[b][c]) / touched_mass[b];
            }
        }
    }
}

/// Splits, at its midpoint, every boundary edge of `tris` (an edge of one
/// triangle) that a particle added since `first` encroaches on — lies
/// strictly inside the circle on that edge as diameter — and again the
/// halves, until none is encroached (Ruppert's rule for boundary
/// segments); `mids` holds the edges split so far and their midpoints.
/// Returns how many particles it added.
///
/// Without it an interior midpoint near the surface leaves a flat
/// boundary triangle, its apex close to a long surface edge, whose
/// circumradius fails the alpha test: the triangle is dropped and a notch
/// opens in the domain (on the Tresca footing with `share = 0.3` the area
/// fell by 1.7e-3 under the footing's corner and N_c by 22 %). A triangle
/// on an unencroached edge has its apex angle at most 90°, and the
/// particles already round it keep its circumcircle small. The midpoints
/// added here lie on their straight edges: the domain is unchanged. Edges
/// shorter than `h_min` are not split.
fn guard_boundary(
    p: &mut Particles,
    tris: &[[u64; 3]],
    mids: &mut BTreeMap<(u64, u64), u64>,
    first: usize,
    h_min: f64,
    jitter: f64,
    own_yardstick: bool,
) -> usize {
    let mut segments: Vec<(u64, u64)> = boundary_edges(tris)
        .into_iter()
        .map(|[a, b]| (a.min(b), a.max(b)))
        .collect();
    let interior: Vec<usize> = (first..p.len()).collect();
    if interior.is_empty() {
        return 0;
    }
    let pts: Vec<[f64; 2]> = interior.iter().map(|&i| p.pos[i]).collect();
    let tree: ImmutableKdTree<f64, 2> =
        ImmutableKdTree::new_from_slice(&pts).expect("adapt: kd-tree of the new particles");
    let mut added = 0;
    while !segments.is_empty() {
        // Segments split already (marked, or in the last round) give way
        // to their halves.
        let mut open = Vec::with_capacity(segments.len());
        let mut stack = segments;
        while let Some((a, b)) = stack.pop() {
            match mids.get(&(a, b)) {
                Some(&m) => {
                    stack.push((a.min(m), a.max(m)));
                    stack.push((m.min(b), m.max(b)));
                }
                None => open.push((a, b)),
            }
        }
        open.sort_unstable();
        let encroached: Vec<(u64, u64)> = open
            .into_iter()
            .filter(|&(a, b)| {
                let (pa, pb) = (p.pos[a as usize], p.pos[b as usize]);
                let l = len(&p.pos, a, b);
                let c = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
                l >= h_min
                    && tree
                        .query(&c)
                        .within::<SquaredEuclidean<f64>>(0.25 * l * l)
                        .execute()
                        .iter()
                        .any(|nn| {
                            let q = pts[nn.item as usize];
                            let (u, v) =
                                ([pa[0] - q[0], pa[1] - q[1]], [pb[0] - q[0], pb[1] - q[1]]);
                            u[0] * v[0] + u[1] * v[1] < -1e-12 * l * l
                        })
            })
            .collect();
        for &(a, b) in &encroached {
            mids.insert((a, b), split(p, a, b, h_min, jitter, own_yardstick));
            added += 1;
        }
        segments = encroached;
    }
    added
}

/// Adds a particle on the segment between particles `a` and `b`: at its
/// midpoint moved along it by up to `jitter·h` (`h` half its length, at
/// least `h_min`), with the mean of their velocity, lagged mean stress and
/// plastic strain, the body of `a`, and as its yardstick the smaller of
/// their spacings `s` — or, with `own_yardstick` (dynamic scenes), its own
/// spacing `h`, but no less than `s/2` and no more than `s` (see the
/// module docs). Returns its id.
fn split(p: &mut Particles, a: u64, b: u64, h_min: f64, jitter: f64, own_yardstick: bool) -> u64 {
    let (ia, ib) = (a as usize, b as usize);
    let l = len(&p.pos, a, b);
    let h = (0.5 * l).max(h_min);
    let parents = p.spacing[ia].min(p.spacing[ib]);
    let yardstick = if own_yardstick {
        h.clamp(0.5 * parents, parents)
    } else {
        parents
    };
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
    id.0
}

/// The three edges of triangle `t`, each as (lower id, higher id).
fn sides(t: [u64; 3]) -> [(u64, u64); 3] {
    [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])].map(|(a, b)| (a.min(b), a.max(b)))
}

/// The elements `keep` admits, largest indicator first (ties by index).
fn ranked(eta: &[f64], keep: impl Fn(usize) -> bool) -> Vec<usize> {
    let mut order: Vec<usize> = (0..eta.len()).filter(|&e| keep(e)).collect();
    order.sort_by(|&i, &j| eta[j].total_cmp(&eta[i]).then(i.cmp(&j)));
    order
}

/// Length of the segment between particles `a` and `b`.
fn len(pos: &[[f64; 2]], a: u64, b: u64) -> f64 {
    let (pa, pb) = (pos[a as usize], pos[b as usize]);
    (pb[0] - pa[0]).hypot(pb[1] - pa[1])
}

/// The error indicator of each element of `tris`: the jump of the plastic
/// dissipation density `d = D_e/A_e` across its edges,
/// `η_e = √A_e · Σ_f ½·|d_e − d_f|·L_ef` over the elements `f` that share
/// an edge of length `L_ef` with `e` (boundary edges add nothing).
///
/// It is zero inside a uniformly deforming zone and inside rigid blocks,
/// and large along the borders of the plastic zones (the velocity
/// discontinuities of a rigid-plastic mechanism, which a continuous field
/// can only smear over an element) and round the singular points (a
/// footing's corners, the fan's centre). `√A_e` weights it by the
/// element's size, like `h_e` in a residual estimator, so that refined
/// elements fall back in the ranking. On the Tresca footing
/// (configs/footing_tresca_adaptive.toml, h_min = 0.0005, share 0.5) the
/// jump reaches +0.125 % with 1,490 particles and +0.048 % with 2,736;
/// `D_e` itself as the indicator +0.16 % with 1,992 and +0.077 % with
/// 3,799 (BENCHMARKS.md "Adaptive resolution").
pub fn indicator(pos: &[[f64; 2]], tris: &[[u64; 3]], dissipation: &[f64]) -> Vec<f64> {
    let area = |t: [u64; 3]| {
        let (a, b, c) = (pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]);
        0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs()
    };
    let areas: Vec<f64> = tris.iter().map(|&t| area(t)).collect();
    let density: Vec<f64> = dissipation.iter().zip(&areas).map(|(d, a)| d / a).collect();
    let mut shared: BTreeMap<(u64, u64), Vec<usize>> = BTreeMap::new();
    for (e, &t) in tris.iter().enumerate() {
        for edge in sides(t) {
            shared.entry(edge).or_default().push(e);
        }
    }
    let mut eta = vec![0.0; tris.len()];
    for (&(a, b), es) in &shared {
        if let [e, f] = es[..] {
            let jump = 0.5 * (density[e] - density[f]).abs() * len(pos, a, b);
            eta[e] += jump;
            eta[f] += jump;
        }
    }
    for (x, a) in eta.iter_mut().zip(&areas) {
        *x *= a.sqrt();
    }
    eta
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit square as two triangles, counter-clockwise.
    fn square() -> (Vec<[f64; 2]>, Vec<[u64; 3]>) {
        let pos = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        (pos, vec![[0, 1, 2], [0, 2, 3]])
    }

    #[test]
    fn indicator_is_zero_for_uniform_density_and_the_weighted_jump_otherwise() {
        let (pos, tris) = square();
        assert_eq!(indicator(&pos, &tris, &[0.5, 0.5]), vec![0.0, 0.0]);
        // Densities 2 and 0.5 (areas 1/2): jump 1.5 across the diagonal √2,
        // half of it to each side, weighted by √(1/2).
        let eta = indicator(&pos, &tris, &[1.0, 0.25]);
        let want = 0.5 * 1.5 * 2f64.sqrt() * 0.5f64.sqrt();
        for x in eta {
            assert!((x - want).abs() < 1e-15 * want, "{x} vs {want}");
        }
    }

    fn particles(pos: &[[f64; 2]]) -> Particles {
        let mut p = Particles::new();
        for (i, &x) in pos.iter().enumerate() {
            p.push(ParticleId(i as u64), x, [0.0; 2], 0, 1.0);
        }
        p
    }

    #[test]
    fn a_new_particles_yardstick_lies_between_half_its_parents_and_theirs() {
        // Parents of spacing 0.01 at distance `l`: the yardstick of the
        // midpoint in a dynamic scene is l/2 clamped to [0.005, 0.01]; in a
        // quasi-static one it is the parents' 0.01.
        for (l, want) in [(0.01, 0.005), (0.014, 0.007), (0.03, 0.01), (0.004, 0.005)] {
            for (own, want) in [(true, want), (false, 0.01)] {
                let mut p = particles(&[[0.0, 0.0], [l, 0.0]]);
                p.spacing = vec![0.01, 0.01];
                let id = split(&mut p, 0, 1, 1e-4, 0.0, own);
                let got = p.spacing[id as usize];
                assert!(
                    (got - want).abs() < 1e-15,
                    "l = {l}, own = {own}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn a_new_particle_near_the_boundary_splits_the_edge_it_encroaches_on() {
        let (mut pos, tris) = square();
        // Inside the circle on the bottom edge as diameter, outside those
        // on its halves.
        pos.push([0.5, 0.1]);
        let mut p = particles(&pos);
        let mut mids = BTreeMap::new();
        assert_eq!(
            guard_boundary(&mut p, &tris, &mut mids, 4, 1e-3, 0.0, false),
            1
        );
        assert_eq!(p.pos[5], [0.5, 0.0]);
        assert_eq!(mids.get(&(0, 1)), Some(&5));
        // Far from every boundary edge: nothing to split.
        let (mut pos, tris) = square();
        pos.push([0.5, 0.5]);
        let mut p = particles(&pos);
        assert_eq!(
            guard_boundary(&mut p, &tris, &mut BTreeMap::new(), 4, 1e-3, 0.0, false),
            0
        );
        assert_eq!(p.len(), 5);
    }

    #[test]
    fn splitting_repeats_on_the_halves_until_none_is_encroached() {
        let (mut pos, tris) = square();
        // 0.05 above the bottom edge at x = 0.3: inside the circles on
        // [0, 1], [0, 0.5], [0.25, 0.5] and [0.25, 0.375] (centre 0.3125,
        // radius 0.0625, distance 0.052), outside those on the halves of
        // the last (radius 0.031, distances 0.053 and 0.066).
        pos.push([0.3, 0.05]);
        let mut p = particles(&pos);
        let mut mids = BTreeMap::new();
        let added = guard_boundary(&mut p, &tris, &mut mids, 4, 1e-3, 0.0, false);
        assert_eq!(added, 4, "{:?}", &p.pos[5..]);
        let want = [[0.5, 0.0], [0.25, 0.0], [0.375, 0.0], [0.3125, 0.0]];
        assert_eq!(&p.pos[5..], &want);
    }

    /// A 9 × 9 lattice of spacing 0.25 on [0, 2]², two triangles a cell,
    /// every particle's nominal spacing `h`.
    fn lattice(h: f64) -> (Particles, Vec<[u64; 3]>) {
        let mut pos = Vec::new();
        for j in 0..9 {
            for i in 0..9 {
                pos.push([0.25 * i as f64, 0.25 * j as f64]);
            }
        }
        let mut p = particles(&pos);
        p.spacing.iter_mut().for_each(|s| *s = h);
        let mut tris = Vec::new();
        for j in 0..8u64 {
            for i in 0..8u64 {
                let a = 9 * j + i;
                tris.push([a, a + 1, a + 10]);
                tris.push([a, a + 10, a + 9]);
            }
        }
        (p, tris)
    }

    #[test]
    fn coarsening_thins_quiet_over_resolved_interior_particles_only() {
        let (mut p, tris) = lattice(1.0);
        let before = p.pos.clone();
        // The elements left of x = 0.5 are active, the rest quiet.
        let eta: Vec<f64> = tris
            .iter()
            .map(|t| {
                if before[t[0] as usize][0] < 0.5 {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        let removed = coarsen(&mut p, &tris, &eta).iter().filter(|&&k| !k).count();
        assert!(removed > 0);
        assert_eq!(p.len(), 81 - removed);
        assert!(p.id.iter().enumerate().all(|(k, id)| id.0 == k as u64));
        let gone: Vec<[f64; 2]> = before
            .iter()
            .filter(|x| !p.pos.contains(x))
            .copied()
            .collect();
        assert_eq!(gone.len(), removed);
        for g in &gone {
            // Interior, and no element round it active (x ≥ 0.75).
            assert!(
                g[0] >= 0.75 && g[0] < 2.0 && g[1] > 0.0 && g[1] < 2.0,
                "{g:?}"
            );
        }
        // No two removed particles were neighbours (edges of the lattice
        // and its diagonals).
        for a in &gone {
            for b in &gone {
                let (dx, dy) = ((a[0] - b[0]).abs(), (a[1] - b[1]).abs());
                assert!(a == b || dx > 0.3 || dy > 0.3, "{a:?} and {b:?}");
            }
        }
    }

    #[test]
    fn coarsening_keeps_a_cloud_at_its_nominal_spacing() {
        let (mut p, tris) = lattice(0.25);
        let eta = vec![0.0; tris.len() - 1]
            .into_iter()
            .chain([1.0])
            .collect::<Vec<_>>();
        assert!(coarsen(&mut p, &tris, &eta).iter().all(|&k| k));
        assert_eq!(p.len(), 81);
    }

    #[test]
    fn lumped_masses_share_each_triangle_in_thirds() {
        let (p, tris) = lattice(1.0);
        let mass = lumped_masses(&p, &tris, &[2.0]);
        let total: f64 = mass.iter().sum();
        assert!((total - 2.0 * 4.0).abs() < 1e-14, "{total}");
        // An interior vertex of this lattice is in six triangles of area 1/32.
        assert!((mass[40] - 2.0 * 6.0 / 32.0 / 3.0).abs() < 1e-15);
        // A corner with one triangle, one with two.
        assert!((mass[0] - 2.0 * 2.0 / 32.0 / 3.0).abs() < 1e-15);
        assert!((mass[8] - 2.0 / 32.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn removal_keeps_the_momentum_and_moves_only_the_neighbours() {
        let (mut p, tris) = lattice(1.0);
        for (v, x) in p.vel.iter_mut().zip(&p.pos) {
            *v = [(3.0 * x[0]).sin() + x[1].powi(3), x[0] * (2.0 * x[1]).cos()];
        }
        let mass = lumped_masses(&p, &tris, &[2.0]);
        let target = momentum(&p, &mass, 1);
        // Remove the particle at (1, 1) and fill its hexagon with a fan
        // from its right neighbour.
        let gone = 40u64;
        let mut new_tris: Vec<[u64; 3]> = tris
            .iter()
            .filter(|t| !t.contains(&gone))
            .copied()
            .collect();
        new_tris.extend([[41, 50, 49], [41, 49, 39], [41, 39, 30], [41, 30, 31]]);
        let renumber = |i: u64| if i > gone { i - 1 } else { i };
        let new_tris: Vec<[u64; 3]> = new_tris.iter().map(|t| t.map(renumber)).collect();
        let keep: Vec<bool> = (0..81).map(|i| i != gone).collect();
        p.retain_renumbered(&keep);
        let before: Vec<f64> = mass
            .iter()
            .zip(&keep)
            .filter_map(|(&m, &k)| k.then_some(m))
            .collect();
        let after = lumped_masses(&p, &new_tris, &[2.0]);
        let lost = momentum(&p, &after, 1)[0];
        let deficit = [lost[0] - target[0][0], lost[1] - target[0][1]];
        assert!(
            deficit[0].hypot(deficit[1]) > 1e-4,
            "nothing to restore: {deficit:?}"
        );
        let vel = p.vel.clone();
        restore_momentum(&mut p, &before, &after, &target);
        let now = momentum(&p, &after, 1)[0];
        for c in 0..2 {
            assert!(
                (now[c] - target[0][c]).abs() < 1e-14,
                "{now:?} vs {target:?}"
            );
        }
        // Only the six neighbours of the removed particle moved.
        let neighbours = [39, 41, 30, 31, 49, 50].map(|i| renumber(i) as usize);
        for (i, (a, b)) in vel.iter().zip(&p.vel).enumerate() {
            assert_eq!(a != b, neighbours.contains(&i), "particle {i}");
        }
    }
}
