//! Contact detection between rigid bodies: where a free rigid body may meet
//! another rigid body (fixed, prescribed or free) within a step.
//!
//! Candidates are the vertices of each body of a pair against the other's
//! surface (box and polygon shapes), and a circle's closest point to the
//! other body. A candidate enters the step when its gap is within the
//! pair's reach ([`pair_reach`]); its rows (assembled in
//! [`crate::assembly::assemble_body_contacts`]) keep the gap from closing
//! past zero, `nᵀ(v_a − v_b) + g/Δt ≥ 0`, on the relative velocity of the
//! two bodies at the point. Pairs of two non-free bodies get no
//! candidates: their motion is given.
//!
//! Vertex–face contact misses two polygons whose edges cross with no
//! vertex of either inside the other (thin bars crossing); bodies of
//! comparable size that meet face to face or corner to face are caught.

use super::{Motion, Rigid};
use crate::scene::Shape;

/// A contact candidate between two rigid bodies: a point of body `a` (one
/// of its vertices, or a circle's closest point) near the surface of body
/// `b`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BodyContact {
    /// Body whose point it is.
    pub a: u32,
    /// Body whose surface the point faces.
    pub b: u32,
    /// Index of `a`'s vertex, or [`CLOSEST`] for a circle's closest point.
    pub feature: u32,
    /// Normal gap (≥ 0 apart; negative = overlap).
    pub gap: f64,
    /// `b`'s outward unit normal at the contact (pointing towards `a`).
    pub normal: [f64; 2],
    /// The contact point on `a`.
    pub point_a: [f64; 2],
    /// The closest point of `b`'s surface.
    pub point_b: [f64; 2],
    /// Whether the two bodies touch there: the gap is at most
    /// [`BODY_TOUCHING`] times the smaller body's size.
    pub touching: bool,
}

impl BodyContact {
    /// Unit tangent `(−n_y, n_x)`.
    pub fn tangent(&self) -> [f64; 2] {
        [-self.normal[1], self.normal[0]]
    }
}

/// [`BodyContact::feature`] of a circle's closest point to the other body.
pub const CLOSEST: u32 = u32::MAX;

/// Share of the smaller body's size ([`Shape::size`]) added to a pair's
/// reach, for what the speed bound of [`body_speed`] does not foresee (the
/// soil's push on a free body within the step).
pub const BODY_REACH: f64 = 0.05;

/// A gap of at most this share of the smaller body's size counts as
/// touching (a rough interface ties only touching bodies): the interior-
/// point solution leaves a resting body a gap of round-off size.
pub const BODY_TOUCHING: f64 = 1e-6;

/// A bound on the speed of any point of body `r` over a step `dt`: its
/// velocity and, free, its rotation over its extent and the velocity its
/// weight and applied loads add within the step.
fn body_speed(r: &Rigid, dt: f64) -> f64 {
    let v = r.velocity[0].hypot(r.velocity[1]);
    let Motion::Free {
        mass,
        inertia,
        weight,
        force,
        moment,
    } = r.motion
    else {
        return v;
    };
    let (lo, hi) = r.shape.bbox();
    let extent = [lo, hi, [lo[0], hi[1]], [hi[0], lo[1]]]
        .iter()
        .map(|p| (p[0] - r.reference[0]).hypot(p[1] - r.reference[1]))
        .fold(0.0, f64::max);
    let accel = if mass > 0.0 {
        (weight[0] + force[0]).hypot(weight[1] + force[1]) / mass
    } else {
        0.0
    };
    let spin = if inertia > 0.0 {
        moment.abs() / inertia
    } else {
        0.0
    };
    v + accel * dt + (r.omega.abs() + spin * dt) * extent
}

/// Reach of the pair `(i, j)` in a step `dt`: twice the distance their
/// points can close at [`body_speed`], plus [`BODY_REACH`] of the smaller
/// body's size.
fn pair_reach(speed: &[f64], bodies: &[Rigid], i: usize, j: usize, dt: f64) -> f64 {
    let size = bodies[i].shape.size().min(bodies[j].shape.size());
    2.0 * dt * (speed[i] + speed[j]) + BODY_REACH * size
}

/// Finds the contact candidates between rigid bodies for a step `dt`:
/// every pair with at least one free body whose boxes, grown by each
/// body's reach, overlap (a sweep along x), and in each pair the
/// candidates whose gap is within the pair's reach.
///
/// The result is sorted by `(a, b, feature)`, independent of the bodies'
/// order of discovery; it is empty when no body is free.
pub fn detect_bodies(bodies: &[Rigid], dt: f64) -> Vec<BodyContact> {
    if !bodies.iter().any(Rigid::is_free) {
        return Vec::new();
    }
    let speed: Vec<f64> = bodies.iter().map(|r| body_speed(r, dt)).collect();
    let boxes: Vec<([f64; 2], [f64; 2])> = bodies
        .iter()
        .zip(&speed)
        .map(|(r, s)| {
            let (lo, hi) = r.shape.bbox();
            let d = 2.0 * dt * s + BODY_REACH * r.shape.size();
            ([lo[0] - d, lo[1] - d], [hi[0] + d, hi[1] + d])
        })
        .collect();
    let mut order: Vec<usize> = (0..bodies.len()).collect();
    order.sort_by(|&i, &j| boxes[i].0[0].total_cmp(&boxes[j].0[0]).then(i.cmp(&j)));
    let mut pairs = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j].0[0] > boxes[i].1[0] {
                break;
            }
            let overlap = boxes[j].0[1] <= boxes[i].1[1] && boxes[i].0[1] <= boxes[j].1[1];
            if overlap && (bodies[i].is_free() || bodies[j].is_free()) {
                pairs.push((i.min(j), i.max(j)));
            }
        }
    }
    pairs.sort_unstable();
    let mut out = Vec::new();
    for (i, j) in pairs {
        let reach = pair_reach(&speed, bodies, i, j, dt);
        let size = bodies[i].shape.size().min(bodies[j].shape.size());
        let before = out.len();
        pair_candidates(bodies, i, j, reach, &mut out);
        pair_candidates(bodies, j, i, reach, &mut out);
        for c in &mut out[before..] {
            c.touching = c.gap <= BODY_TOUCHING * size;
        }
    }
    out.sort_by_key(|c| (c.a, c.b, c.feature));
    out
}

/// The candidates of body `a`'s points against body `b`'s surface whose gap
/// is at most `reach`. A circle's closest point is left to the polygon
/// vertex it faces when it faces one (that vertex's own candidate is the
/// same contact), and taken once for two circles (from the lower index).
fn pair_candidates(bodies: &[Rigid], a: usize, b: usize, reach: f64, out: &mut Vec<BodyContact>) {
    let (sa, sb) = (&bodies[a].shape, &bodies[b].shape);
    let contact = |feature: u32, gap: f64, normal, point_a, point_b| BodyContact {
        a: a as u32,
        b: b as u32,
        feature,
        gap,
        normal,
        point_a,
        point_b,
        touching: false,
    };
    for (k, v) in sa.vertices().into_iter().enumerate() {
        let pr = sb.project(v);
        if pr.distance <= reach {
            out.push(contact(k as u32, pr.distance, pr.normal, v, pr.closest));
        }
    }
    if let Shape::Circle { center, radius } = *sa {
        if matches!(sb, Shape::Circle { .. }) && a > b {
            return;
        }
        let pr = sb.project(center);
        let gap = pr.distance - radius;
        if pr.at_vertex || gap > reach {
            return;
        }
        let n = pr.normal;
        let point_a = [center[0] - radius * n[0], center[1] - radius * n[1]];
        out.push(contact(CLOSEST, gap, n, point_a, pr.closest));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::RigidBody;

    fn body(text: &str) -> Rigid {
        let text = format!("{text}\ninterface = \"smooth\"");
        let b: RigidBody = toml::from_str(&text).expect("rigid body");
        Rigid::new(&b, [0.0, -9.81], 0.01)
    }

    fn floor() -> Rigid {
        body("name = \"floor\"\nshape = { rectangle = { min = [-1.0, -0.2], max = [1.0, 0.0] } }")
    }

    #[test]
    fn a_block_over_a_floor_has_its_two_lower_corners_as_candidates() {
        let block = body(
            "name = \"b\"\nshape = { rectangle = { min = [0.0, 0.01], max = [0.2, 0.21] } }\n\
             motion = \"free\"\nmass = 10.0",
        );
        let c = detect_bodies(&[floor(), block], 0.01);
        // Vertices 0 and 1 of the block (its lower corners), 0.01 above.
        assert_eq!(c.len(), 2);
        for (k, c) in c.iter().enumerate() {
            assert_eq!((c.a, c.b, c.feature), (1, 0, k as u32));
            assert!((c.gap - 0.01).abs() < 1e-15);
            assert_eq!(c.normal, [0.0, 1.0]);
            assert!(!c.touching);
        }
    }

    #[test]
    fn a_circle_gives_its_closest_point_and_none_beyond_reach() {
        let pipe = body(
            "name = \"p\"\nshape = { circle = { center = [0.3, 0.5], radius = 0.5 } }\n\
             motion = \"free\"\nmass = 10.0",
        );
        let c = detect_bodies(&[floor(), pipe.clone()], 0.01);
        assert_eq!(c.len(), 1);
        assert_eq!((c[0].a, c[0].b, c[0].feature), (1, 0, CLOSEST));
        assert!(c[0].gap.abs() < 1e-15 && c[0].touching);
        assert!((c[0].point_a[0] - 0.3).abs() < 1e-15 && c[0].point_a[1].abs() < 1e-15);
        let high = Rigid {
            shape: pipe.shape.translated([0.0, 1.0]),
            ..pipe
        };
        assert!(detect_bodies(&[floor(), high], 0.01).is_empty());
    }

    #[test]
    fn two_fixed_bodies_have_no_candidates() {
        let wall =
            body("name = \"w\"\nshape = { rectangle = { min = [0.0, 0.0], max = [0.2, 1.0] } }");
        assert!(detect_bodies(&[floor(), wall], 0.01).is_empty());
    }
}
