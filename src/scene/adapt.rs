//! Adaptive resolution: where, how far and how often the cloud follows
//! the mechanism.

use super::{positive, Mode, MotionKind, Problems, RigidBody, Scene};
use serde::{Deserialize, Serialize};

/// Adaptive resolution (`src/adapt/`, docs/design.md §11): after a
/// step's solve, the elements carrying the largest `share` of its error
/// indicator (the jump of the dissipation density across their edges) —
/// on later adapted steps, every element above the level the first one
/// cut at — get a particle at the midpoint of each edge longer than
/// `2·h_min`, interior particles of quiet, over-resolved zones are removed,
/// and the step is solved again, until the objective changes by less than
/// `tolerance`, `cycles` re-solves are done, or `max_particles` is reached.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Adapt {
    /// Finest spacing the refinement may reach (> 0).
    pub h_min: f64,
    /// Share of the step's error indicator whose elements are refined
    /// (Dörfler marking), in (0, 1] (default [`Self::SHARE`]).
    #[serde(default = "Adapt::share")]
    pub share: f64,
    /// Most re-solves per adapted step (default [`Self::CYCLES`]).
    #[serde(default = "Adapt::cycles")]
    pub cycles: u32,
    /// Relative change of the objective below which a step's cycles stop
    /// (default [`Self::TOLERANCE`]).
    #[serde(default = "Adapt::tolerance")]
    pub tolerance: f64,
    /// Adapt every `every` steps (default [`Self::EVERY`]: every step).
    #[serde(default = "Adapt::every")]
    pub every: usize,
    /// Most particles of the run (default [`Self::MAX_PARTICLES`]).
    #[serde(default = "Adapt::max_particles")]
    pub max_particles: usize,
    /// Run `[adapt]` in a dynamic scene, which is not validated (default
    /// false: a dynamic scene with `[adapt]` is refused). Its mechanics
    /// hold — every body's momentum is kept across a change of cloud, the
    /// area too, and the run is the same for any number of parts — but the
    /// adaptive column (h = 0.01 refined to 0.005) runs out 0.93·L0 with
    /// its 95 % front at 0.62 at Δt = 2 ms (0.80 and 0.53 at 1 ms), against
    /// 0.89 and 0.55 (0.82 and 0.51) on the uniform h = 0.005 cloud.
    #[serde(default)]
    pub experimental: bool,
    /// How the adapted steps after the first mark their elements
    /// (default [`MarkingRule::Level`]).
    #[serde(default)]
    pub marking: MarkingRule,
}

/// How the adapted steps after the first mark their elements
/// (docs/design.md §11, item 7).
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum MarkingRule {
    /// Every element above the level the first adapted step's last
    /// marking cut at, as a share of its step's total flow measure: the
    /// cloud grows only where the mechanism moves to an unresolved place.
    #[default]
    Level,
    /// The elements carrying `share` of the step's indicator, at every
    /// adapted step (Dörfler marking), bounded by `h_min`,
    /// `max_particles` and coarsening: for a mechanism that grows as a
    /// body goes deeper, which a level learned once does not follow.
    Share,
}

impl Adapt {
    /// Default `share`.
    pub const SHARE: f64 = 0.3;
    /// Default `cycles`.
    pub const CYCLES: u32 = 6;
    /// Default `tolerance`.
    pub const TOLERANCE: f64 = 1e-3;
    /// Default `every`.
    pub const EVERY: usize = 1;
    /// Default `max_particles`.
    pub const MAX_PARTICLES: usize = 100_000;

    fn share() -> f64 {
        Self::SHARE
    }

    fn cycles() -> u32 {
        Self::CYCLES
    }

    fn tolerance() -> f64 {
        Self::TOLERANCE
    }

    fn every() -> usize {
        Self::EVERY
    }

    fn max_particles() -> usize {
        Self::MAX_PARTICLES
    }

    /// A quasi-static scene `s` (a dynamic one only when marked
    /// experimental), a finest spacing below the bodies', a share in
    /// (0, 1], bounded cycles, and at most `most` particles (what fits in
    /// the memory budget, `memory` in a message).
    pub(crate) fn check(&self, s: &Scene, most: f64, memory: &str, p: &mut Problems) {
        p.require(
            s.mode == Mode::QuasiStatic || self.experimental,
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
        let h = self.h_min;
        p.require(
            positive(h) && (coarsest <= 0.0 || h < coarsest),
            "adapt.h_min",
            || {
                format!(
                    "h_min must be > 0 and below the coarsest body spacing {coarsest:?}, got {h:?}"
                )
            },
            "use an h_min a fraction of the body spacing, e.g. a tenth",
        );
        // A contact row holds off every particle a body sweeps within its
        // step (a gap closing within the step is a contact), so a cloud
        // refined below the body's travel in one step meets it several
        // particle rows deep: with V·Δt = 20·h_min the adaptive circular
        // footing on c–φ soil read +4.6 % (docs/design.md §11, the
        // step's increment).
        if let Some((body, travel)) = fastest_travel(s) {
            p.require(
                travel <= h * (1.0 + 1e-9),
                "adapt.h_min",
                || {
                    format!(
                        "h_min {h:?} is below rigid body \"{body}\"'s travel in one step, \
                         |V|·Δt = {travel:?}: its contact would hold off the particles it \
                         sweeps within the step, several rows of a cloud that fine"
                    )
                },
                "lower time.dt to at most h_min/|V|, or raise adapt.h_min to at least |V|·Δt",
            );
        }
        let share = self.share;
        p.require(
            share.is_finite() && share > 0.0 && share <= 1.0,
            "adapt.share",
            || format!("share is a fraction of the dissipation in (0, 1], got {share:?}"),
            format!("use share = {} (the default)", Self::SHARE),
        );
        p.require(
            (1..=50).contains(&self.cycles),
            "adapt.cycles",
            || format!("cycles must be in 1 … 50, got {}", self.cycles),
            format!("use cycles = {} (the default)", Self::CYCLES),
        );
        let tol = self.tolerance;
        p.require(
            tol.is_finite() && tol > 0.0 && tol <= 0.1,
            "adapt.tolerance",
            || format!("tolerance must be in (0, 0.1], got {tol:?}"),
            format!("use tolerance = {:e} (the default)", Self::TOLERANCE),
        );
        p.require(
            self.every >= 1,
            "adapt.every",
            || "every must be ≥ 1, got 0".into(),
            "use every = 1 to adapt each step",
        );
        p.require(
            self.max_particles >= 1 && self.max_particles as f64 <= most,
            "adapt.max_particles",
            || {
                format!(
                    "max_particles must be in 1 … {most:.0} (what fits in the memory budget of {memory}), got {}",
                    self.max_particles
                )
            },
            "use fewer particles, or raise limits.memory_gib / --memory-gib",
        );
    }
}

/// The prescribed rigid body of `s` that travels farthest in one step and
/// that distance, its fastest speed (`velocity`, or the largest row of
/// `velocity_table`) times `time.dt`; none where no prescribed body moves.
fn fastest_travel(s: &Scene) -> Option<(&str, f64)> {
    let speed = |b: &RigidBody| match &b.velocity_table {
        Some(rows) => rows.iter().map(|r| r[1].hypot(r[2])).fold(0.0, f64::max),
        None => b.velocity[0].hypot(b.velocity[1]),
    };
    s.rigid_bodies
        .iter()
        .filter(|b| b.motion == MotionKind::Prescribed)
        .map(|b| (b.name.as_str(), speed(b) * s.time.dt))
        .filter(|&(_, travel)| travel > 0.0)
        .max_by(|a, b| a.1.total_cmp(&b.1))
}
