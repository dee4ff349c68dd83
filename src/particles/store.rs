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

    /// Appends one particle.
    pub fn push(&mut self, id: ParticleId, pos: [f64; 2], vel: [f64; 2], body: u32) {
        self.id.push(id);
        self.pos.push(pos);
        self.vel.push(vel);
        self.body.push(body);
    }
}
