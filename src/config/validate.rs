//! Loading and validation of scenes.
//!
//! [`Scene::load`] reads, parses and validates; every failure is a
//! [`SceneError`] naming the key path (`materials[0].cohesion`), the line it
//! is on, and a fix. [`Scene::check`] lists every semantic problem;
//! [`Scene::validate`] returns the first one in file order.

use super::budget::{gib, Budget, Source, MIN_SCAN, SCAN_PER_PARTICLE};
use super::error::{from_toml_error, KeyIndex};
use super::{
    Body, Fill, Interface, Limits, Material, Mode, Model, MotionKind, RigidBody, Scene, SceneError,
    Shape,
};
use crate::geometry::segments_intersect;
use crate::particles::{has_interior_particles, is_fillable, min_spacing, scan_estimate};
use std::collections::HashMap;
use std::path::Path;

/// Most vertices of a polygon (checking that it is simple is quadratic).
pub const MAX_POLYGON_POINTS: usize = 4096;

/// Most interior-point iterations a step may take.
pub const MAX_ITER: u32 = 10_000;

/// A rigid body may be at most this many times larger than the largest
/// deformable body (its size is the bounding-box diagonal).
pub const RIGID_SIZE_RATIO: f64 = 1e4;

/// A spacing must be at least this fraction of the body's largest
/// coordinate, or neighbouring particles' coordinates cannot be told apart
/// to the precision the mesh needs.
pub const SPACING_RESOLUTION: f64 = 1e-9;

/// How far (× body spacing) a rigid body may sink into a deformable body.
const OVERLAP_TOL: f64 = 1e-6;

impl Scene {
    /// Reads, parses and validates a scene file.
    ///
    /// # Errors
    /// A [`SceneError`] naming the file, the key, its line and the fix.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        Self::load_within(path, &Limits::default(), None)
    }

    /// Reads, parses and validates a scene file against the budget of a run
    /// writing to `out` (default `out/<name>`), with `flags` replacing the
    /// scene's `[limits]`.
    ///
    /// # Errors
    /// A [`SceneError`] naming the file, the key, its line and the fix.
    pub fn load_within(
        path: &Path,
        flags: &Limits,
        out: Option<&Path>,
    ) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            SceneError::new(
                path,
                "",
                format!("cannot read the file: {e}"),
                "check the path",
            )
        })?;
        let scene = Self::parse(&text, path)?;
        let default_out = Path::new("out").join(&scene.name);
        let budget = Budget::resolve(&scene.limits, flags, out.unwrap_or(&default_out));
        match scene.check_within(path, &text, &budget).into_iter().next() {
            Some(e) => Err(e),
            None => Ok(scene),
        }
    }

    /// Parses and validates scene text; `path` is used in messages only.
    ///
    /// # Errors
    /// A [`SceneError`] naming the file, the key, its line and the fix.
    pub fn from_toml(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let scene = Self::parse(text, path)?;
        scene.validate(path, text)?;
        Ok(scene)
    }

    /// Parses scene text without the semantic checks of [`Scene::validate`].
    ///
    /// # Errors
    /// A [`SceneError`] for TOML syntax errors, missing or unknown keys and
    /// values of the wrong type, located at the offending key.
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        toml::from_str(text).map_err(|e| from_toml_error(&e, text, path))
    }

    /// Checks the scene's values; `text` is the file it came from (for
    /// locating keys; may be empty) and `path` its name in messages.
    ///
    /// # Errors
    /// The first problem in file order (see [`Scene::check`]).
    pub fn validate(&self, path: &Path, text: &str) -> Result<(), SceneError> {
        match self.check(path, text).into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Every semantic problem of the scene, sorted by line, against the
    /// budget of the machine (or the scene's `[limits]`).
    pub fn check(&self, path: &Path, text: &str) -> Vec<SceneError> {
        let out = Path::new("out").join(&self.name);
        let budget = Budget::resolve(&self.limits, &Limits::default(), &out);
        self.check_within(path, text, &budget)
    }

    /// Every semantic problem of the scene, sorted by line, against `budget`.
    pub fn check_within(&self, path: &Path, text: &str, budget: &Budget) -> Vec<SceneError> {
        let mut c = Checker::new(path, text, budget.clone());
        c.settings(self);
        c.materials(self);
        c.names(self);
        c.array_lengths(self);
        c.magnitudes();
        if self.bodies.is_empty() {
            c.fail(
                "bodies",
                "the scene has no deformable body",
                "add a [[bodies]] table",
            );
        }
        for (i, b) in self.bodies.iter().enumerate() {
            c.body(self, i, b);
        }
        c.work(self);
        c.bodies_apart(self);
        for (i, r) in self.rigid_bodies.iter().enumerate() {
            c.rigid_body(self, i, r);
        }
        c.report(self);
        if c.errors.is_empty() {
            // A property of the whole, otherwise valid, scene.
            c.support(self);
        }
        let mut errors = c.errors;
        errors.sort_by_key(|e| e.line.unwrap_or(usize::MAX));
        errors
    }
}

/// Collects located errors.
struct Checker<'a> {
    file: &'a Path,
    text: &'a str,
    index: KeyIndex,
    /// The file as a TOML value (empty when `text` does not parse), for the
    /// checks that compare what the file says with what was parsed.
    raw: toml::Value,
    errors: Vec<SceneError>,
    budget: Budget,
    /// Estimated particles of the bodies checked so far, and the key of the
    /// body estimated to have the most.
    particles: f64,
    largest: Option<(f64, String)>,
}

/// A number for a message: 4 significant digits.
fn num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) {
        let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{x:.digits$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.')
        } else {
            &s
        };
        s.to_string()
    } else {
        format!("{x:.3e}")
    }
}

/// `x` is finite and `> 0`.
fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// `x` is finite and `≥ 0`.
fn non_negative(x: f64) -> bool {
    x.is_finite() && x >= 0.0
}

impl<'a> Checker<'a> {
    fn new(file: &'a Path, text: &'a str, budget: Budget) -> Self {
        Self {
            file,
            text,
            index: KeyIndex::new(text),
            raw: toml::Value::Table(text.parse::<toml::Table>().unwrap_or_default()),
            errors: Vec::new(),
            budget,
            particles: 0.0,
            largest: None,
        }
    }

    /// Records an error at `key`.
    fn fail(&mut self, key: impl Into<String>, message: impl Into<String>, fix: impl Into<String>) {
        let key = key.into();
        let mut e = SceneError::new(self.file, key.clone(), message, fix);
        if let Some(span) = self.index.span_of(&key) {
            e = e.at(self.text, span);
        }
        self.errors.push(e);
    }

    /// Records an error at `key` unless `ok`.
    fn require(&mut self, ok: bool, key: &str, message: impl FnOnce() -> String, fix: &str) {
        if !ok {
            self.fail(key, message(), fix);
        }
    }

    /// Global settings: gravity, time, mesh, solver, output.
    fn settings(&mut self, s: &Scene) {
        let g = s.gravity;
        self.require(
            g.iter().all(|x| x.is_finite()),
            "gravity",
            || format!("gravity must be finite, got {g:?}"),
            "use finite numbers, e.g. gravity = [0.0, -9.81]",
        );
        let dt = s.time.dt;
        self.require(
            positive(dt),
            "time.dt",
            || format!("the time step Δt must be > 0, got {dt:?}"),
            "use a time step dt > 0, e.g. dt = 0.01",
        );
        self.require(
            s.time.steps >= 1,
            "time.steps",
            || "the number of steps must be ≥ 1, got 0".into(),
            "use steps ≥ 1",
        );
        if let Some(r) = s.time.stop_at_rest {
            self.require(
                r.is_finite() && r > 0.0 && r < 1.0,
                "time.stop_at_rest",
                || {
                    format!(
                        "stop_at_rest is a fraction of the peak kinetic energy in (0, 1), got {r:?}"
                    )
                },
                "use e.g. stop_at_rest = 1e-6 (a rigid-plastic deposit at rest has no kinetic energy), or remove the key to run all steps",
            );
            self.require(
                s.mode == Mode::Dynamic,
                "time.stop_at_rest",
                || "stop_at_rest needs inertia, but the scene is quasi-static".into(),
                "set mode = \"dynamic\", or remove stop_at_rest",
            );
        }
        let w = s.time.rest_window;
        self.require(
            (1..=1_000_000).contains(&w),
            "time.rest_window",
            || format!("rest_window must be in 1 … 1000000 steps, got {w}"),
            "use rest_window = 10 (the default)",
        );
        let mc = s.time.max_crossing;
        self.require(
            positive(mc) && mc <= 2.0,
            "time.max_crossing",
            || format!("max_crossing must be in (0, 2] (× spacing), got {mc:?}"),
            "use max_crossing = 0.5 (the default)",
        );
        self.require(
            s.time.max_retries <= 20,
            "time.max_retries",
            || format!("max_retries must be ≤ 20, got {}", s.time.max_retries),
            "use max_retries = 4 (the default)",
        );
        let a = s.mesh.alpha;
        self.require(
            a.is_finite() && a > 1.0 && a < 3.0,
            "mesh.alpha",
            || format!("the alpha-shape parameter α must be in (1, 3), got {a:?}"),
            "use alpha between 1.2 and 1.4 (1.3 is the default)",
        );
        if let Some(k) = s.mesh.alpha_keep {
            self.require(
                k.is_finite() && k >= a && k < 3.0,
                "mesh.alpha_keep",
                || format!("alpha_keep must be in [alpha, 3) = [{a:?}, 3), got {k:?}"),
                "use alpha_keep between alpha and 2·alpha, or leave it out (no mesh memory)",
            );
        }
        let j = s.mesh.jitter;
        self.require(
            non_negative(j) && j <= 1e-2,
            "mesh.jitter",
            || format!("the jitter must be in [0, 0.01] (× spacing), got {j:?}"),
            "use a tiny jitter such as 1e-6 (the default)",
        );
        let tol = s.solver.tolerance(s.mode);
        self.require(
            positive(tol) && tol <= 1e-2,
            "solver.tolerance",
            || format!("the solver tolerance must be in (0, 1e-2], got {tol:?}"),
            "use a tolerance such as 1e-8 (the default)",
        );
        let threads = s.solver.threads;
        self.require(
            (1..=1024).contains(&threads),
            "solver.threads",
            || format!("the solver's thread count must be in 1 … 1024, got {threads}"),
            "use threads = 1 (the default), or the number of cores rank 0 may use",
        );
        let it = s.solver.max_iter;
        self.require(
            (1..=MAX_ITER).contains(&it),
            "solver.max_iter",
            || format!("the iteration limit must be in 1 … {MAX_ITER}, got {it}"),
            "use max_iter = 200 (the default; a step takes 15–40 iterations)",
        );
        if let Some(a) = &s.adapt {
            self.adapt(s, a);
        }
        for (key, v) in [
            ("limits.memory_gib", s.limits.memory_gib),
            ("limits.disk_gib", s.limits.disk_gib),
        ] {
            if let Some(g) = v {
                if !positive(g) {
                    // Checked against no budget rather than a wrong one.
                    self.budget = Budget::unlimited();
                }
                self.require(
                    positive(g),
                    key,
                    || format!("a limit must be > 0 and finite (GiB), got {g:?}"),
                    "give the GiB the run may use, e.g. 8.0, or remove the key to use the machine's",
                );
            }
        }
        self.require(
            s.output.every >= 1,
            "output.every",
            || "output.every must be ≥ 1, got 0".into(),
            "use every = 1 to write every step, or set vtk = false",
        );
    }

    /// Material parameters.
    fn materials(&mut self, s: &Scene) {
        for (i, m) in s.materials.iter().enumerate() {
            self.material(s.mode, &format!("materials[{i}]"), m);
        }
    }

    fn material(&mut self, mode: Mode, at: &str, m: &Material) {
        let (c, phi, rho) = (m.cohesion, m.friction_angle, m.density);
        self.require(
            non_negative(c),
            &format!("{at}.cohesion"),
            || format!("cohesion must be ≥ 0, got {c:?}"),
            "use a cohesion ≥ 0 (in Pa)",
        );
        let phi_ok = non_negative(phi) && phi < 90.0;
        self.require(
            phi_ok,
            &format!("{at}.friction_angle"),
            || format!("the friction angle φ must satisfy 0 ≤ φ < 90 degrees, got {phi:?}"),
            "use a friction angle in degrees, 0 ≤ φ < 90",
        );
        if phi_ok && m.model == Model::Tresca && phi != 0.0 {
            self.fail(
                format!("{at}.friction_angle"),
                format!("the Tresca model has no friction, but friction_angle = {phi:?}"),
                "remove friction_angle, or use model = \"mohr-coulomb\"",
            );
        }
        if let Some(psi) = m.dilation_angle {
            let ok = non_negative(psi) && psi <= phi;
            self.require(
                ok,
                &format!("{at}.dilation_angle"),
                || format!("the dilation angle ψ must satisfy 0 ≤ ψ ≤ φ = {phi:?}, got {psi:?}"),
                "use a dilation angle between 0 and the friction angle, or omit it (ψ = φ)",
            );
        }
        if m.nonassociated == crate::config::NonAssociated::PressureIteration {
            self.require(
                m.dilation_angle.is_some() && phi > 0.0,
                &format!("{at}.nonassociated"),
                || "nonassociated = \"pressure-iteration\" needs friction_angle > 0 and a dilation_angle (0 ≤ ψ ≤ φ)".into(),
                "set dilation_angle (for example 0.0), or use nonassociated = \"davis\"",
            );
        }
        if let Some(gc) = m.dilatancy_strain {
            self.require(
                gc.is_finite() && gc > 0.0,
                &format!("{at}.dilatancy_strain"),
                || format!("dilatancy_strain must be a plastic shear strain > 0, got {gc:?}"),
                "use a strain > 0 (for example 0.2), or remove the key to keep ψ constant",
            );
            self.require(
                m.nonassociated == crate::config::NonAssociated::PressureIteration
                    && m.dilation_angle.is_some_and(|psi| psi > 0.0),
                &format!("{at}.dilatancy_strain"),
                || "dilatancy_strain needs nonassociated = \"pressure-iteration\" and a dilation_angle > 0".into(),
                "set nonassociated = \"pressure-iteration\" and dilation_angle > 0, or remove dilatancy_strain",
            );
        }
        self.require(
            non_negative(rho),
            &format!("{at}.density"),
            || format!("density must be ≥ 0, got {rho:?}"),
            "use a density ≥ 0 (in kg/m³)",
        );
        if mode == Mode::Dynamic && rho == 0.0 {
            self.fail(
                format!("{at}.density"),
                "a dynamic scene needs a density > 0 (got 0, the default)",
                "set density > 0 (in kg/m³), or use mode = \"quasi-static\"",
            );
        }
    }

    /// Names are unique: materials among themselves, bodies and rigid bodies together.
    fn names(&mut self, s: &Scene) {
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
    fn array_lengths(&mut self, s: &Scene) {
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
    fn magnitudes(&mut self) {
        let mut found = Vec::new();
        extreme_numbers("", &self.raw, &mut found);
        for (key, x) in found {
            self.fail(
                key,
                format!(
                    "{x:?} is beyond the magnitudes pfem computes with ({MIN_MAGNITUDE:e} … {MAX_MAGNITUDE:e}, or 0): \
                     products of such inputs overflow or underflow"
                ),
                "use SI units, with values between 1e-30 and 1e30 in magnitude (or exactly 0)",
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

    /// A deformable body: material, spacing, shape, refinement, emptiness, size.
    fn body(&mut self, s: &Scene, i: usize, b: &Body) {
        let at = format!("bodies[{i}]");
        if s.materials.iter().all(|m| m.name != b.material) {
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
            self.fail(
                format!("{at}.material"),
                format!("no material named \"{}\"", b.material),
                fix,
            );
        }
        let h = b.spacing;
        self.require(
            positive(h),
            &format!("{at}.spacing"),
            || format!("the particle spacing must be > 0 and finite, got {h:?}"),
            "use a spacing > 0, a fraction of the body's size",
        );
        let v = b.velocity;
        self.require(
            v.iter().all(|x| x.is_finite()),
            &format!("{at}.velocity"),
            || format!("the velocity must be finite, got {v:?}"),
            "use finite numbers",
        );
        let shape_ok = self.shape(&format!("{at}.shape"), &b.shape, true);
        self.require(
            s.mesh.fill == Fill::Lattice || b.refine.is_empty(),
            &format!("{at}.refine"),
            || {
                format!(
                    "body \"{}\" has refine zones, but the random fill (mesh.fill = \"poisson\") has one spacing per body",
                    b.name
                )
            },
            "remove the refine zones (use [adapt] to refine where the mechanism is), or use mesh.fill = \"lattice\"",
        );
        for (k, z) in b.refine.iter().enumerate() {
            self.refinement(&format!("{at}.refine[{k}]"), b, z);
        }
        if shape_ok && is_fillable(b) {
            self.body_size(&at, b, s.mesh.element);
        }
    }

    fn refinement(&mut self, at: &str, b: &Body, z: &super::Refinement) {
        let (s, g, r) = (z.spacing, z.grading, z.radius);
        let ok = positive(s) && (!positive(b.spacing) || s < b.spacing);
        self.require(
            ok,
            &format!("{at}.spacing"),
            || {
                format!(
                    "a refinement spacing must be > 0 and < the body's spacing {:?}, got {s:?}",
                    b.spacing
                )
            },
            "use a spacing between 0 and the body's spacing",
        );
        self.require(
            positive(g),
            &format!("{at}.grading"),
            || format!("the grading must be > 0, got {g:?}"),
            "use a grading > 0, e.g. 0.5 (the default)",
        );
        self.require(
            non_negative(r),
            &format!("{at}.radius"),
            || format!("the zone radius must be ≥ 0, got {r:?}"),
            "use a radius ≥ 0",
        );
        let c = z.center;
        self.require(
            c.iter().all(|x| x.is_finite()),
            &format!("{at}.center"),
            || format!("the zone centre must be finite, got {c:?}"),
            "use finite coordinates",
        );
    }

    /// A fillable body must be resolvable by its coordinates, scan a
    /// bounded lattice, fit in memory and yield interior particles — in
    /// that order, so that nothing unbounded runs before the bounds.
    fn body_size(&mut self, at: &str, b: &Body, element: crate::scene::ElementKind) {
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

    /// `[adapt]`: a quasi-static scene (a dynamic one only when marked
    /// experimental), a finest spacing below the bodies', a share in
    /// (0, 1], bounded cycles and particles.
    fn adapt(&mut self, s: &Scene, a: &super::Adapt) {
        self.require(
            s.mode == Mode::QuasiStatic || a.experimental,
            "adapt",
            || {
                "adaptive resolution is validated in quasi-static scenes only: in a dynamic \
                 one it keeps momentum and area, but the adaptive granular column's runout \
                 and 95 % front lie 4–13 % from a uniform cloud's at its finest spacing, \
                 and move by 16 % between Δt = 2 and 1 ms"
                    .into()
            },
            "set mode = \"quasi-static\", remove [adapt], or set adapt.experimental = true to run it anyway",
        );
        let coarsest = s.bodies.iter().map(|b| b.spacing).fold(0.0, f64::max);
        let h = a.h_min;
        self.require(
            positive(h) && (coarsest <= 0.0 || h < coarsest),
            "adapt.h_min",
            || {
                format!(
                    "h_min must be > 0 and below the coarsest body spacing {coarsest:?}, got {h:?}"
                )
            },
            "use an h_min a fraction of the body spacing, e.g. a tenth",
        );
        let share = a.share;
        self.require(
            share.is_finite() && share > 0.0 && share <= 1.0,
            "adapt.share",
            || format!("share is a fraction of the dissipation in (0, 1], got {share:?}"),
            "use share = 0.3 (the default)",
        );
        self.require(
            (1..=50).contains(&a.cycles),
            "adapt.cycles",
            || format!("cycles must be in 1 … 50, got {}", a.cycles),
            "use cycles = 6 (the default)",
        );
        let tol = a.tolerance;
        self.require(
            tol.is_finite() && tol > 0.0 && tol <= 0.1,
            "adapt.tolerance",
            || format!("tolerance must be in (0, 0.1], got {tol:?}"),
            "use tolerance = 1e-3 (the default)",
        );
        self.require(
            a.every >= 1,
            "adapt.every",
            || "every must be ≥ 1, got 0".into(),
            "use every = 1 to adapt each step",
        );
        let most = self.budget.particles(s.mesh.element);
        let memory = gib(self.budget.memory);
        self.require(
            a.max_particles >= 1 && a.max_particles as f64 <= most,
            "adapt.max_particles",
            || {
                format!(
                    "max_particles must be in 1 … {most:.0} (what fits in the memory budget of {memory}), got {}",
                    a.max_particles
                )
            },
            "use fewer particles, or raise limits.memory_gib / --memory-gib",
        );
    }

    /// Deformable bodies may touch (layers) but not overlap: overlapping
    /// bodies would be filled and meshed as one cloud, counting the shared
    /// area twice.
    fn bodies_apart(&mut self, s: &Scene) {
        let ok: Vec<usize> = (0..s.bodies.len())
            .filter(|&i| {
                let b = &s.bodies[i];
                shape_problem(&b.shape, true).is_none() && is_fillable(b)
            })
            .collect();
        for (k, &j) in ok.iter().enumerate() {
            let bj = &s.bodies[j];
            for &i in &ok[..k] {
                let bi = &s.bodies[i];
                let h = bi.spacing.min(bj.spacing);
                let depth = penetration(&bj.shape, &bi.shape, h);
                if depth > OVERLAP_TOL * h {
                    let msg = format!(
                        "body \"{}\" overlaps body \"{}\": it reaches {} into it",
                        bj.name,
                        bi.name,
                        num(depth)
                    );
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

    /// Quasi-static: every group of touching deformable bodies touches a
    /// rigid body that never moves. Without one the program has a
    /// rigid-body mode: the group moves as a block with whatever drives it,
    /// dissipating nothing, and gravity does unbounded work.
    fn support(&mut self, s: &Scene) {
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
                .any(|r| !moves(r) && r.shape.distance_to(&b.shape) <= b.spacing * (1.0 + 1e-9))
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
    fn work(&mut self, s: &Scene) {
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

    /// Checks a shape at `at` (e.g. `bodies[0].shape`); returns whether it is valid.
    fn shape(&mut self, at: &str, shape: &Shape, deformable: bool) -> bool {
        match shape_problem(shape, deformable) {
            Some((suffix, msg, fix)) => {
                self.fail(format!("{at}{suffix}"), msg, fix);
                false
            }
            None => true,
        }
    }

    /// A rigid body: shape, velocity, interface, contact with the soil.
    fn rigid_body(&mut self, s: &Scene, i: usize, r: &RigidBody) {
        let at = format!("rigid_bodies[{i}]");
        let v = r.velocity;
        self.require(
            v.iter().all(|x| x.is_finite()),
            &format!("{at}.velocity"),
            || format!("the velocity must be finite, got {v:?}"),
            "use finite numbers",
        );
        match r.interface {
            Interface::Friction(mu) => self.require(
                non_negative(mu),
                &format!("{at}.interface.friction"),
                || format!("the friction coefficient μ must be ≥ 0, got {mu:?}"),
                "use a friction coefficient ≥ 0, e.g. { friction = 0.3 }",
            ),
            Interface::Adhesion(a) => self.require(
                non_negative(a) && a <= 1.0,
                &format!("{at}.interface.adhesion"),
                || format!("the adhesion factor must be in [0, 1], got {a:?}"),
                "use a fraction of the cohesion between 0 and 1, e.g. { adhesion = 0.5 }",
            ),
            Interface::Smooth | Interface::Rough => {}
        }
        self.motion(s, &at, r);
        if self.shape(&format!("{at}.shape"), &r.shape, false) && self.rigid_size(s, &at, r) {
            self.contact(s, &at, r);
        }
    }

    /// A rigid body is at most [`RIGID_SIZE_RATIO`] times the largest
    /// deformable body, and its area is finite (its mass, inertia and
    /// outline are computed from it).
    fn rigid_size(&mut self, s: &Scene, at: &str, r: &RigidBody) -> bool {
        let soil = s
            .bodies
            .iter()
            .filter(|b| shape_problem(&b.shape, true).is_none())
            .map(|b| b.shape.size())
            .fold(0.0, f64::max);
        let size = r.shape.size();
        let area = r.shape.area();
        if soil > 0.0 && !(size <= RIGID_SIZE_RATIO * soil && area.is_finite()) {
            let msg = if size.is_finite() && area.is_finite() {
                format!(
                    "rigid body \"{}\" is {} across, more than {RIGID_SIZE_RATIO:e} times the largest \
                     deformable body ({})",
                    r.name,
                    num(size),
                    num(soil)
                )
            } else {
                format!(
                    "rigid body \"{}\" is too large to compute with: its size or area overflows",
                    r.name
                )
            };
            let suffix = match r.shape {
                Shape::Circle { .. } => ".circle.radius",
                Shape::Rectangle { .. } => ".rectangle",
                Shape::Polygon { .. } => ".polygon.points",
            };
            self.fail(
                format!("{at}.shape{suffix}"),
                msg,
                "size the rigid body to the soil it touches (a wall or floor need only span the soil)",
            );
            return false;
        }
        true
    }

    /// Prescribed motion (velocity or table) or free motion (mass, inertia,
    /// loads; dynamic mode only).
    fn motion(&mut self, s: &Scene, at: &str, r: &RigidBody) {
        if let Some(table) = &r.velocity_table {
            let key = format!("{at}.velocity_table");
            if table.is_empty() {
                self.fail(
                    &key,
                    "the velocity table is empty",
                    "give rows [t, vx, vy], e.g. velocity_table = [[0.0, 0.0, -1.0], [1.0, 0.0, -2.0]]",
                );
            }
            if let Some(k) = table
                .iter()
                .position(|row| row.iter().any(|x| !x.is_finite()))
            {
                self.fail(
                    format!("{key}[{k}]"),
                    format!(
                        "row {k} of the velocity table is not finite: {:?}",
                        table[k]
                    ),
                    "use finite numbers [t, vx, vy]",
                );
            } else if let Some(k) = (1..table.len()).find(|&k| table[k][0] <= table[k - 1][0]) {
                self.fail(
                    format!("{key}[{k}]"),
                    format!(
                        "the velocity table's times must increase strictly: row {k} has t = {} after t = {} in row {}",
                        num(table[k][0]),
                        num(table[k - 1][0]),
                        k - 1
                    ),
                    "sort the rows by time and remove repeated times",
                );
            }
            if r.velocity != [0.0, 0.0] {
                self.fail(
                    format!("{at}.velocity"),
                    "a rigid body has either a velocity or a velocity_table, not both",
                    "remove velocity, or put it in the table's first row",
                );
            }
        }
        match r.motion {
            MotionKind::Free => {
                match r.mass {
                    None => self.fail(
                        format!("{at}.motion"),
                        format!("free rigid body \"{}\" has no mass", r.name),
                        "give its mass per unit thickness, e.g. mass = 50.0 (kg/m)",
                    ),
                    Some(m) => self.require(
                        positive(m),
                        &format!("{at}.mass"),
                        || format!("the mass of a free body must be > 0, got {m:?}"),
                        "give the mass per unit thickness in kg/m, e.g. mass = 50.0",
                    ),
                }
                if let Some(i) = r.inertia {
                    self.require(
                        positive(i),
                        &format!("{at}.inertia"),
                        || format!("the rotational inertia must be > 0, got {i:?}"),
                        "give it in kg·m per unit thickness, or remove it to use the shape's (uniform density)",
                    );
                }
                let f = r.force;
                self.require(
                    f.iter().all(|x| x.is_finite()),
                    &format!("{at}.force"),
                    || format!("the force must be finite, got {f:?}"),
                    "use finite numbers [fx, fy] in N per unit thickness",
                );
                for (key, x) in [
                    ("moment", r.moment),
                    ("angular_velocity", r.angular_velocity),
                ] {
                    self.require(
                        x.is_finite(),
                        &format!("{at}.{key}"),
                        || format!("{key} must be finite, got {x:?}"),
                        "use a finite number",
                    );
                }
                if r.velocity_table.is_some() {
                    self.fail(
                        format!("{at}.velocity_table"),
                        "a free body's velocity is solved for, it cannot follow a table",
                        "remove velocity_table (velocity sets a free body's initial velocity)",
                    );
                }
                if s.mode != Mode::Dynamic {
                    self.fail(
                        format!("{at}.motion"),
                        format!(
                            "free rigid body \"{}\" needs inertia: in quasi-static mode its velocity is undetermined \
                             whenever it is out of contact (the program is unbounded)",
                            r.name
                        ),
                        "set mode = \"dynamic\" (and give the soil a density), or prescribe its velocity",
                    );
                }
            }
            MotionKind::Prescribed => {
                let given = [
                    ("mass", r.mass.is_some()),
                    ("inertia", r.inertia.is_some()),
                    ("force", r.force != [0.0, 0.0]),
                    ("moment", r.moment != 0.0),
                    ("angular_velocity", r.angular_velocity != 0.0),
                ];
                if let Some((k, _)) = given.iter().find(|(_, g)| *g) {
                    self.fail(
                        format!("{at}.{k}"),
                        format!("{k} applies to free rigid bodies only; \"{}\" has a prescribed velocity", r.name),
                        format!("add motion = \"free\", or remove {k}"),
                    );
                }
            }
        }
    }

    /// A rigid body must touch (within one spacing) some deformable body and
    /// overlap none of them.
    fn contact(&mut self, s: &Scene, at: &str, r: &RigidBody) {
        let soils: Vec<&Body> = s
            .bodies
            .iter()
            .filter(|b| shape_problem(&b.shape, true).is_none() && is_fillable(b))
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

    /// `report.bearing_capacity` and `report.penetration` name a moving
    /// rigid body; `report.granular_column` a body.
    fn report(&mut self, s: &Scene) {
        if let Some(name) = &s.report.penetration {
            let key = "report.penetration";
            match s.rigid_bodies.iter().find(|r| &r.name == name) {
                None => self.fail(
                    key,
                    format!("no rigid body named \"{name}\""),
                    "name a [[rigid_bodies]] penetrator",
                ),
                Some(r) if !moves(r) => self.fail(
                    key,
                    format!("rigid body \"{name}\" does not move, so it penetrates nothing"),
                    "give it a velocity, a velocity_table or motion = \"free\"",
                ),
                Some(_) => {}
            }
        }
        if let Some(name) = &s.report.granular_column {
            if !s.bodies.iter().any(|b| &b.name == name) {
                let names: Vec<String> =
                    s.bodies.iter().map(|b| format!("\"{}\"", b.name)).collect();
                self.fail(
                    "report.granular_column",
                    format!("no deformable body named \"{name}\""),
                    format!("use one of: {}", names.join(", ")),
                );
            }
        }
        let cohesive = s
            .materials
            .iter()
            .filter(|m| s.bodies.iter().any(|b| b.material == m.name))
            .any(|m| m.cohesion > 0.0);
        for (key, name) in [
            ("report.bearing_capacity", &s.report.bearing_capacity),
            ("report.penetration", &s.report.penetration),
        ] {
            if name.is_some() && !cohesive {
                self.fail(
                    key,
                    "F/(c·B) needs a cohesive soil, and every body's material has c = 0",
                    "give the soil a cohesion > 0, or remove this key from [report]",
                );
            }
        }
        let Some(name) = &s.report.bearing_capacity else {
            return;
        };
        let key = "report.bearing_capacity";
        match s.rigid_bodies.iter().find(|r| &r.name == name) {
            None => {
                let names: Vec<String> = s
                    .rigid_bodies
                    .iter()
                    .map(|r| format!("\"{}\"", r.name))
                    .collect();
                let fix = if names.is_empty() {
                    "add a [[rigid_bodies]] footing, or remove [report]".to_string()
                } else {
                    format!("use one of: {}", names.join(", "))
                };
                self.fail(key, format!("no rigid body named \"{name}\""), fix);
            }
            Some(r) if !moves(r) => {
                self.fail(
                    key,
                    format!("rigid body \"{name}\" does not move, so it has no bearing capacity"),
                    "give it a nonzero velocity, e.g. velocity = [0.0, -1.0]",
                );
            }
            Some(_) => {}
        }
    }
}

/// Where a budget figure comes from, for a message.
fn source(from: &Source, key: &str, flag: &str) -> String {
    match from {
        Source::Machine(what) => format!("a share of {what}"),
        Source::Scene => format!("the scene's {key}"),
        Source::Flag => format!("the {flag} flag"),
    }
}

/// Length of the closed polygon through `v`.
fn perimeter(v: &[[f64; 2]]) -> f64 {
    (0..v.len())
        .map(|k| {
            let (a, b) = (v[k], v[(k + 1) % v.len()]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .sum()
}

/// Whether a rigid body can move: free, a table with a nonzero velocity in
/// some row, or a nonzero velocity.
fn moves(r: &RigidBody) -> bool {
    let table_moves = r
        .velocity_table
        .as_ref()
        .is_some_and(|t| t.iter().any(|row| row[1] != 0.0 || row[2] != 0.0));
    r.motion == MotionKind::Free || table_moves || r.velocity != [0.0, 0.0]
}

/// What is wrong with a shape: `(key suffix, message, fix)`, or `None`.
fn shape_problem(shape: &Shape, deformable: bool) -> Option<(String, String, String)> {
    let p = |suffix: &str, msg: String, fix: &str| Some((suffix.to_string(), msg, fix.to_string()));
    match shape {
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
        Shape::Polygon { points } => {
            polygon_problem(points).map(|(m, f)| (".polygon.points".to_string(), m, f.to_string()))
        }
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

/// What is wrong with a polygon's points: `(message, fix)`, or `None`.
fn polygon_problem(v: &[[f64; 2]]) -> Option<(String, &'static str)> {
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
    if let Some(k) = (0..n).find(|&k| v[k] == v[(k + 1) % n]) {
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

/// Whether all points lie on one line (to within `1e-12·size²` in twice the
/// triangle area they span with the first point and the farthest one).
fn collinear(v: &[[f64; 2]]) -> bool {
    let d2 = |p: [f64; 2]| (p[0] - v[0][0]).powi(2) + (p[1] - v[0][1]).powi(2);
    let far = v
        .iter()
        .copied()
        .fold(v[0], |a, p| if d2(p) > d2(a) { p } else { a });
    let size2 = d2(far);
    let orient = |p: [f64; 2]| {
        ((far[0] - v[0][0]) * (p[1] - v[0][1]) - (far[1] - v[0][1]) * (p[0] - v[0][0])).abs()
    };
    v.iter().all(|&p| orient(p) <= 1e-12 * size2)
}

/// The first pair of edges of a polygon that cross: non-adjacent edges that
/// share a point, or adjacent edges that fold back onto each other.
fn crossing_edges(v: &[[f64; 2]]) -> Option<(usize, usize)> {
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

/// Most boundary samples [`penetration`] takes of one shape.
const MAX_SAMPLES: usize = 100_000;

/// How deep `rigid` reaches into `soil` (0 when they only touch): the largest
/// depth of points sampled along either boundary inside the other, every
/// `h/4` (or, for a boundary longer than [`MAX_SAMPLES`]·h/4, at that many
/// points). Of the rigid boundary only the parts within one spacing of the
/// soil's bounding box are sampled: a rigid body far larger than the soil
/// costs no more than one its size.
fn penetration(rigid: &Shape, soil: &Shape, h: f64) -> f64 {
    let (lo, hi) = soil.bbox();
    let near = ([lo[0] - h, lo[1] - h], [hi[0] + h, hi[1] + h]);
    let samples = |s: &Shape, window: Option<([f64; 2], [f64; 2])>| {
        let segments = ((std::f64::consts::TAU * s.size() / (h / 4.0)).ceil()).clamp(64.0, 4096.0);
        let outline = s.outline(segments as usize);
        let n = outline.len();
        let pieces: Vec<([f64; 2], [f64; 2])> = (0..n)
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

/// The part of segment `a–b` inside box `w` (Liang–Barsky), if any.
fn clip(a: [f64; 2], b: [f64; 2], w: ([f64; 2], [f64; 2])) -> Option<([f64; 2], [f64; 2])> {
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
