//! The evolving state of a run: the particle store, the rigid bodies, the
//! clock and the last step's mesh (for `mesh.alpha_keep`).
//!
//! Everything a later step, the output or a checkpoint reads lives here;
//! the modules that read it (`step`, `report`, `output`) sit above it.

use crate::config::Scene;
use crate::mesh::ParticleLookup;
use crate::particles::{fill_bodies, Particles};
use crate::rigid::Rigid;

/// The evolving state: particles and rigid bodies.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct State {
    /// Particles.
    pub particles: Particles,
    /// Rigid bodies.
    pub rigid: Vec<Rigid>,
    /// Time.
    pub time: f64,
    /// Steps done.
    pub step: usize,
    /// Mean in-plane stress `(σx + σy)/2` at each particle at the end of the
    /// last step, tension positive (the VTK's `pressure` is its negative):
    /// what non-associated materials lag their strength from.
    pub mean_stress: Vec<f64>,
    /// Nominal spacing of each particle (its body's spacing function at its
    /// initial position): the yardstick of the step-size control and of the
    /// alpha shape.
    pub spacing: Vec<f64>,
    /// The last step's triangles (for `mesh.alpha_keep`; empty otherwise).
    #[serde(default)]
    pub mesh: Vec<[u64; 3]>,
    /// Accumulated plastic shear strain `∫ γ̇ dt` of each particle, with
    /// `γ̇ = ‖(ε̇x − ε̇y, 2ε̇xy)‖` (all flow of a rigid-plastic body is plastic).
    #[serde(default)]
    pub plastic_strain: Vec<f64>,
}

impl State {
    /// Accumulated plastic shear strain of particle `id` (0 in a checkpoint
    /// written before the field existed).
    pub fn plastic_strain_of(&self, id: u64) -> f64 {
        self.plastic_strain.get(id as usize).copied().unwrap_or(0.0)
    }

    /// The initial state of a scene.
    pub fn new(scene: &Scene) -> Self {
        let particles = fill_bodies(scene);
        let spacing = (0..particles.len())
            .map(|i| {
                crate::particles::local_spacing(
                    &scene.bodies[particles.body[i] as usize],
                    particles.pos[i],
                )
            })
            .collect();
        State {
            mean_stress: vec![0.0; particles.len()],
            plastic_strain: vec![0.0; particles.len()],
            spacing,
            particles,
            rigid: scene
                .rigid_bodies
                .iter()
                .map(|b| Rigid::new(b, scene.gravity, scene.time.dt))
                .collect(),
            time: 0.0,
            step: 0,
            mesh: Vec::new(),
        }
    }
}

impl ParticleLookup for Particles {
    fn pos(&self, id: u64) -> [f64; 2] {
        self.pos[id as usize]
    }
    fn vel(&self, id: u64) -> [f64; 2] {
        self.vel[id as usize]
    }
    fn body(&self, id: u64) -> u32 {
        self.body[id as usize]
    }
}
