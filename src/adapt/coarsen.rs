//! Coarsening: the particles the mechanism has left — interior, in quiet
//! elements, in a cloud finer than their nominal spacing — are removed and
//! the rest renumbered (docs/design.md §11, item 8).

use super::mark::ranked;
use super::{len, sides};
use crate::particles::Particles;
use crate::remesh::boundary_edges;
use std::collections::BTreeSet;

/// The elements with the largest indicator that together carry this share
/// of it are active; the others — together at most 1 % of the indicator:
/// rigid blocks, zones the mechanism has left — are quiet.
pub const ACTIVE_SHARE: f64 = 0.99;

/// A removable particle's edges are all shorter than this share of its
/// nominal spacing: the cloud round it is finer than the one the scene
/// asked for, and the triangles that fill its place stay within the
/// alpha test's reach.
pub const OVER_RESOLVED: f64 = 0.75;

/// Which particles of `tris` (the mesh the indicator `eta` was computed
/// on, whose ids are the first of the `n` particles) the mechanism has
/// left in this solve: every element round them is quiet (outside the
/// [`ACTIVE_SHARE`] of the indicator). A particle in no element is not
/// (nothing has looked at it).
pub fn quiet(n: usize, tris: &[[u64; 3]], eta: &[f64]) -> Vec<bool> {
    let mut quiet = vec![false; n];
    if tris.is_empty() || eta.len() != tris.len() {
        return quiet;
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
    for t in tris {
        for &v in t {
            quiet[v as usize] = true;
        }
    }
    for (t, _) in tris.iter().zip(&active).filter(|(_, &a)| a) {
        for &v in t {
            quiet[v as usize] = false;
        }
    }
    quiet
}

/// Removes the particles the mechanism no longer needs and renumbers the
/// rest; returns which of the particles it was given it kept. A particle
/// of `tris` (the mesh the indicator `eta` was computed on, whose ids are
/// the first particles') goes when it is interior (on no boundary edge),
/// [`quiet`] in this solve and quiet in the final solve of the last
/// adapted step ([`Particles::quiet`], true where none has looked: the
/// mechanism has left it at two looks running, so a transient one — a
/// step whose flow gathers for a moment in a few elements — takes no
/// resolution away from where the flow returns), it is not among the
/// first `judged` particles (those this adapted step's first coarsening
/// has judged already, which stay: see `adapt_step`), and
/// every edge from it is shorter than [`OVER_RESOLVED`] times its nominal
/// spacing; of two neighbours only the
/// newer goes in one call (newest first), so the cloud thins by at most
/// one particle in a neighbourhood at a time and no hole opens. Boundary
/// and contact particles stay, so the domain and its area are kept.
///
/// The survivors keep their order; ids are renumbered to the new indices
/// (ids are indices throughout pfem), so a particle's id can change at an
/// adapted step. What a removed particle carried — its plastic strain,
/// lagged mean stress — goes with it: it lies in a rigid or quiet zone,
/// where neither changes.
pub fn coarsen(p: &mut Particles, tris: &[[u64; 3]], eta: &[f64], judged: usize) -> Vec<bool> {
    if tris.is_empty() || eta.len() != tris.len() {
        return vec![true; p.len()];
    }
    let n = p.len();
    let mut removable = quiet(n, tris, eta);
    for (r, &before) in removable.iter_mut().zip(&p.quiet) {
        *r &= before;
    }
    for r in removable.iter_mut().take(judged) {
        *r = false;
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
