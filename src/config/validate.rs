//! Loading and validation of scenes.
//!
//! [`Scene::load`] reads, parses and validates; every failure is a
//! [`SceneError`] naming the key path (`materials[0].cohesion`), the line it
//! is on, and a fix. [`Scene::check`] lists every semantic problem;
//! [`Scene::validate`] returns the first one in file order. Each section
//! checks its own values (`crate::scene`); the checks here are those of the
//! file as text and of the sections together (`super::checks`).

use super::budget::{gib, Budget};
use super::error::{from_toml_error, KeyIndex};
use super::SceneError;
use crate::particles::is_fillable;
use crate::scene::{Limits, Problems, Scene};
use std::path::Path;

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

    /// Parses scene text without the semantic checks of [`Scene::validate`],
    /// resolving each body's material ([`Scene::resolve_materials`]).
    ///
    /// # Errors
    /// A [`SceneError`] for TOML syntax errors, missing or unknown keys and
    /// values of the wrong type, located at the offending key.
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let mut scene: Scene = toml::from_str(text).map_err(|e| from_toml_error(&e, text, path))?;
        scene.resolve_materials();
        Ok(scene)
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
        let most = c.budget.particles(self.mesh.element);
        self.check_settings(&mut c.problems, most, &gib(c.budget.memory));
        if !self.limits.are_valid() {
            // Checked against no budget rather than a wrong one.
            c.budget = Budget::unlimited();
        }
        for (i, m) in self.materials.iter().enumerate() {
            m.check(self.mode, &format!("materials[{i}]"), &mut c.problems);
        }
        c.names(self);
        c.array_lengths(self);
        c.magnitudes();
        if self.bodies.is_empty() {
            c.problems.fail(
                "bodies",
                "the scene has no deformable body",
                "add a [[bodies]] table",
            );
        }
        for (i, b) in self.bodies.iter().enumerate() {
            let at = format!("bodies[{i}]");
            if b.check(self, &at, &mut c.problems) && is_fillable(b) {
                c.body_size(&at, b, self.mesh.element);
            }
        }
        c.work(self);
        c.bodies_apart(self);
        for (i, r) in self.rigid_bodies.iter().enumerate() {
            let at = format!("rigid_bodies[{i}]");
            if r.check(self, &at, &mut c.problems) {
                c.contact(self, &at, r);
            }
        }
        c.free_bodies_clear(self);
        self.report.check(self, &mut c.problems);
        if c.problems.is_empty() {
            // A property of the whole, otherwise valid, scene.
            c.support(self);
        }
        c.errors()
    }
}

/// Collects the problems of a scene, and locates them in its file.
pub(super) struct Checker<'a> {
    file: &'a Path,
    text: &'a str,
    /// The file as a TOML value (empty when `text` does not parse), for the
    /// checks that compare what the file says with what was parsed.
    pub(super) raw: toml::Value,
    pub(super) problems: Problems,
    pub(super) budget: Budget,
    /// Estimated particles of the bodies checked so far, and the key of the
    /// body estimated to have the most.
    pub(super) particles: f64,
    pub(super) largest: Option<(f64, String)>,
}

impl<'a> Checker<'a> {
    fn new(file: &'a Path, text: &'a str, budget: Budget) -> Self {
        Self {
            file,
            text,
            raw: toml::Value::Table(text.parse::<toml::Table>().unwrap_or_default()),
            problems: Problems::default(),
            budget,
            particles: 0.0,
            largest: None,
        }
    }

    /// Records an error at `key`.
    pub(super) fn fail(
        &mut self,
        key: impl Into<String>,
        message: impl Into<String>,
        fix: impl Into<String>,
    ) {
        self.problems.fail(key, message, fix);
    }

    /// The problems found, located in the file and sorted by line (those
    /// without a line last, each group in the order found).
    fn errors(self) -> Vec<SceneError> {
        let index = KeyIndex::new(self.text);
        let mut errors: Vec<SceneError> = self
            .problems
            .into_vec()
            .into_iter()
            .map(|p| {
                let e = SceneError::new(self.file, p.key.clone(), p.message, p.fix);
                match index.span_of(&p.key) {
                    Some(span) => e.at(self.text, span),
                    None => e,
                }
            })
            .collect();
        errors.sort_by_key(|e| e.line.unwrap_or(usize::MAX));
        errors
    }
}
