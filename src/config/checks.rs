//! The checks of a scene file as text (array lengths, magnitudes) and of
//! its sections together: unique names, each body's particles and the
//! whole scene's against the budget, bodies apart, rigid bodies in
//! contact, support.

use super::budget::{gib, Source, MIN_SCAN, SCAN_PER_PARTICLE};
use super::validate::Checker;
use crate::geometry::{intersection_area, penetration, perimeter};
use crate::particles::{has_interior_particles, is_fillable, min_spacing, scan_estimate};
use crate::scene::{num, Body, ElementKind, Mode, MotionKind, RigidBody, Scene, Shape};
use std::collections::HashMap;

/// A spacing must be at least this fraction of the body's largest
/// coordinate, or neighbouring particles' coordinates cannot be told apart
/// to the precision the mesh needs.
pub const SPACING_RESOLUTION: f64 = 1e-9;

/// How far (× body spacing) a rigid body may sink into a deformable body.
const OVERLAP_TOL: f64 = 1e-6;

/// What share of the smaller of two deformable bodies' areas they may have
/// in common (rounding on an edge they share).
const COMMON_AREA_TOL: f64 = 1e-6;

impl Checker<'_> {
    /// Names are unique: materials among themselves, bodies and rigid bodies together.
    pub(super) fn names(&mut self, s: &Scene) {
        self.safe_name(&s.name, "name".into());
        for (i, b) in s.bodies.iter().enumerate() {
            self.safe_name(&b.name, format!("bodies[{i}].name"));
        }
        for (i, r) in s.rigid_bodies.iter().enumerate() {
            self.safe_name(&r.name, format!("rigid_bodies[{i}].name"));
        }
        let mut seen: HashMap<&str, String> = HashMap::new();
        for (i, m) in s.materials.iter().enumerate() {
            self.unique(&mut seen, &m.name, format!("materials[{i}]"));
        }
        let mut seen: HashMap<&str, String> = HashMap::new();
        for (i, b) in s.bodies.iter().enumerate() {
            self.unique(&mut seen, &b.name, format!("bodies[{i}]"));
        }
        for (i, r) in s.rigid_bodies.iter().enumerate() {
            self.unique(&mut seen, &r.name, format!("rigid_bodies[{i}]"));
        }
    }

    /// A name that becomes part of a file name or a CSV header (the scene's
    /// output directory `out/<name>`, a body's history columns): 1 to 64
    /// of `A–Z a–z 0–9 _ - .`, not starting with `.` or `-`, so that it
    /// can neither leave `out/` nor break a CSV row.
    fn safe_name(&mut self, name: &str, key: String) {
        let ok = (1..=64).contains(&name.len())
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
            && !name.starts_with(['.', '-']);
        if !ok {
            self.fail(
                key,
                format!("the name {name:?} cannot be used in file names and CSV headers"),
                "use 1 to 64 letters, digits, '_', '-' or '.' (not first), e.g. \"footing_1\"",
            );
        }
    }

    /// Fixed-length arrays (coordinates, vectors, velocity-table rows) of
    /// any other length in the file: serde reads the components it needs
    /// and ignores the rest, so the parsed scene, written back, is compared
    /// with the file array by array.
    pub(super) fn array_lengths(&mut self, s: &Scene) {
        let Ok(parsed) = toml::Table::try_from(s) else {
            return;
        };
        let mut found = Vec::new();
        compare_arrays("", &self.raw, &toml::Value::Table(parsed), &mut found);
        for (key, wanted, got) in found {
            self.fail(
                key,
                format!("wanted exactly {wanted} components, got {got}"),
                format!("give {wanted} numbers"),
            );
        }
    }

    /// Every number in the file is 0 or of magnitude within
    /// [`MIN_MAGNITUDE`, `MAX_MAGNITUDE`]: products of a few such inputs
    /// (c·B, ρ·V²·L², V/Δt…) stay far inside f64, so no input overflows
    /// or underflows the program.
    pub(super) fn magnitudes(&mut self) {
        let mut found = Vec::new();
        extreme_numbers("", &self.raw, &mut found);
        for (key, x) in found {
            self.fail(
                key,
                format!(
                    "{x:?} is beyond the magnitudes pfem computes with ({MIN_MAGNITUDE:e} … {MAX_MAGNITUDE:e}, or 0): \
                     products of such inputs overflow or underflow"
                ),
                format!("use SI units, with values between {MIN_MAGNITUDE:e} and {MAX_MAGNITUDE:e} in magnitude (or exactly 0)"),
            );
        }
    }

    fn unique<'s>(&mut self, seen: &mut HashMap<&'s str, String>, name: &'s str, at: String) {
        if let Some(first) = seen.get(name) {
            let msg = format!("the name \"{name}\" is already used by {first}");
            self.fail(
                format!("{at}.name"),
                msg,
                "give each material and each body a unique name",
            );
        } else {
            seen.insert(name, at);
        }
    }

    /// A fillable body must be resolvable by its coordinates, scan a
    /// bounded lattice, fit in memory and yield interior particles — in
    /// that order, so that nothing unbounded runs before the bounds.
    pub(super) fn body_size(&mut self, at: &str, b: &Body, element: ElementKind) {
        let (lo, hi) = b.shape.bbox();
        let (w, t) = (hi[0] - lo[0], hi[1] - lo[1]);
        let reach = lo.iter().chain(&hi).fold(0.0f64, |m, x| m.max(x.abs()));
        let hmin = min_spacing(b);
        if hmin < SPACING_RESOLUTION * reach {
            let msg = format!(
                "body \"{}\"'s finest spacing {} is below what its coordinates (up to {}) resolve: \
                 at least {SPACING_RESOLUTION:e} of them",
                b.name,
                num(hmin),
                num(reach)
            );
            self.fail(
                format!("{at}.spacing"),
                msg,
                "move the scene near the origin, or use a coarser spacing",
            );
            return;
        }
        let scan = scan_estimate(b);
        let most_scan = self.budget.scan(element);
        if scan > most_scan {
            let msg = format!(
                "filling body \"{}\" scans about {scan:.1e} lattice points of its {} × {} bounding box, \
                 more than the {most_scan:.1e} allowed ({SCAN_PER_PARTICLE} per particle that fits in {}, \
                 at least {MIN_SCAN:e}; the budget is {})",
                b.name,
                num(w),
                num(t),
                gib(self.budget.memory),
                source(&self.budget.memory_from, "limits.memory_gib", "--memory-gib"),
            );
            self.fail(
                format!("{at}.spacing"),
                msg,
                "use a coarser spacing, refining only where needed with [[bodies.refine]]",
            );
            return;
        }
        let cell = |h: f64| h * h * 3f64.sqrt() / 2.0;
        let area = b.shape.area();
        let perimeter = perimeter(&b.shape.vertices());
        let zones: f64 = b
            .refine
            .iter()
            .map(|z| {
                let reach = z.radius + (b.spacing - z.spacing) / z.grading;
                let disc = std::f64::consts::PI * reach * reach;
                area.min(disc) / cell(z.spacing)
                    + perimeter.min(std::f64::consts::TAU * reach) / z.spacing
            })
            .sum();
        let n = area / cell(b.spacing) + perimeter / b.spacing + zones;
        self.particles += n;
        if self.largest.as_ref().is_none_or(|(m, _)| n > *m) {
            self.largest = Some((n, format!("{at}.spacing")));
        }
        if !has_interior_particles(b) {
            let msg = format!(
                "body \"{}\" is empty: a spacing of {} leaves no particle inside its {} × {} shape",
                b.name,
                num(b.spacing),
                num(w),
                num(t)
            );
            self.fail(
                format!("{at}.spacing"),
                msg,
                "use a spacing several times smaller than the body's width and height",
            );
        }
    }

    /// Deformable bodies may touch (layers) but not overlap: overlapping
    /// bodies would be filled and meshed as one cloud, counting the shared
    /// area twice. Two bodies overlap when they have more than
    /// [`COMMON_AREA_TOL`] of the smaller one's area in common, which also
    /// tells coincident bodies (which reach nowhere into each other) from
    /// layers sharing an edge.
    pub(super) fn bodies_apart(&mut self, s: &Scene) {
        let ok: Vec<usize> = (0..s.bodies.len())
            .filter(|&i| {
                let b = &s.bodies[i];
                b.shape.problem(true).is_none() && is_fillable(b)
            })
            .collect();
        for (k, &j) in ok.iter().enumerate() {
            let bj = &s.bodies[j];
            for &i in &ok[..k] {
                let bi = &s.bodies[i];
                let common = intersection_area(&bj.shape.vertices(), &bi.shape.vertices());
                if common > COMMON_AREA_TOL * bi.shape.area().min(bj.shape.area()) {
                    let h = bi.spacing.min(bj.spacing);
                    let depth = penetration(&bj.shape, &bi.shape, h);
                    let msg = if depth > OVERLAP_TOL * h {
                        format!(
                            "body \"{}\" overlaps body \"{}\": it reaches {} into it",
                            bj.name,
                            bi.name,
                            num(depth)
                        )
                    } else {
                        format!(
                            "body \"{}\" overlaps body \"{}\": they have an area of {} in common",
                            bj.name,
                            bi.name,
                            num(common)
                        )
                    };
                    self.fail(
                        format!("bodies[{j}].shape"),
                        msg,
                        "make deformable bodies touch along a common edge at most (layers share their interface)",
                    );
                    return;
                }
            }
        }
    }

    /// A free rigid body starts clear of every other rigid body: rigid
    /// bodies do not collide with each other (only with the soil), so one
    /// that starts inside another stays there.
    pub(super) fn free_bodies_clear(&mut self, s: &Scene) {
        let valid = |r: &RigidBody| r.shape.problem(false).is_none();
        for (j, f) in s.rigid_bodies.iter().enumerate() {
            if f.motion != MotionKind::Free || !valid(f) {
                continue;
            }
            for (i, o) in s.rigid_bodies.iter().enumerate() {
                if i == j || !valid(o) {
                    continue;
                }
                let common = intersection_area(&outline(&f.shape), &outline(&o.shape));
                if common > COMMON_AREA_TOL * f.shape.area().min(o.shape.area()) {
                    self.fail(
                        format!("rigid_bodies[{j}].shape"),
                        format!(
                            "free rigid body \"{}\" starts inside rigid body \"{}\" (an area of {} in common)",
                            f.name,
                            o.name,
                            num(common)
                        ),
                        "place it clear of the other rigid bodies: it meets them at their surfaces, from outside",
                    );
                    return;
                }
            }
        }
    }

    /// Quasi-static: every group of touching deformable bodies touches a
    /// rigid body that never moves. Without one the program has a
    /// rigid-body mode: the group moves as a block with whatever drives it,
    /// dissipating nothing, and gravity does unbounded work.
    pub(super) fn support(&mut self, s: &Scene) {
        if s.mode != Mode::QuasiStatic {
            return;
        }
        let n = s.bodies.len();
        let mut group: Vec<usize> = (0..n).collect();
        fn root(g: &mut [usize], mut i: usize) -> usize {
            while g[i] != i {
                g[i] = g[g[i]];
                i = g[i];
            }
            i
        }
        for j in 0..n {
            for i in 0..j {
                let h = s.bodies[i].spacing.max(s.bodies[j].spacing);
                if s.bodies[i].shape.distance_to(&s.bodies[j].shape) <= h {
                    let (a, b) = (root(&mut group, i), root(&mut group, j));
                    group[a.max(b)] = a.min(b);
                }
            }
        }
        let supported = |b: &Body| {
            s.rigid_bodies
                .iter()
                .any(|r| !r.moves() && r.shape.distance_to(&b.shape) <= b.spacing * (1.0 + 1e-9))
        };
        let mut held = vec![false; n];
        for i in 0..n {
            if supported(&s.bodies[i]) {
                let r = root(&mut group, i);
                held[r] = true;
            }
        }
        if let Some(i) = (0..n).find(|&i| !held[root(&mut group, i)]) {
            let msg = format!(
                "body \"{}\" touches no fixed rigid body: in quasi-static mode nothing holds it, so it \
                 moves as a rigid block with whatever drives it and dissipates nothing (a rigid-body \
                 mode of the program)",
                s.bodies[i].name
            );
            self.fail(
                format!("bodies[{i}].shape"),
                msg,
                "add a fixed [[rigid_bodies]] floor or walls touching it (no velocity), or set mode = \"dynamic\"",
            );
        }
    }

    /// The scene's particles fit in memory, and its output on disk.
    pub(super) fn work(&mut self, s: &Scene) {
        let most = self.budget.particles(s.mesh.element);
        if let Some((_, key)) = self.largest.clone() {
            if self.particles > most {
                let msg = format!(
                    "the scene needs about {:.1e} {:?} particles, more than the {most:.1e} that fit \
                     in a memory budget of {}: {}",
                    self.particles,
                    s.mesh.element,
                    gib(self.budget.memory),
                    source(&self.budget.memory_from, "limits.memory_gib", "--memory-gib"),
                );
                self.fail(
                    key,
                    msg,
                    "use a coarser spacing (refining only where needed with [[bodies.refine]]), \
                     or raise limits.memory_gib / --memory-gib if the machine has the memory",
                );
                return;
            }
        }
        let steps = s.time.steps as f64;
        let rigid = s.rigid_bodies.len() as f64;
        let frames = if s.output.vtk && s.output.every >= 1 {
            (steps / s.output.every as f64).floor() + 2.0
        } else {
            0.0
        };
        use super::budget::{FRAME_BYTES_PER_PARTICLE, RIGID_ROW_BYTES, ROW_BYTES};
        let rows = steps * (ROW_BYTES + RIGID_ROW_BYTES * rigid);
        let vtk =
            frames * (self.particles * FRAME_BYTES_PER_PARTICLE + RIGID_ROW_BYTES * 16.0 * rigid);
        let bytes = rows + vtk;
        if bytes > self.budget.disk {
            let key = if vtk > rows {
                "output.every"
            } else {
                "time.steps"
            };
            let msg = format!(
                "the run would write about {} ({frames:.0} VTK frames of about {:.1e} particles, \
                 and a history row for each of {steps:.0} steps), more than the {} allowed: {}",
                gib(bytes),
                self.particles,
                gib(self.budget.disk),
                source(&self.budget.disk_from, "limits.disk_gib", "--disk-gib"),
            );
            self.fail(
                key,
                msg,
                "write fewer frames (a larger output.every, or output.vtk = false), run fewer steps, \
                 or raise limits.disk_gib / --disk-gib",
            );
        }
    }

    /// A rigid body must touch (within one spacing) some deformable body and
    /// overlap none of them.
    pub(super) fn contact(&mut self, s: &Scene, at: &str, r: &RigidBody) {
        let soils: Vec<&Body> = s
            .bodies
            .iter()
            .filter(|b| b.shape.problem(true).is_none() && is_fillable(b))
            .collect();
        if soils.is_empty() {
            return;
        }
        for b in &soils {
            let depth = penetration(&r.shape, &b.shape, b.spacing);
            if depth > OVERLAP_TOL * b.spacing {
                let msg = format!(
                    "rigid body \"{}\" overlaps body \"{}\": it reaches {} into the soil",
                    r.name,
                    b.name,
                    num(depth)
                );
                let fix = "place the rigid body on or outside the soil surface \
                           (it may touch the soil, not sink into it)";
                self.fail(format!("{at}.shape"), msg, fix);
                return;
            }
        }
        if r.motion == MotionKind::Free {
            // A free body may start away from the soil (it is dropped).
            return;
        }
        let nearest = soils
            .iter()
            .map(|b| (r.shape.distance_to(&b.shape), *b))
            .min_by(|x, y| (x.0 / x.1.spacing).total_cmp(&(y.0 / y.1.spacing)));
        if let Some((d, b)) = nearest {
            if d > b.spacing * (1.0 + 1e-9) {
                let msg = format!(
                    "rigid body \"{}\" touches no soil: it is {} from body \"{}\", \
                     more than its particle spacing {}",
                    r.name,
                    num(d),
                    b.name,
                    num(b.spacing)
                );
                self.fail(
                    format!("{at}.shape"),
                    msg,
                    "move the rigid body onto the soil surface (within one particle spacing)",
                );
            }
        }
    }
}

/// Where a budget figure comes from, for a message.
/// A shape's outline as a polygon: its vertices, or for a circle the
/// inscribed 64-gon (within 0.2 % of its area).
fn outline(shape: &Shape) -> Vec<[f64; 2]> {
    match shape {
        Shape::Circle { center, radius } => (0..64)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 64.0;
                [center[0] + radius * a.cos(), center[1] + radius * a.sin()]
            })
            .collect(),
        _ => shape.vertices(),
    }
}

fn source(from: &Source, key: &str, flag: &str) -> String {
    match from {
        Source::Machine(what) => format!("a share of {what}"),
        Source::Scene => format!("the scene's {key}"),
        Source::Flag => format!("the {flag} flag"),
    }
}

/// Smallest magnitude of a nonzero number in a scene.
pub const MIN_MAGNITUDE: f64 = 1e-30;
/// Largest magnitude of a number in a scene.
pub const MAX_MAGNITUDE: f64 = 1e30;

/// Numbers of `v` (keys below `path`) that are nonzero with a magnitude
/// outside [`MIN_MAGNITUDE`, `MAX_MAGNITUDE`] (non-finite ones are left to
/// the checks of their keys): `(key, value)` in file order.
fn extreme_numbers(path: &str, v: &toml::Value, found: &mut Vec<(String, f64)>) {
    match v {
        toml::Value::Table(t) => {
            for (k, w) in t {
                let sub = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                extreme_numbers(&sub, w, found);
            }
        }
        toml::Value::Array(a) => {
            for (i, w) in a.iter().enumerate() {
                extreme_numbers(&format!("{path}[{i}]"), w, found);
            }
        }
        toml::Value::Float(x)
            if x.is_finite()
                && *x != 0.0
                && !(MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&x.abs()) =>
        {
            found.push((path.to_string(), *x));
        }
        _ => {}
    }
}

/// Arrays of `raw` (the file) whose counterpart in `parsed` (the scene
/// written back) has another length: `(key, wanted, got)`.
fn compare_arrays(
    path: &str,
    raw: &toml::Value,
    parsed: &toml::Value,
    found: &mut Vec<(String, usize, usize)>,
) {
    match (raw, parsed) {
        (toml::Value::Table(r), toml::Value::Table(p)) => {
            for (k, v) in r {
                if let Some(w) = p.get(k) {
                    let sub = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    compare_arrays(&sub, v, w, found);
                }
            }
        }
        (toml::Value::Array(r), toml::Value::Array(p)) => {
            if r.len() != p.len() {
                found.push((path.to_string(), p.len(), r.len()));
                return;
            }
            for (i, (v, w)) in r.iter().zip(p).enumerate() {
                compare_arrays(&format!("{path}[{i}]"), v, w, found);
            }
        }
        _ => {}
    }
}
