//! Insertion: a particle at the midpoint of every marked edge, and the
//! boundary guard that splits the boundary edges the new particles
//! encroach on (docs/design.md §11, items 3 and 5).

use super::{len, transfer};
use crate::particles::{jitter_angle, ParticleId, Particles};
use crate::remesh::boundary_edges;
use crate::scene::Adapt;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::collections::{BTreeMap, BTreeSet};

/// Adds a particle at the midpoint of each of the marked `edges` of the
/// mesh `tris` ([`super::Marking`]), in their order, up to
/// `adapt.max_particles`, and at the midpoints of the boundary edges the
/// new particles encroach on ([`guard_boundary`], not counted against the
/// budget: at most a few per boundary edge); returns how many it added.
/// `own_yardstick` as in [`transfer::insert`].
pub fn refine(
    p: &mut Particles,
    tris: &[[u64; 3]],
    edges: BTreeSet<(u64, u64)>,
    adapt: &Adapt,
    jitter: f64,
    own_yardstick: bool,
) -> usize {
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
    marked + guards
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
/// opens in the domain (docs/design.md §11, item 5). A triangle on an
/// unencroached edge has its apex angle at most 90°, and the particles
/// already round it keep its circumcircle small. The midpoints added here
/// lie on their straight edges: the domain is unchanged. Edges shorter
/// than `h_min` are not split.
pub(super) fn guard_boundary(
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
/// least `h_min`) by an amount hashed from its id, carrying what
/// [`transfer::insert`] gives it. Returns its id.
pub(super) fn split(
    p: &mut Particles,
    a: u64,
    b: u64,
    h_min: f64,
    jitter: f64,
    own_yardstick: bool,
) -> u64 {
    let (ia, ib) = (a as usize, b as usize);
    let l = len(&p.pos, a, b);
    let h = (0.5 * l).max(h_min);
    let id = ParticleId(p.len() as u64);
    let m = [
        0.5 * (p.pos[ia][0] + p.pos[ib][0]),
        0.5 * (p.pos[ia][1] + p.pos[ib][1]),
    ];
    let t = [
        (p.pos[ib][0] - p.pos[ia][0]) / l,
        (p.pos[ib][1] - p.pos[ia][1]) / l,
    ];
    let shift = jitter * h * jitter_angle(id).cos();
    let pos = [m[0] + shift * t[0], m[1] + shift * t[1]];
    transfer::insert(p, id, pos, (a, b), h, own_yardstick);
    id.0
}
