//! The particle store.

use serde::{Deserialize, Serialize};

/// Global particle id, stable for the whole run (64-bit: parallel runs
/// overflow 32 bits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct ParticleId(pub u64);

impl std::fmt::Display for ParticleId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// Particles as a struct of arrays; all vectors have the same length.
///
/// Every per-particle field of a run lives here, so that a particle added
/// or removed (or sent to another rank) carries all of its state.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Particles {
    /// Global id.
    pub id: Vec<ParticleId>,
    /// Position `x` in m.
    pub pos: Vec<[f64; 2]>,
    /// Velocity `v` in m/s.
    pub vel: Vec<[f64; 2]>,
    /// Index of the deformable body in `Scene::bodies`.
    pub body: Vec<u32>,
    /// Nominal spacing: the body's spacing function at the particle's
    /// initial position, the yardstick of the alpha shape and of the
    /// step-size control.
    pub spacing: Vec<f64>,
    /// Mean in-plane stress `(σx + σy)/2` at the end of the last step,
    /// tension positive (the VTK's `pressure` is its negative): what
    /// non-associated materials lag their strength from.
    pub mean_stress: Vec<f64>,
    /// Rate of change of `mean_stress` over the last step,
    /// `(p_n − p_{n−1})/Δt_n`, for non-associated materials: the next
    /// step's pressure iteration starts from `p_n + Δt·rate`
    /// (`solver.pressure_start = "extrapolated"`). Zero where that history
    /// is missing — a particle in no element, or unstressed, at either end
    /// of the last step, as every particle is at the start of a run —, for
    /// other materials, and when steps start from the last pressure.
    pub mean_stress_rate: Vec<f64>,
    /// Accumulated plastic shear strain `∫ γ̇ dt`, with
    /// `γ̇ = ‖(ε̇x − ε̇y, 2ε̇xy)‖` (all flow of a rigid-plastic body is
    /// plastic).
    pub plastic_strain: Vec<f64>,
    /// Whether the mechanism had left the particle when the cloud was last
    /// adapted: every element round it was quiet in that adapted step's
    /// final solve (`adapt::coarsen`). True where no adapted step's final
    /// solve has looked yet — before the first, and for a particle
    /// inserted since —, so that within one adapted step coarsening reads
    /// that step's solves alone. Coarsening removes a particle only where
    /// it is quiet at two looks running, so one step's transient mechanism
    /// does not strip the resolution the flow returns to, and judges a
    /// particle a look has seen once per adapted step (docs/design.md
    /// §11, item 8).
    pub quiet: Vec<bool>,
}

impl Particles {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty store with room for `n` particles.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            id: Vec::with_capacity(n),
            pos: Vec::with_capacity(n),
            vel: Vec::with_capacity(n),
            body: Vec::with_capacity(n),
            spacing: Vec::with_capacity(n),
            mean_stress: Vec::with_capacity(n),
            mean_stress_rate: Vec::with_capacity(n),
            plastic_strain: Vec::with_capacity(n),
            quiet: Vec::with_capacity(n),
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.id.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    /// Keeps the particles whose `keep` flag is set, in their order, and
    /// renumbers the ids to the new indices.
    ///
    /// # Panics
    /// If `keep` is shorter than the store.
    pub fn retain_renumbered(&mut self, keep: &[bool]) {
        fn retain<T>(v: &mut Vec<T>, keep: &[bool]) {
            let mut k = keep.iter();
            v.retain(|_| *k.next().expect("a keep flag per particle"));
        }
        retain(&mut self.pos, keep);
        retain(&mut self.vel, keep);
        retain(&mut self.body, keep);
        retain(&mut self.spacing, keep);
        retain(&mut self.mean_stress, keep);
        retain(&mut self.mean_stress_rate, keep);
        retain(&mut self.plastic_strain, keep);
        retain(&mut self.quiet, keep);
        self.id = (0..self.pos.len() as u64).map(ParticleId).collect();
    }

    /// Appends one particle of nominal spacing `spacing`, unstressed and
    /// unstrained, with no pressure history and no adapted step's look
    /// ([`Self::quiet`] true).
    pub fn push(&mut self, id: ParticleId, pos: [f64; 2], vel: [f64; 2], body: u32, spacing: f64) {
        self.id.push(id);
        self.pos.push(pos);
        self.vel.push(vel);
        self.body.push(body);
        self.spacing.push(spacing);
        self.mean_stress.push(0.0);
        self.mean_stress_rate.push(0.0);
        self.plastic_strain.push(0.0);
        self.quiet.push(true);
    }
}
