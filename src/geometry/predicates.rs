//! Predicates on outlines, for telling a valid scene from an invalid one:
//! whether a polygon is simple, how deep one shape reaches into another,
//! how much area two polygons have in common.

use super::{crossing_inside, segment_closest, segments_intersect, signed_area, Point, Shape};

/// Whether all points lie on one line (to within `1e-12·size²` in twice the
/// triangle area they span with the first point and the farthest one).
/// `v` must not be empty.
pub fn collinear(v: &[Point]) -> bool {
    let d2 = |p: Point| (p[0] - v[0][0]).powi(2) + (p[1] - v[0][1]).powi(2);
    let far = v
        .iter()
        .copied()
        .fold(v[0], |a, p| if d2(p) > d2(a) { p } else { a });
    let size2 = d2(far);
    let orient = |p: Point| {
        ((far[0] - v[0][0]) * (p[1] - v[0][1]) - (far[1] - v[0][1]) * (p[0] - v[0][0])).abs()
    };
    v.iter().all(|&p| orient(p) <= 1e-12 * size2)
}

/// The first vertex `k` of a closed polygon equal to the next one
/// (`k + 1`, or `0` after the last).
pub fn repeated_vertex(v: &[Point]) -> Option<usize> {
    let n = v.len();
    (0..n).find(|&k| v[k] == v[(k + 1) % n])
}

/// The first pair of edges of a polygon that cross: non-adjacent edges that
/// share a point, or adjacent edges that fold back onto each other.
pub fn crossing_edges(v: &[Point]) -> Option<(usize, usize)> {
    let n = v.len();
    let edge = |i: usize| (v[i], v[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = edge(i);
        let (_, c) = edge((i + 1) % n);
        let (e1, e2) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
        let cross = e1[0] * e2[1] - e1[1] * e2[0];
        if cross == 0.0 && e1[0] * e2[0] + e1[1] * e2[1] < 0.0 {
            return Some((i, (i + 1) % n));
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (c, d) = edge(j);
            if segments_intersect(a, b, c, d) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Length of the closed polygon through `v`.
pub fn perimeter(v: &[Point]) -> f64 {
    (0..v.len())
        .map(|k| {
            let (a, b) = (v[k], v[(k + 1) % v.len()]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .sum()
}

/// The part of segment `a–b` inside the box `w = (min, max)`
/// (Liang–Barsky), if any.
pub fn clip(a: Point, b: Point, w: (Point, Point)) -> Option<(Point, Point)> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..2 {
        for (p, q) in [(-d[k], a[k] - w.0[k]), (d[k], w.1[k] - a[k])] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
    }
    (t0 <= t1).then(|| {
        let at = |t: f64| [a[0] + t * d[0], a[1] + t * d[1]];
        (at(t0), at(t1))
    })
}

/// Most boundary samples [`penetration`] takes of one shape.
pub const MAX_SAMPLES: usize = 100_000;

/// How deep `rigid` reaches into `soil` (0 when they only touch): the largest
/// depth of points sampled along either boundary inside the other, every
/// `h/4` (or, for a boundary longer than [`MAX_SAMPLES`]·h/4, at that many
/// points). Of the rigid boundary only the parts within `h` of the soil's
/// bounding box are sampled: a rigid body far larger than the soil costs no
/// more than one its size. Two coincident shapes reach 0 into each other:
/// [`intersection_area`] tells them apart from touching ones.
pub fn penetration(rigid: &Shape, soil: &Shape, h: f64) -> f64 {
    let (lo, hi) = soil.bbox();
    let near = ([lo[0] - h, lo[1] - h], [hi[0] + h, hi[1] + h]);
    let samples = |s: &Shape, window: Option<(Point, Point)>| {
        let segments = ((std::f64::consts::TAU * s.size() / (h / 4.0)).ceil()).clamp(64.0, 4096.0);
        let outline = s.outline(segments as usize);
        let n = outline.len();
        let pieces: Vec<(Point, Point)> = (0..n)
            .filter_map(|k| {
                let (a, b) = (outline[k], outline[(k + 1) % n]);
                match window {
                    Some(w) => clip(a, b, w),
                    None => Some((a, b)),
                }
            })
            .collect();
        let total: f64 = pieces
            .iter()
            .map(|(a, b)| (b[0] - a[0]).hypot(b[1] - a[1]))
            .sum();
        let step = (h / 4.0).max(total / MAX_SAMPLES as f64);
        let mut pts = Vec::new();
        for (a, b) in pieces {
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            let m = ((len / step).ceil() as usize).clamp(1, MAX_SAMPLES);
            pts.extend((0..=m).map(|t| {
                let t = t as f64 / m as f64;
                [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
            }));
        }
        pts
    };
    let into_soil = samples(rigid, Some(near))
        .into_iter()
        .map(|p| -soil.project(p).distance);
    let into_rigid = samples(soil, None)
        .into_iter()
        .map(|p| -rigid.project(p).distance);
    into_soil.chain(into_rigid).fold(0.0, f64::max)
}

/// Relative distance (× the larger bounding-box diagonal of the two
/// polygons) within which [`intersection_area`] counts a point as lying on
/// a boundary.
pub const ON_BOUNDARY_TOL: f64 = 1e-9;

/// Area common to the simple polygons `a` and `b` (either orientation; 0
/// when fewer than 3 points): ½∮(x dy − y dx) around the boundary of
/// `a ∩ b`, which is made of the pieces of `a`'s edges inside `b`, those of
/// `b`'s edges inside `a`, and the pieces both boundaries share where the
/// polygons lie on the same side of them. Polygons that only share an edge
/// (lie on opposite sides of it) have none in common; coincident ones have
/// all of it. Costs `O(n·m)` per edge piece, `n` and `m` the point counts.
pub fn intersection_area(a: &[Point], b: &[Point]) -> f64 {
    if a.len() < 3 || b.len() < 3 {
        return 0.0;
    }
    let ccw = |v: &[Point]| {
        let mut v = v.to_vec();
        if signed_area(&v) < 0.0 {
            v.reverse();
        }
        v
    };
    let (a, b) = (ccw(a), ccw(b));
    let size = |v: &[Point]| {
        let (lo, hi) = super::points_bbox(v);
        (hi[0] - lo[0]).hypot(hi[1] - lo[1])
    };
    let tol = ON_BOUNDARY_TOL * size(&a).max(size(&b));
    (inside_part(&a, &b, tol, true) + inside_part(&b, &a, tol, false)).max(0.0)
}

/// ½∮(x dy − y dx) along the pieces of the edges of `p` that lie inside `q`
/// (both counter-clockwise), and when `shared`, along those on `q`'s
/// boundary running the same way as `q`'s edge there. Each edge of `p` is
/// cut where an edge of `q` crosses it and where a vertex of `q` lies on it,
/// so every piece is inside, outside or along `q`'s boundary as a whole,
/// and its midpoint tells which.
fn inside_part(p: &[Point], q: &[Point], tol: f64, shared: bool) -> f64 {
    let (n, m) = (p.len(), q.len());
    let mut sum = 0.0;
    let mut cuts = Vec::new();
    for i in 0..n {
        let (s, e) = (p[i], p[(i + 1) % n]);
        let d = [e[0] - s[0], e[1] - s[1]];
        cuts.clear();
        cuts.extend([0.0, 1.0]);
        for j in 0..m {
            let (c, f) = (q[j], q[(j + 1) % m]);
            let (t, _, dist) = segment_closest(s, e, c);
            if dist <= tol {
                cuts.push(t);
            }
            let g = [f[0] - c[0], f[1] - c[1]];
            let den = d[0] * g[1] - d[1] * g[0];
            if den != 0.0 {
                let w = [c[0] - s[0], c[1] - s[1]];
                let t = (w[0] * g[1] - w[1] * g[0]) / den;
                let u = (w[0] * d[1] - w[1] * d[0]) / den;
                if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
                    cuts.push(t);
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        let at = |t: f64| [s[0] + t * d[0], s[1] + t * d[1]];
        for k in 1..cuts.len() {
            let (t0, t1) = (cuts[k - 1], cuts[k]);
            if t1 <= t0 {
                continue;
            }
            let mid = at(0.5 * (t0 + t1));
            let near = (0..m)
                .map(|j| (j, segment_closest(q[j], q[(j + 1) % m], mid).2))
                .min_by(|x, y| x.1.total_cmp(&y.1));
            let counts = match near {
                Some((j, dist)) if dist <= tol => {
                    let (c, f) = (q[j], q[(j + 1) % m]);
                    shared && d[0] * (f[0] - c[0]) + d[1] * (f[1] - c[1]) > 0.0
                }
                _ => crossing_inside(q, mid),
            };
            if counts {
                let (x0, x1) = (at(t0), at(t1));
                sum += 0.5 * (x0[0] * x1[1] - x1[0] * x0[1]);
            }
        }
    }
    sum
}
