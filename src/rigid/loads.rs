//! What a solved step says of the rigid bodies as mechanics: the resultant
//! load of contact forces on each body, and the bodies' terms of the step's
//! energy budget. The forces themselves come from the program's multipliers
//! ([`crate::assembly::contact`]).

use super::{BodyContact, Contact, Motion, Rigid};
use crate::mesh::NodeKey;

/// The force and moment of the soil and the other rigid bodies on a rigid
/// body.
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

/// Adds to `loads` the forces of the contacts between rigid bodies: `p`
/// on body `a` of each contact (at its point `point_a`), `−p` on body `b`
/// (at `point_b`). A fixed floor's load then holds the weight of the free
/// body resting on it.
pub fn add_body_contact_loads(
    loads: &mut [BodyLoad],
    contacts: &[BodyContact],
    bodies: &[Rigid],
    p: &[[f64; 2]],
) {
    for (c, p) in contacts.iter().zip(p) {
        for (body, point, sign) in [(c.a, c.point_a, 1.0), (c.b, c.point_b, -1.0)] {
            let r = &bodies[body as usize];
            let lever = [point[0] - r.reference[0], point[1] - r.reference[1]];
            let f = [sign * p[0], sign * p[1]];
            let l = &mut loads[body as usize];
            l.force[0] += f[0];
            l.force[1] += f[1];
            l.moment += lever[0] * f[1] - lever[1] * f[0];
        }
    }
}

/// Adds the contacts between rigid bodies to a step's energy budget: the
/// dissipation `−Σ p·(v_a − v_b)` (`v` each body's velocity at its point
/// of the contact, the gap term `p_n g/Δt` included) and, for a body that
/// is not free, the power it drives into the other, `−p·v_a` or `+p·v_b`.
pub fn body_contact_energy(
    e: &mut crate::energy::EnergyBudget,
    bodies: &[Rigid],
    steps: &[BodyStep],
    contacts: &[BodyContact],
    p: &[[f64; 2]],
    dt: f64,
) {
    for (c, p) in contacts.iter().zip(p) {
        let velocity = |body: u32, point: [f64; 2]| {
            let s = &steps[body as usize];
            bodies[body as usize].point_velocity(s.velocity, s.omega, point)
        };
        let (va, vb) = (velocity(c.a, c.point_a), velocity(c.b, c.point_b));
        e.dissipation_contact -= dt * (p[0] * (va[0] - vb[0]) + p[1] * (va[1] - vb[1]));
        if !bodies[c.a as usize].is_free() {
            e.work_driven -= dt * (p[0] * va[0] + p[1] * va[1]);
        }
        if !bodies[c.b as usize].is_free() {
            e.work_driven += dt * (p[0] * vb[0] + p[1] * vb[1]);
        }
    }
}

/// A rigid body's motion over a step and the moment of the soil and the
/// other rigid bodies on it.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BodyStep {
    /// Velocity (solved for a free body, prescribed otherwise).
    pub velocity: [f64; 2],
    /// Angular velocity.
    pub omega: f64,
    /// Moment of the soil and the other rigid bodies about the reference
    /// point.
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
