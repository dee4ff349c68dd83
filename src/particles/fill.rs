//! Deterministic initial fill of deformable bodies.
//!
//! Per body, in this order (which is also the id order):
//! 1. **boundary**: for every edge between two corners of the
//!    counter-clockwise polygon ([`corners`]: a vertex on a straight edge is
//!    none), its start corner, then the points subdividing it. Rigid-body vertices (and the
//!    vertices of bodies filled before) lying on the edge (within
//!    `1e-9·size`) are feature points: they are inserted exactly
//!    and the edge is subdivided between them. A segment of length `L` gets
//!    `n = ceil(∫ds/h)` sub-segments, the points placed where the cumulative
//!    integral `∫ds/h` reaches `k/n` of its total;
//! 2. **interior**: nested aligned triangular lattices, level `l` with spacing
//!    `h_l = spacing/2^l` and points `o + i·(h_l, 0) + j·(h_l/2, −h_l·√3/2)`,
//!    `o` the top-left vertex (max y, then min x). A level-`l` point that is
//!    not a level-`(l−1)` point (`i` and `j` not both even) is kept iff
//!    `l ≤ l_req(x)` ([`required_level`]); any lattice point is kept only if
//!    it lies inside at depth `≥ 0.5·h(x)`. Order: level, then `j`, then `i`.
//!
//! With `mesh.fill = "poisson"` the interior is instead a random cloud:
//! Bridson's Poisson-disk sampling of the body's bounding box (seeded by
//! `mesh.seed` and the body's index, no two points closer than
//! [`POISSON_RADIUS`]·h), kept where it lies inside at depth `≥ 0.5·h`, in
//! the sampler's order. The boundary is filled as for the lattice.
//!
//! Bodies may share an edge (layers). A point of a shared edge is one
//! particle, of the body filled first (the lower index): a later body takes
//! the earlier bodies' vertices as feature points of its edges, like the
//! rigid vertices, and leaves out every boundary point that lies on an
//! earlier body's outline (within `1e-9·size`). Two copies of an interface
//! point a jitter apart would make the triangulation there depend on how
//! the cloud is split into parts.
//!
//! Then every particle except polygon vertices and feature points is moved by
//! `mesh.jitter·h(x)` in a direction hashed from its id (splitmix64): interior
//! particles in that direction, boundary particles by its component along
//! their edge, so that they stay on the boundary.

use super::{level_for, local_spacing, min_spacing, ParticleId, Particles, MAX_LEVEL};
use crate::scene::{Body, Fill, Point, Scene};
use std::ops::ControlFlow;

/// Relative tolerance (× body size) for a rigid vertex to lie on an edge.
const FEATURE_TOL: f64 = 1e-9;

/// How a generated particle is jittered.
#[derive(Debug, Clone, Copy)]
enum Kind {
    /// Polygon vertex or feature point: never moved.
    Fixed,
    /// On an edge with this unit tangent: moved along it.
    Edge([f64; 2]),
    /// Interior: moved in the hashed direction.
    Interior,
}

/// A particle position before jitter.
#[derive(Debug, Clone, Copy)]
struct Seed {
    pos: Point,
    kind: Kind,
}

/// Fills every deformable body of `scene` with particles (see the module docs).
///
/// Deterministic: the same scene always gives the same particles, ids
/// `0..N` in body order. Bodies that fail [`is_fillable`] get no particles;
/// call it on validated scenes ([`Scene::validate`]).
pub fn fill_bodies(scene: &Scene) -> Particles {
    let mut features: Vec<Point> = scene
        .rigid_bodies
        .iter()
        .flat_map(|r| r.shape.vertices())
        .collect();
    let mut out = Particles::new();
    // Outlines of the bodies filled so far: a later body leaves out its
    // boundary points on them, which the earlier body already has.
    let mut filled: Vec<Vec<Point>> = Vec::new();
    for (b, body) in scene.bodies.iter().enumerate() {
        if !is_fillable(body) {
            continue;
        }
        let tol = FEATURE_TOL * body.shape.size();
        let mut seeds = boundary_seeds(body, &features);
        seeds.retain(|s| !filled.iter().any(|o| on_outline(o, s.pos, tol)));
        let outline = body.shape.vertices();
        features.extend(corners(&outline, tol));
        filled.push(outline);
        let mut interior = |p| {
            seeds.push(Seed {
                pos: p,
                kind: Kind::Interior,
            });
            ControlFlow::Continue(())
        };
        let _ = match scene.mesh.fill {
            Fill::Lattice => for_each_interior(body, interior),
            Fill::Poisson => for_each_poisson(body, scene.mesh.seed ^ b as u64, &mut interior),
        };
        for s in seeds {
            let id = ParticleId(out.len() as u64);
            let pos = jittered(s, id, local_spacing(body, s.pos), scene.mesh.jitter);
            out.push(id, pos, body.velocity, b as u32, local_spacing(body, pos));
        }
    }
    out
}

/// Whether the fill can handle `body`: finite positive spacings, finite
/// non-negative gradings and radii, a polygonal shape with ≥ 3 vertices.
pub fn is_fillable(body: &Body) -> bool {
    let pos = |x: f64| x.is_finite() && x > 0.0;
    let zones_ok = body.refine.iter().all(|z| {
        pos(z.spacing)
            && z.grading.is_finite()
            && z.grading >= 0.0
            && z.radius.is_finite()
            && z.center.iter().all(|c| c.is_finite())
    });
    let verts = body.shape.vertices();
    pos(body.spacing)
        && zones_ok
        && verts.len() >= 3
        && verts.iter().flatten().all(|c| c.is_finite())
}

/// Whether the interior lattice of `body` has at least one particle (a body
/// without one is empty: its spacing is too coarse for its shape).
pub fn has_interior_particles(body: &Body) -> bool {
    is_fillable(body) && for_each_interior(body, |_| ControlFlow::Break(())).is_break()
}

/// The corners of the closed polygon `v`: its vertices less those that lie
/// within `tol` of the straight segment between their neighbours. A
/// vertex in the middle of a straight edge is no corner of the body, so it
/// gets no particle of its own: the spacing alone places the edge's
/// particles however many points the outline was drawn with.
pub fn corners(v: &[Point], tol: f64) -> Vec<Point> {
    let n = v.len();
    if n <= 3 {
        return v.to_vec();
    }
    (0..n)
        .filter(|&k| {
            let (a, p, b) = (v[(k + n - 1) % n], v[k], v[(k + 1) % n]);
            let (t, _, d) = crate::geometry::segment_closest(a, b, p);
            !(d <= tol && t > 0.0 && t < 1.0)
        })
        .map(|k| v[k])
        .collect()
}

/// Whether `p` lies within `tol` of the closed polygon `outline`'s edges.
fn on_outline(outline: &[Point], p: Point, tol: f64) -> bool {
    (0..outline.len()).any(|k| {
        let (a, b) = (outline[k], outline[(k + 1) % outline.len()]);
        crate::geometry::segment_closest(a, b, p).2 <= tol
    })
}

/// Boundary seeds of `body`: vertices, feature points and edge subdivisions.
fn boundary_seeds(body: &Body, features: &[Point]) -> Vec<Seed> {
    let size = body.shape.size();
    let v = corners(&body.shape.vertices(), FEATURE_TOL * size);
    let hmin = min_spacing(body);
    let mut seeds = Vec::new();
    for k in 0..v.len() {
        let (a, b) = (v[k], v[(k + 1) % v.len()]);
        let nodes = edge_nodes(a, b, features, FEATURE_TOL * size);
        for w in nodes.windows(2) {
            seeds.push(Seed {
                pos: w[0],
                kind: Kind::Fixed,
            });
            seeds.extend(subdivide(body, w[0], w[1], hmin));
        }
    }
    seeds
}

/// The fixed points of edge `a–b`: `a`, the feature points strictly inside the
/// edge (within `tol` of it) sorted along it, then `b`.
fn edge_nodes(a: Point, b: Point, features: &[Point], tol: f64) -> Vec<Point> {
    let len = (b[0] - a[0]).hypot(b[1] - a[1]);
    let mut on: Vec<(f64, Point)> = features
        .iter()
        .filter_map(|&f| {
            let (t, _, d) = crate::geometry::segment_closest(a, b, f);
            (d <= tol && t * len > tol && (1.0 - t) * len > tol).then_some((t, f))
        })
        .collect();
    on.sort_by(|x, y| x.0.total_cmp(&y.0));
    on.dedup_by(|x, y| (x.0 - y.0).abs() * len <= tol);
    let mut nodes = Vec::with_capacity(on.len() + 2);
    nodes.push(a);
    nodes.extend(on.into_iter().map(|(_, f)| f));
    nodes.push(b);
    nodes
}

/// Points strictly between `p` and `q` spaced by `h(x)`: `n = ceil(∫ds/h)`
/// pieces of equal `∫ds/h` (trapezoid rule on samples finer than `hmin/8`).
fn subdivide(body: &Body, p: Point, q: Point, hmin: f64) -> Vec<Seed> {
    let e = [q[0] - p[0], q[1] - p[1]];
    let len = e[0].hypot(e[1]);
    if len <= 0.0 || !len.is_finite() {
        return Vec::new();
    }
    let tangent = [e[0] / len, e[1] / len];
    let at = |t: f64| [p[0] + t * e[0], p[1] + t * e[1]];
    let m = ((8.0 * len / hmin).ceil() as usize).clamp(8, 1 << 20);
    let inv_h: Vec<f64> = (0..=m)
        .map(|s| 1.0 / local_spacing(body, at(s as f64 / m as f64)))
        .collect();
    let ds = len / m as f64;
    let mut cum = Vec::with_capacity(m + 1);
    cum.push(0.0);
    for s in 0..m {
        cum.push(cum[s] + 0.5 * ds * (inv_h[s] + inv_h[s + 1]));
    }
    let total = cum[m];
    let n = ((total - 1e-9).ceil() as usize).max(1);
    let mut out = Vec::with_capacity(n - 1);
    let mut s = 0;
    for k in 1..n {
        let target = total * k as f64 / n as f64;
        while s + 1 < m && cum[s + 1] < target {
            s += 1;
        }
        let span = cum[s + 1] - cum[s];
        let frac = if span > 0.0 {
            (target - cum[s]) / span
        } else {
            0.0
        };
        out.push(Seed {
            pos: at((s as f64 + frac.clamp(0.0, 1.0)) / m as f64),
            kind: Kind::Edge(tangent),
        });
    }
    out
}

/// Calls `f` on every interior lattice particle of `body` in id order
/// (level, `j`, `i`), stopping early when `f` breaks.
fn for_each_interior(body: &Body, mut f: impl FnMut(Point) -> ControlFlow<()>) -> ControlFlow<()> {
    let Some(origin) = top_left(&body.shape.vertices()) else {
        return ControlFlow::Continue(());
    };
    let top = level_for(body.spacing, min_spacing(body)).min(MAX_LEVEL);
    for l in 0..=top {
        let hl = body.spacing / f64::from(1u32 << l);
        let boxes = level_boxes(body, l);
        let lattice = Lattice { origin, h: hl };
        lattice.visit(&boxes, |i, j, p| {
            if l > 0 && i % 2 == 0 && j % 2 == 0 {
                return ControlFlow::Continue(());
            }
            let h = local_spacing(body, p);
            if l > 0 && level_for(body.spacing, h) < l {
                return ControlFlow::Continue(());
            }
            if body.shape.project(p).distance <= -0.5 * h * (1.0 - 1e-9) {
                f(p)
            } else {
                ControlFlow::Continue(())
            }
        })?;
    }
    ControlFlow::Continue(())
}

/// Smallest distance between two particles of the random fill, × spacing.
/// Bridson's sampler (30 candidates per point) packs about 0.61 points per
/// r², so r = 0.725·h gives the lattice's density of 2/(√3·h²) = 1.155/h²
/// (measured on the footing's body at h = 0.1: 2,184–2,225 particles over
/// four seeds against the lattice's 2,203; the test
/// `poisson_fill_has_the_lattice_density`).
pub const POISSON_RADIUS: f64 = 0.725;

/// Calls `f` on every interior particle of the random fill of `body` (one
/// spacing: `body.spacing`) in the sampler's order, stopping early when `f`
/// breaks.
fn for_each_poisson(
    body: &Body,
    seed: u64,
    mut f: impl FnMut(Point) -> ControlFlow<()>,
) -> ControlFlow<()> {
    let h = body.spacing;
    let (lo, hi) = body.shape.bbox();
    let mut sampler = fast_poisson::Poisson2D::new();
    sampler
        .with_dimensions([hi[0] - lo[0], hi[1] - lo[1]], POISSON_RADIUS * h)
        .with_seed(splitmix64(seed));
    for q in sampler.iter() {
        let p = [lo[0] + q[0], lo[1] + q[1]];
        if body.shape.project(p).distance <= -0.5 * h * (1.0 - 1e-9) {
            f(p)?;
        }
    }
    ControlFlow::Continue(())
}

/// An upper bound, in O(levels × zones), of the lattice points and rows
/// [`for_each_interior`] visits for `body` (it scans boxes, not the shape:
/// a sliver polygon scans its whole bounding box). Infinite when a spacing
/// is not positive and finite.
pub fn scan_estimate(body: &Body) -> f64 {
    if !is_fillable(body) {
        return f64::INFINITY;
    }
    let top = level_for(body.spacing, min_spacing(body)).min(MAX_LEVEL);
    let mut n = 0.0;
    for l in 0..=top {
        let hl = body.spacing / f64::from(1u32 << l);
        let dy = hl * 3f64.sqrt() / 2.0;
        let boxes = level_boxes(body, l);
        let (mut ylo, mut yhi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (lo, hi) in &boxes {
            n += ((hi[0] - lo[0]) / hl + 2.0) * ((hi[1] - lo[1]) / dy + 2.0);
            ylo = ylo.min(lo[1]);
            yhi = yhi.max(hi[1]);
        }
        if !boxes.is_empty() {
            n += ((yhi - ylo) / dy + 2.0) * boxes.len() as f64;
        }
    }
    n
}

/// Top-left vertex: largest y, then smallest x.
fn top_left(v: &[Point]) -> Option<Point> {
    v.iter().copied().reduce(|best, p| {
        if p[1] > best[1] || (p[1] == best[1] && p[0] < best[0]) {
            p
        } else {
            best
        }
    })
}

/// An axis-aligned box `(min, max)`.
type Aabb = ([f64; 2], [f64; 2]);

/// Boxes covering every point where level `l` may be needed: the body's
/// bounding box for level 0; for `l ≥ 1`, each zone's box expanded to the
/// distance at which its spacing reaches `h_{l−1}`, clipped to the body's box.
fn level_boxes(body: &Body, l: u32) -> Vec<Aabb> {
    let (lo, hi) = body.shape.bbox();
    if l == 0 {
        return vec![(lo, hi)];
    }
    let coarser = body.spacing / f64::from(1u32 << (l - 1));
    body.refine
        .iter()
        .filter(|z| z.spacing < coarser)
        .filter_map(|z| {
            let reach = if z.grading > 0.0 {
                z.radius.max(0.0) + (coarser - z.spacing) / z.grading
            } else {
                f64::INFINITY
            };
            let bmin = [
                (z.center[0] - reach).max(lo[0]),
                (z.center[1] - reach).max(lo[1]),
            ];
            let bmax = [
                (z.center[0] + reach).min(hi[0]),
                (z.center[1] + reach).min(hi[1]),
            ];
            (bmin[0] <= bmax[0] && bmin[1] <= bmax[1]).then_some((bmin, bmax))
        })
        .collect()
}

/// One triangular lattice: `origin + i·(h, 0) + j·(h/2, −h·√3/2)`.
struct Lattice {
    origin: Point,
    h: f64,
}

impl Lattice {
    /// Row step `h·√3/2`.
    fn dy(&self) -> f64 {
        self.h * 3f64.sqrt() / 2.0
    }

    /// Visits the lattice points inside the union of `boxes` once each, by
    /// increasing `j` then `i`.
    fn visit(
        &self,
        boxes: &[Aabb],
        mut f: impl FnMut(i64, i64, Point) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let dy = self.dy();
        let (o, h) = (self.origin, self.h);
        let rows = |b: &Aabb| {
            let j0 = ((o[1] - b.1[1]) / dy).ceil();
            let j1 = ((o[1] - b.0[1]) / dy).floor();
            (j0 as i64, j1 as i64)
        };
        let (jlo, jhi) = boxes
            .iter()
            .map(rows)
            .fold((i64::MAX, i64::MIN), |a, r| (a.0.min(r.0), a.1.max(r.1)));
        for j in jlo..=jhi {
            let y = o[1] - j as f64 * dy;
            let xoff = o[0] + j as f64 * h / 2.0;
            for (i0, i1) in self.row_intervals(boxes, y, xoff) {
                for i in i0..=i1 {
                    f(i, j, [xoff + i as f64 * h, y])?;
                }
            }
        }
        ControlFlow::Continue(())
    }

    /// Merged, sorted `i` ranges of row `y` (x offset `xoff`) inside `boxes`.
    fn row_intervals(&self, boxes: &[Aabb], y: f64, xoff: f64) -> Vec<(i64, i64)> {
        let mut iv: Vec<(i64, i64)> = boxes
            .iter()
            .filter(|b| y >= b.0[1] && y <= b.1[1])
            .map(|b| {
                let i0 = ((b.0[0] - xoff) / self.h).ceil() as i64;
                let i1 = ((b.1[0] - xoff) / self.h).floor() as i64;
                (i0, i1)
            })
            .filter(|r| r.0 <= r.1)
            .collect();
        iv.sort_unstable();
        let mut merged: Vec<(i64, i64)> = Vec::with_capacity(iv.len());
        for r in iv {
            match merged.last_mut() {
                Some(last) if r.0 <= last.1 + 1 => last.1 = last.1.max(r.1),
                _ => merged.push(r),
            }
        }
        merged
    }
}

/// splitmix64 of `x`: a well-mixed 64-bit hash.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The direction of particle `id`'s jitter: an angle in [0, 2π) hashed
/// from its id.
pub fn jitter_angle(id: ParticleId) -> f64 {
    (splitmix64(id.0) >> 11) as f64 * (1.0 / (1u64 << 53) as f64) * std::f64::consts::TAU
}

/// The position of seed `s` after its deterministic jitter of size
/// `jitter·h` in the direction hashed from `id` ([`jitter_angle`]).
fn jittered(s: Seed, id: ParticleId, h: f64, jitter: f64) -> Point {
    let (sin, cos) = jitter_angle(id).sin_cos();
    let a = jitter * h;
    let p = s.pos;
    match s.kind {
        Kind::Fixed => p,
        Kind::Edge(t) => [p[0] + a * cos * t[0], p[1] + a * cos * t[1]],
        Kind::Interior => [p[0] + a * cos, p[1] + a * sin],
    }
}
