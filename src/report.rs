//! Headline numbers of a run for summary.json: bearing capacity, granular
//! column runout and height, per-body centroids.

use crate::config::Scene;
use crate::driver::{material_of, State, StepResult};
use crate::particles::fill_bodies;

/// Whether each particle belongs to a triangle of the state's mesh.
pub fn meshed_particles(scene: &Scene, state: &State) -> Vec<bool> {
    let p = &state.particles;
    let ids: Vec<u64> = p.id.iter().map(|i| i.0).collect();
    let exclude = |c: [f64; 2]| state.rigid.iter().any(|r| r.shape.contains(c));
    let tris = crate::remesh::mesh(&ids, &p.pos, &state.spacing, 1, scene.mesh.alpha, &exclude);
    let mut meshed = vec![false; p.len()];
    for &id in tris.iter().flatten() {
        meshed[id as usize] = true;
    }
    meshed
}

/// Per deformable body: particle count, centroid and bounding box.
pub fn body_summary(scene: &Scene, state: &State) -> serde_json::Value {
    let p = &state.particles;
    let bodies: Vec<_> = scene
        .bodies
        .iter()
        .enumerate()
        .map(|(b, body)| {
            let ids: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] as usize == b).collect();
            let n = ids.len().max(1) as f64;
            let mut c = [0.0; 2];
            let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
            for &i in &ids {
                for k in 0..2 {
                    c[k] += p.pos[i][k] / n;
                    lo[k] = lo[k].min(p.pos[i][k]);
                    hi[k] = hi[k].max(p.pos[i][k]);
                }
            }
            serde_json::json!({"name": body.name, "particles": ids.len(), "centroid": c, "min": lo, "max": hi})
        })
        .collect();
    bodies.into()
}

/// Headline numbers of a granular column collapse (Lube et al. 2005).
pub struct ColumnReport {
    body: u32,
    /// Initial left side (the wall), base (the floor), width L₀, height H₀.
    x0: f64,
    y0: f64,
    l0: f64,
    h0: f64,
    spacing: f64,
    /// Time of the early failure-plane measurement, ½·√(H₀/g).
    pub failure_time: f64,
    initial: Vec<[f64; 2]>,
}

impl ColumnReport {
    /// The report of body `name`, measured on the scene's initial particles.
    pub fn new(scene: &Scene, name: &str) -> Option<Self> {
        let body = scene.bodies.iter().position(|b| b.name == name)? as u32;
        let p = fill_bodies(scene);
        let pts: Vec<[f64; 2]> = (0..p.len())
            .filter(|&i| p.body[i] == body)
            .map(|i| p.pos[i])
            .collect();
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for q in &pts {
            for c in 0..2 {
                lo[c] = lo[c].min(q[c]);
                hi[c] = hi[c].max(q[c]);
            }
        }
        let g = scene.gravity[0].hypot(scene.gravity[1]).max(1e-12);
        let h0 = hi[1] - lo[1];
        Some(ColumnReport {
            body,
            x0: lo[0],
            y0: lo[1],
            l0: hi[0] - lo[0],
            h0,
            spacing: scene.bodies[body as usize].spacing,
            failure_time: 0.5 * (h0 / g).sqrt(),
            initial: p.pos.clone(),
        })
    }

    /// Angle to the horizontal of the early failure plane: from the toe
    /// (initial right-hand foot) to the first point of the initial top
    /// surface that moves faster than a tenth of the fastest particle.
    pub fn failure_angle(&self, state: &State, res: &StepResult) -> Option<f64> {
        let p = &state.particles;
        let ids: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] == self.body).collect();
        let speed = |i: usize| res.velocity[i][0].hypot(res.velocity[i][1]);
        let vmax = ids.iter().map(|&i| speed(i)).fold(0.0, f64::max);
        let top = self.y0 + self.h0 - 0.6 * self.spacing;
        let xb = ids
            .iter()
            .filter(|&&i| self.initial[i][1] >= top && speed(i) > 0.1 * vmax)
            .map(|&i| self.initial[i][0])
            .fold(f64::MAX, f64::min);
        let run = self.x0 + self.l0 - xb;
        (xb < f64::MAX && run > 0.0).then(|| (self.h0 / run).atan().to_degrees())
    }

    /// Runout and height are read off the particles that belong to the
    /// final mesh; isolated particles thrown ahead of the front do not count.
    pub fn summary(
        &self,
        state: &State,
        meshed: &[bool],
        failure_angle: Option<f64>,
    ) -> serde_json::Value {
        let p = &state.particles;
        let ids = (0..p.len()).filter(|&i| p.body[i] == self.body && meshed[i]);
        let runout = ids.clone().map(|i| p.pos[i][0]).fold(f64::MIN, f64::max) - self.x0;
        let height = ids.map(|i| p.pos[i][1]).fold(f64::MIN, f64::max) - self.y0;
        let a = self.h0 / self.l0;
        let lube = if a < 1.8 {
            1.2 * a
        } else {
            1.9 * a.powf(2.0 / 3.0)
        };
        serde_json::json!({
            "initial_width": self.l0,
            "initial_height": self.h0,
            "aspect_ratio": a,
            "runout": runout,
            "final_height": height,
            "normalised_runout": (runout - self.l0) / self.l0,
            "lube_normalised_runout": lube,
            "final_height_over_initial": height / self.h0,
            "failure_angle_deg": failure_angle,
        })
    }
}

/// `F/(c·B)` at first contact: F the body's force against its motion, B its
/// width across the motion, c the cohesion of the soil it touches.
pub fn bearing_capacity(
    scene: &Scene,
    state: &State,
    name: &str,
    forces: &[[f64; 2]],
) -> Option<f64> {
    let bi = state.rigid.iter().position(|r| r.name == name)?;
    let r = &state.rigid[bi];
    let v = r.velocity;
    let s = v[0].hypot(v[1]);
    let f = forces.get(bi)?;
    let force = -(f[0] * v[0] + f[1] * v[1]) / s;
    let material = scene.bodies.first().map(|b| material_of(scene, b))?;
    Some(force / (material.cohesion * r.width_across_motion()))
}
