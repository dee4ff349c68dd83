//! What the solved program says of the rigid bodies: the soil's forces and
//! moments on them, their solved motion, and their terms of the step's
//! energy budget.

use super::*;

/// Force of the soil on each rigid body from the contact multipliers
/// (`z_of(key)` returns the multipliers of a row group of the solved program).
pub fn body_forces(
    contacts: &[Contact],
    bodies: &[Rigid],
    dt: f64,
    z_of: &dyn Fn(RowKey) -> Option<Vec<f64>>,
) -> Vec<[f64; 2]> {
    let p = soil_contact_forces(contacts, bodies, dt, z_of);
    body_loads(contacts, bodies, &p)
        .into_iter()
        .map(|l| l.force)
        .collect()
}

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

/// Force on the soil node of each contact, `p = Σ_r z_r G_r`, from the
/// multipliers of the solved program.
pub fn soil_contact_forces(
    contacts: &[Contact],
    bodies: &[Rigid],
    dt: f64,
    z_of: &dyn Fn(RowKey) -> Option<Vec<f64>>,
) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity(contacts.len());
    for c in contacts {
        let rows = rows_of(c, &bodies[c.body as usize], dt);
        let mut z = Vec::with_capacity(rows.rows);
        for sub in 0..rows.n_cones {
            z.extend(z_of(RowKey::Contact(c.node, c.body, sub as u8)).unwrap_or_default());
        }
        z.resize(rows.rows, 0.0);
        let mut p = [0.0; 2];
        contact_force::<D2>(&rows, &z, &mut p);
        out.push(p);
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

/// Each body's velocity over the step: a free body's from its solved
/// columns (`x(key)`; a body absent from the program keeps its velocity),
/// a prescribed body's as driven. Moments are left zero.
pub fn body_steps(bodies: &[Rigid], x: &dyn Fn(ColKey) -> Option<f64>) -> Vec<BodyStep> {
    bodies
        .iter()
        .enumerate()
        .map(|(b, r)| {
            if !r.is_free() {
                return BodyStep {
                    velocity: r.velocity,
                    ..Default::default()
                };
            }
            let c = |k: u8, old: f64| x(ColKey::Body(b as u32, k)).unwrap_or(old);
            BodyStep {
                velocity: [c(0, r.velocity[0]), c(1, r.velocity[1])],
                omega: c(2, r.omega),
                moment: 0.0,
            }
        })
        .collect()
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
