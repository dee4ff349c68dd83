//! The scene schema (serde).

use serde::{Deserialize, Serialize};

/// A whole scene file.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Human-readable name, used in output headers.
    pub name: String,
    /// Quasi-static (no inertia, limit load of the current geometry) or dynamic.
    pub mode: Mode,
    /// Gravity vector `g` in m/s² (default zero: weightless soil).
    #[serde(default)]
    pub gravity: [f64; 2],
    /// Time stepping.
    pub time: TimeSettings,
    /// Discretisation: element and alpha-shape.
    #[serde(default)]
    pub mesh: MeshSettings,
    /// Interior-point solver settings.
    #[serde(default)]
    pub solver: SolverSettings,
    /// Output settings.
    #[serde(default)]
    pub output: OutputSettings,
    /// Materials, referenced by name from bodies.
    pub materials: Vec<Material>,
    /// Deformable bodies (soil), filled with particles.
    pub bodies: Vec<Body>,
    /// Rigid bodies in contact with the soil.
    #[serde(default)]
    pub rigid_bodies: Vec<RigidBody>,
    /// Headline numbers to compute for summary.json.
    #[serde(default)]
    pub report: Report,
    /// What the run may use of the machine (default: measured on it).
    #[serde(default, skip_serializing_if = "Limits::is_unset")]
    pub limits: Limits,
    /// Resolution that follows the mechanism (quasi-static scenes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adapt: Option<Adapt>,
}

/// Adaptive resolution (`src/step/adapt.rs`, docs/design.md §11): after a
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
    /// (Dörfler marking), in (0, 1] (default 0.3).
    #[serde(default = "default_share")]
    pub share: f64,
    /// Most re-solves per adapted step (default 6).
    #[serde(default = "default_cycles")]
    pub cycles: u32,
    /// Relative change of the objective below which a step's cycles stop
    /// (default 1e-3).
    #[serde(default = "default_adapt_tolerance")]
    pub tolerance: f64,
    /// Adapt every `every` steps (default 1: every step).
    #[serde(default = "default_every")]
    pub every: usize,
    /// Most particles of the run (default 100,000).
    #[serde(default = "default_max_particles")]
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
}

fn default_share() -> f64 {
    0.3
}

fn default_cycles() -> u32 {
    6
}

fn default_adapt_tolerance() -> f64 {
    1e-3
}

fn default_every() -> usize {
    1
}

fn default_max_particles() -> usize {
    100_000
}

/// Memory and disk a run may plan to use; a scene needing more is refused
/// at validation (`config::Budget`). Unset: measured on the machine.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Memory in GiB (default: 80 % of the machine's, or of its cgroup limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub memory_gib: Option<f64>,
    /// Disk space for the output in GiB (default: 90 % of the free space
    /// where the output goes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disk_gib: Option<f64>,
}

impl Limits {
    /// Neither limit set.
    pub fn is_unset(&self) -> bool {
        self.memory_gib.is_none() && self.disk_gib.is_none()
    }
}

/// Analysis mode.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// No inertia: each step is the limit-load problem of the current geometry.
    QuasiStatic,
    /// Implicit dynamics with lumped mass.
    Dynamic,
}

/// Time stepping.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TimeSettings {
    /// Time step Δt in s (> 0).
    pub dt: f64,
    /// Number of steps (≥ 1).
    pub steps: usize,
    /// A particle may move at most this fraction of its spacing in one step;
    /// a step that would move one farther is retried with a smaller Δt
    /// (default 0.5).
    #[serde(default = "default_max_crossing")]
    pub max_crossing: f64,
    /// How many times a step is retried with Δt/2 after a solver failure or
    /// a too-large move (default 4).
    #[serde(default = "default_max_retries")]
    pub max_retries: u32,
    /// Run to rest: end the run early, once the kinetic energy has stayed
    /// below this fraction of the largest kinetic energy seen so far (so
    /// only after the peak) for `rest_window` steps in a row, with no
    /// prescribed rigid body moving any more
    /// ([`crate::rigid::Rigid::still_from`]); `steps` stays the most
    /// steps. Unset: run all `steps`.
    #[serde(default)]
    pub stop_at_rest: Option<f64>,
    /// Steps in a row the kinetic energy must stay below `stop_at_rest`
    /// for the run to count as at rest (default 10): one quiet step is not
    /// rest — a step can stall a flow that moves again the next.
    #[serde(default = "default_rest_window")]
    pub rest_window: usize,
}

fn default_rest_window() -> usize {
    10
}

fn default_max_crossing() -> f64 {
    0.5
}

fn default_max_retries() -> u32 {
    4
}

/// Velocity element.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum ElementKind {
    /// Linear velocity, constant stress (locks for incompressible flow).
    T3,
    /// Quadratic velocity, linear stress at the vertices (validated path).
    #[default]
    T6,
}

/// How the interior of a deformable body is filled with particles.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum Fill {
    /// Nested aligned triangular lattices that follow the spacing field
    /// (the validated path).
    #[default]
    Lattice,
    /// A random cloud of the lattice's density: Bridson's Poisson-disk
    /// sampling with no two particles closer than
    /// [`crate::particles::POISSON_RADIUS`]·h, seeded by `mesh.seed`
    /// (one spacing per body: no refine zones).
    Poisson,
}

/// Discretisation settings.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct MeshSettings {
    /// Velocity element.
    pub element: ElementKind,
    /// Alpha-shape parameter α: triangles with circumradius > α·h are removed.
    pub alpha: f64,
    /// Relative deterministic jitter of lattice particles (× local spacing).
    pub jitter: f64,
    /// How body interiors are filled: a lattice or a random cloud.
    pub fill: Fill,
    /// Seed of the random cloud (`fill = "poisson"`): the same seed gives
    /// the same particles.
    pub seed: u64,
    /// T6: tie each boundary edge's normal velocity to be linear, so the
    /// particle boundary conserves the area the element conserves
    /// (default: on in dynamic mode, off in quasi-static mode, where the
    /// extra kinematic constraint stiffens a limit load: Prandtl's N_c
    /// +0.93 % with it against +0.35 % without).
    pub boundary_flux: Option<bool>,
    /// Alpha-shape memory: a triangle of the last step's mesh stays while
    /// its circumradius is ≤ `alpha_keep`·h (new triangles still need
    /// ≤ α·h), so a stretched free-surface triangle is not dropped and
    /// re-added from one step to the next. Default: `alpha` (no memory).
    pub alpha_keep: Option<f64>,
}

impl MeshSettings {
    /// The alpha with which a triangle of the last step's mesh is kept.
    pub fn alpha_keep(&self) -> f64 {
        self.alpha_keep.unwrap_or(self.alpha).max(self.alpha)
    }
}

impl Default for MeshSettings {
    fn default() -> Self {
        Self {
            element: ElementKind::T6,
            alpha: 1.3,
            jitter: 1e-6,
            fill: Fill::Lattice,
            seed: 0,
            boundary_flux: None,
            alpha_keep: None,
        }
    }
}

/// Linear solver used inside Clarabel's interior-point iterations.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum LinearSolver {
    /// Chosen by the size of the KKT system: QDLDL below
    /// `solve::FAER_FROM_KKT_ROWS` unknowns plus rows, faer from there on
    /// (the crossover measured by `pfem-bench solvers`).
    #[default]
    Auto,
    /// QDLDL (Clarabel's built-in sparse LDLᵀ, one thread).
    Qdldl,
    /// faer's sparse LDLᵀ (`threads` threads).
    Faer,
}

/// Interior-point solver settings.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSettings {
    /// Linear solver for the KKT systems.
    pub linear_solver: LinearSolver,
    /// Threads of the faer factorisation (≥ 1; QDLDL uses one).
    pub threads: u32,
    /// Iterative refinement of each KKT solve; unset: on only for
    /// tolerances below [`REFINE_BELOW_TOLERANCE`] ([`Self::refines`]).
    pub refinement: Option<bool>,
    /// Feasibility and gap tolerance (on the unit-free program); unset: by
    /// mode ([`Self::tolerance`]).
    pub tolerance: Option<f64>,
    /// Maximum number of interior-point iterations.
    pub max_iter: u32,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            linear_solver: LinearSolver::Auto,
            threads: 1,
            refinement: None,
            tolerance: None,
            max_iter: 200,
        }
    }
}

/// Tolerances below this get iterative refinement unless the scene says
/// otherwise: Clarabel regularises each KKT matrix by 1e-8, and only
/// refinement solves the unregularised system more accurately than that
/// (BENCHMARKS.md "Solver settings").
pub const REFINE_BELOW_TOLERANCE: f64 = 1e-8;

/// Default tolerance of quasi-static steps: a step is a limit analysis,
/// whose load moved by 5e-6 at 1e-6 against 1e-10 (BENCHMARKS.md "Solver
/// settings") — three orders below the discretisation error — for 17
/// instead of 23 iterations.
pub const QUASI_STATIC_TOLERANCE: f64 = 1e-6;

/// Default tolerance of dynamic steps: their contact forces, averaged over a
/// column's collapse, moved by 1 % at 1e-6 and 1e-4 at 1e-8, and the energy
/// identity closes to the tolerance.
pub const DYNAMIC_TOLERANCE: f64 = 1e-8;

impl SolverSettings {
    /// The tolerance of a step in `mode`: `tolerance`, or
    /// [`QUASI_STATIC_TOLERANCE`] / [`DYNAMIC_TOLERANCE`].
    pub fn tolerance(&self, mode: Mode) -> f64 {
        self.tolerance.unwrap_or(match mode {
            Mode::QuasiStatic => QUASI_STATIC_TOLERANCE,
            Mode::Dynamic => DYNAMIC_TOLERANCE,
        })
    }

    /// Whether each KKT solve is refined: `refinement`, or by default only
    /// for tolerances below [`REFINE_BELOW_TOLERANCE`].
    pub fn refines(&self, mode: Mode) -> bool {
        self.refinement
            .unwrap_or(self.tolerance(mode) < REFINE_BELOW_TOLERANCE)
    }
}

/// Output settings.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSettings {
    /// Write a VTK file every `every` steps (and always after the last step).
    pub every: usize,
    /// Write VTK files at all.
    pub vtk: bool,
    /// zlib-compress VTK data arrays.
    pub compress: bool,
    /// Write a checkpoint every `checkpoint_every` steps (0: never); a run
    /// resumes from the latest one with `pfem run SCENE --resume DIR`.
    pub checkpoint_every: usize,
}

impl Default for OutputSettings {
    fn default() -> Self {
        Self {
            checkpoint_every: 50,
            every: 1,
            vtk: true,
            compress: false,
        }
    }
}

/// Yield criterion.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// Tresca (φ = 0), cohesion = undrained strength.
    Tresca,
    /// Plane-strain Mohr–Coulomb.
    MohrCoulomb,
    /// Drucker–Prager matched to plane-strain Mohr–Coulomb.
    DruckerPrager,
}

/// A material.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name referenced by bodies.
    pub name: String,
    /// Yield criterion.
    pub model: Model,
    /// Cohesion c in Pa (≥ 0).
    pub cohesion: f64,
    /// Friction angle φ in degrees (0 ≤ φ < 90; must be 0 for Tresca).
    #[serde(default)]
    pub friction_angle: f64,
    /// Dilation angle ψ in degrees (0 ≤ ψ ≤ φ); defaults to φ (associated flow).
    #[serde(default)]
    pub dilation_angle: Option<f64>,
    /// How a dilation angle ψ < φ is handled.
    #[serde(default)]
    pub nonassociated: NonAssociated,
    /// Plastic shear strain γ_c over which the dilation angle falls
    /// linearly from ψ to 0 (the critical state): ψ(γp) = ψ·max(0, 1 − γp/γ_c),
    /// γp the particle's accumulated plastic shear strain. Pressure
    /// iteration only; without it ψ stays constant.
    #[serde(default)]
    pub dilatancy_strain: Option<f64>,
    /// Density ρ in kg/m³ (≥ 0; > 0 in dynamic mode).
    #[serde(default)]
    pub density: f64,
}

/// Treatment of non-associated flow (ψ < φ).
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum NonAssociated {
    /// Davis's reduction: associated flow with reduced (c*, φ*).
    #[default]
    Davis,
    /// Flow by the Mohr–Coulomb cone of angle ψ through each stress point's
    /// yield point at `p`, the mean stress of the previous iterate
    /// (Krabbenhoft et al.): strength `k = c·cosφ − p·sinφ`, and for ψ = 0
    /// incompressible flow (a Tresca problem of strength `k`). Each step is
    /// re-solved with the updated pressure until it changes by < 1 %.
    PressureIteration,
}

/// A point `[x, y]`.
pub type Point = [f64; 2];

/// A planar shape.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Shape {
    /// Axis-aligned rectangle.
    Rectangle {
        /// Lower-left corner.
        min: Point,
        /// Upper-right corner.
        max: Point,
    },
    /// Simple polygon, counter-clockwise or clockwise.
    Polygon {
        /// Vertices in order (≥ 3).
        points: Vec<Point>,
    },
    /// Circle.
    Circle {
        /// Centre.
        center: Point,
        /// Radius (> 0).
        radius: f64,
    },
}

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
    /// Growth of the spacing per unit distance outside the zone (> 0).
    #[serde(default = "default_grading")]
    pub grading: f64,
}

fn default_grading() -> f64 {
    0.5
}

/// A deformable body filled with particles on a triangular lattice.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Name.
    pub name: String,
    /// Material name.
    pub material: String,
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

/// Soil–body interface.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Interface {
    /// Frictionless: normal non-penetration only.
    Smooth,
    /// Fully rough: tangential velocity tied while in contact.
    Rough,
    /// Coulomb friction with coefficient μ.
    Friction(f64),
    /// Adhesive (Tresca) interface: `|p_t| ≤ a·c` per unit length, a the fraction.
    Adhesion(f64),
}

/// A rigid body.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RigidBody {
    /// Name.
    pub name: String,
    /// Shape.
    pub shape: Shape,
    /// Prescribed velocity (zero for a fixed wall); for a free body, its
    /// initial velocity.
    #[serde(default)]
    pub velocity: [f64; 2],
    /// Prescribed velocity against time, rows `[t, vx, vy]` with strictly
    /// increasing `t`: piecewise linear, held at the first row's velocity
    /// before it and at the last row's after it. Replaces `velocity`.
    #[serde(default)]
    pub velocity_table: Option<Vec<[f64; 3]>>,
    /// Prescribed (default) or free motion.
    #[serde(default)]
    pub motion: MotionKind,
    /// Mass per unit thickness of a free body, kg/m (> 0).
    #[serde(default)]
    pub mass: Option<f64>,
    /// Rotational inertia per unit thickness of a free body about its
    /// centroid, kg·m (> 0); default: that of the shape with uniform density.
    #[serde(default)]
    pub inertia: Option<f64>,
    /// Applied force on a free body, N/m (in addition to its weight).
    #[serde(default)]
    pub force: [f64; 2],
    /// Applied moment on a free body about its centroid, N·m/m
    /// (counter-clockwise positive).
    #[serde(default)]
    pub moment: f64,
    /// Initial angular velocity of a free body, rad/s (counter-clockwise).
    #[serde(default)]
    pub angular_velocity: f64,
    /// Interface with the soil.
    pub interface: Interface,
}

/// How a rigid body moves.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum MotionKind {
    /// Its velocity is given (`velocity` or `velocity_table`).
    #[default]
    Prescribed,
    /// It moves under its weight, the applied force and the soil's reaction
    /// (dynamic mode only): its velocity and angular velocity are unknowns
    /// of each step's program.
    Free,
}

/// Headline numbers to report in summary.json.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Report {
    /// Rigid body whose force gives `bearing_capacity_factor = F/(c·B)`, with
    /// B its width across the direction of motion and c the cohesion of the
    /// soil it touches.
    pub bearing_capacity: Option<String>,
    /// Rigid body whose resistance against penetration depth is reported
    /// (first-contact, final and deep-mean `F/(c·B)`, B the width across the
    /// motion, c the soil's cohesion).
    #[serde(default)]
    pub penetration: Option<String>,
    /// Deformable body whose runout and final height are reported as a
    /// granular column collapse: runout measured from the column's initial
    /// left side (the wall), height from its initial base (the floor).
    pub granular_column: Option<String>,
}
