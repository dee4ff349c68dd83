//! Deformable bodies: shape, spacing, refine zones.

use super::{non_negative, positive, Fill, Mode, Point, Problems, Scene, Shape};
use crate::geometry::{collinear, crossing_edges, repeated_vertex};
use serde::{Deserialize, Serialize};

/// Most vertices of a polygon (checking that it is simple is quadratic).
pub const MAX_POLYGON_POINTS: usize = 4096;

/// A zone where particles are finer.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Refinement {
    /// Centre of the zone.
    pub center: Point,
    /// Radius within which the fine spacing applies.
    #[serde(default)]
    pub radius: f64,
    /// Particle spacing inside the zone (> 0, < the body's spacing).
    pub spacing: f64,
    /// Growth of the spacing per unit distance outside the zone (> 0;
    /// default [`Self::GRADING`]).
    #[serde(default = "Refinement::grading")]
    pub grading: f64,
}

impl Refinement {
    /// Default `grading`.
    pub const GRADING: f64 = 0.5;

    fn grading() -> f64 {
        Self::GRADING
    }
}

/// A deformable body filled with particles on a triangular lattice.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Name.
    pub name: String,
    /// Material name.
    pub material: String,
    /// Index of `material` in [`Scene::materials`], resolved when the scene
    /// is parsed ([`Scene::resolve_materials`]; `usize::MAX` for a name no
    /// material has, which validation refuses). Not part of the file.
    #[serde(skip)]
    pub material_index: usize,
    /// Shape (rectangle or polygon).
    pub shape: Shape,
    /// Base particle spacing h (> 0).
    pub spacing: f64,
    /// Initial velocity.
    #[serde(default)]
    pub velocity: [f64; 2],
    /// Zones of finer spacing.
    #[serde(default)]
    pub refine: Vec<Refinement>,
}

impl Body {
    /// The problems of the body at `at` (e.g. `bodies[0]`) of `s`: its
    /// material, spacing, velocity, shape and refine zones. Returns whether
    /// its shape is valid.
    pub(crate) fn check(&self, s: &Scene, at: &str, p: &mut Problems) -> bool {
        if s.materials.iter().all(|m| m.name != self.material) {
            let names: Vec<String> = s
                .materials
                .iter()
                .map(|m| format!("\"{}\"", m.name))
                .collect();
            let fix = if names.is_empty() {
                "add a [[materials]] table".to_string()
            } else {
                format!("use one of: {}", names.join(", "))
            };
            p.fail(
                format!("{at}.material"),
                format!("no material named \"{}\"", self.material),
                fix,
            );
        }
        let h = self.spacing;
        p.require(
            positive(h),
            &format!("{at}.spacing"),
            || format!("the particle spacing must be > 0 and finite, got {h:?}"),
            "use a spacing > 0, a fraction of the body's size",
        );
        let v = self.velocity;
        p.require(
            v.iter().all(|x| x.is_finite()),
            &format!("{at}.velocity"),
            || format!("the velocity must be finite, got {v:?}"),
            "use finite numbers",
        );
        p.require(
            s.mode == Mode::Dynamic || v == [0.0, 0.0],
            &format!("{at}.velocity"),
            || {
                format!(
                    "a quasi-static step has no inertia, so an initial soil velocity {v:?} \
                     would have no effect"
                )
            },
            "remove the velocity, or set mode = \"dynamic\" to start the soil moving",
        );
        let shape_ok = self.shape.check(&format!("{at}.shape"), true, p);
        p.require(
            s.mesh.fill == Fill::Lattice || self.refine.is_empty(),
            &format!("{at}.refine"),
            || {
                format!(
                    "body \"{}\" has refine zones, but the random fill (mesh.fill = \"poisson\") has one spacing per body",
                    self.name
                )
            },
            "remove the refine zones (use [adapt] to refine where the mechanism is), or use mesh.fill = \"lattice\"",
        );
        for (k, z) in self.refine.iter().enumerate() {
            z.check(&format!("{at}.refine[{k}]"), self, p);
        }
        shape_ok
    }
}

impl Refinement {
    /// The problems of the zone at `at` of `body`.
    fn check(&self, at: &str, body: &Body, p: &mut Problems) {
        let (s, g, r) = (self.spacing, self.grading, self.radius);
        let ok = positive(s) && (!positive(body.spacing) || s < body.spacing);
        p.require(
            ok,
            &format!("{at}.spacing"),
            || {
                format!(
                    "a refinement spacing must be > 0 and < the body's spacing {:?}, got {s:?}",
                    body.spacing
                )
            },
            "use a spacing between 0 and the body's spacing",
        );
        p.require(
            positive(g),
            &format!("{at}.grading"),
            || format!("the grading must be > 0, got {g:?}"),
            format!("use a grading > 0, e.g. {} (the default)", Self::GRADING),
        );
        p.require(
            non_negative(r),
            &format!("{at}.radius"),
            || format!("the zone radius must be ≥ 0, got {r:?}"),
            "use a radius ≥ 0",
        );
        let c = self.center;
        p.require(
            c.iter().all(|x| x.is_finite()),
            &format!("{at}.center"),
            || format!("the zone centre must be finite, got {c:?}"),
            "use finite coordinates",
        );
    }
}

impl Shape {
    /// Records the problem of the shape at `at` (e.g. `bodies[0].shape`),
    /// the shape of a deformable body or not; returns whether it is valid.
    pub(crate) fn check(&self, at: &str, deformable: bool, p: &mut Problems) -> bool {
        match self.problem(deformable) {
            Some((suffix, msg, fix)) => {
                p.fail(format!("{at}{suffix}"), msg, fix);
                false
            }
            None => true,
        }
    }

    /// What is wrong with the shape of a deformable body or of a rigid one:
    /// `(key suffix, message, fix)`, or `None`.
    pub(crate) fn problem(&self, deformable: bool) -> Option<(String, String, String)> {
        let p =
            |suffix: &str, msg: String, fix: &str| Some((suffix.to_string(), msg, fix.to_string()));
        match self {
            Shape::Rectangle { min, max } => {
                if !min.iter().chain(max).all(|x| x.is_finite()) {
                    return p(
                        ".rectangle",
                        "the rectangle's corners must be finite".into(),
                        "use finite coordinates",
                    );
                }
                if min[0] >= max[0] || min[1] >= max[1] {
                    let msg = format!(
                        "the rectangle is degenerate: min {min:?} must be < max {max:?} in both x and y"
                    );
                    return p(
                        ".rectangle.max",
                        msg,
                        "use min = [x0, y0] and max = [x1, y1] with x0 < x1 and y0 < y1",
                    );
                }
                None
            }
            Shape::Polygon { points } => polygon_problem(points)
                .map(|(m, f)| (".polygon.points".to_string(), m, f.to_string())),
            Shape::Circle { center, radius } => {
                if deformable {
                    return p(
                        ".circle",
                        "a deformable body cannot be a circle".into(),
                        "use a polygon approximating the circle",
                    );
                }
                if !positive(*radius) {
                    return p(
                        ".circle.radius",
                        format!("the circle's radius must be > 0, got {radius:?}"),
                        "use a radius > 0",
                    );
                }
                if !center.iter().all(|x| x.is_finite()) {
                    return p(
                        ".circle.center",
                        "the circle's centre must be finite".into(),
                        "use finite coordinates",
                    );
                }
                None
            }
        }
    }
}

/// What is wrong with a polygon's points: `(message, fix)`, or `None`.
fn polygon_problem(v: &[Point]) -> Option<(String, &'static str)> {
    let n = v.len();
    if n > MAX_POLYGON_POINTS {
        return Some((
            format!("a polygon may have at most {MAX_POLYGON_POINTS} points, got {n}"),
            "describe the outline with fewer corners (the particles resolve it, not the points)",
        ));
    }
    if n < 3 {
        return Some((
            format!("a polygon needs at least 3 points, got {n}"),
            "list the polygon's corners in order",
        ));
    }
    if !v.iter().flatten().all(|x| x.is_finite()) {
        return Some((
            "the polygon's points must be finite".into(),
            "use finite coordinates",
        ));
    }
    if let Some(k) = repeated_vertex(v) {
        return Some((
            format!("points {k} and {} coincide", (k + 1) % n),
            "remove the repeated point (do not close the polygon by repeating the first point)",
        ));
    }
    if collinear(v) {
        return Some((
            "the polygon's points are collinear (zero area)".into(),
            "list at least 3 non-collinear corners",
        ));
    }
    if let Some((i, j)) = crossing_edges(v) {
        return Some((
            format!("the polygon is not simple: edges {i} and {j} cross or overlap"),
            "order the points along the boundary so that no two edges cross",
        ));
    }
    None
}
