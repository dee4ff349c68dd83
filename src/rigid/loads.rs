//! What a solved step says of the rigid bodies as mechanics: the resultant
//! load of contact forces on each body, and the bodies' terms of the step's
//! energy budget. The forces themselves come from the program's multipliers
//! ([`crate::assembly::contact`]).

use super::{Contact, Motion, Rigid};
use crate::mesh::NodeKey;

/// The force and moment of the soil on a rigid body.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BodyLoad {
    /// Resultant force.
    pub force: [f64; 2],
    /// Moment about the body's reference point (counter-clockwise positive).
    pub moment: f64,
}

/// Resultant force and moment on each body from the forces `p` on the soil
/// of each contact (the body feels `−p` at the contact point).
pub fn body_loads(contacts: &[Contact], bodies: &[Rigid], p: &[[f64; 2]]) -> Vec<BodyLoad> {
    let mut out = vec![BodyLoad::default(); bodies.len()];
    for (c, p) in contacts.iter().zip(p) {
        let b = &bodies[c.body as usize];
        let r = [c.point[0] - b.reference[0], c.point[1] - b.reference[1]];
        let l = &mut out[c.body as usize];
        l.force[0] -= p[0];
        l.force[1] -= p[1];
        l.moment -= r[0] * p[1] - r[1] * p[0];
    }
    out
}
/// A rigid body's motion over a step and the moment of the soil on it.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BodyStep {
    /// Velocity (solved for a free body, prescribed otherwise).
    pub velocity: [f64; 2],
    /// Angular velocity.
    pub omega: f64,
    /// Moment of the soil about the reference point.
    pub moment: f64,
}
/// Adds the rigid bodies' terms to a step's energy budget: free bodies'
/// inertia, weight and applied loads; prescribed bodies' power on the soil;
/// and the contact dissipation `−Σ p·(v − V − ω × r)` (`p` the force on the
/// soil node, `v(node)` its solved velocity).
pub fn body_energy(
    e: &mut crate::energy::EnergyBudget,
    bodies: &[Rigid],
    steps: &[BodyStep],
    contacts: &[Contact],
    p: &[[f64; 2]],
    v: &dyn Fn(NodeKey) -> Option<[f64; 2]>,
    dt: f64,
) {
    for (r, s) in bodies.iter().zip(steps) {
        let Motion::Free {
            mass,
            inertia,
            weight,
            force,
            moment,
        } = r.motion
        else {
            continue;
        };
        let (vn, w) = (
            [r.velocity[0], r.velocity[1], r.omega],
            [s.velocity[0], s.velocity[1], s.omega],
        );
        let m = [mass, mass, inertia];
        for k in 0..3 {
            let dv = w[k] - vn[k];
            e.inertia += m[k] * dv * w[k];
            e.kinetic_change += 0.5 * m[k] * (w[k] * w[k] - vn[k] * vn[k]);
            e.numerical_dissipation += 0.5 * m[k] * dv * dv;
        }
        let (vx, vy) = (s.velocity[0], s.velocity[1]);
        e.work_applied += dt * (force[0] * vx + force[1] * vy + moment * s.omega);
        e.work_gravity_bodies += dt * (weight[0] * vx + weight[1] * vy);
    }
    for (c, p) in contacts.iter().zip(p) {
        let b = c.body as usize;
        let (r, s) = (&bodies[b], &steps[b]);
        let vb = r.point_velocity(s.velocity, s.omega, c.point);
        let vs = v(c.node).unwrap_or(vb);
        let dv = [vs[0] - vb[0], vs[1] - vb[1]];
        e.dissipation_contact -= dt * (p[0] * dv[0] + p[1] * dv[1]);
        if !r.is_free() {
            e.work_driven += dt * (p[0] * vb[0] + p[1] * vb[1]);
        }
    }
}
