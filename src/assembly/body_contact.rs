//! The contacts between rigid bodies in the conic program: each candidate
//! of [`crate::rigid::detect_bodies`] gives a kernel contact cone on the
//! relative velocity of its two bodies at the contact point, and the forces
//! are read back from its multipliers.
//!
//! These rows involve rigid bodies only, so they are assembled once per
//! step beside the free bodies' own terms (rank 0, not once per part), and
//! their keys ([`RowKey::Bodies`]) put them in a canonical order.

use super::{closing_rate, contact_multipliers, ColKey, PartAssembly, RowKey};
use crate::rigid::{effective_interface, BodyContact, Rigid};
use crate::scene::Interface;
use pfem_kernels::{contact_force, contact_rows, ContactCone, ContactRows, D2};

/// The contact law between two rigid bodies: that of the interface of the
/// pair's non-free body (a floor's, a wall's: the surface a free body
/// lands on, slides along or rests against), frictionless between two free
/// bodies.
///
/// A smooth interface is frictionless, Coulomb friction is Coulomb's (as
/// rough from [`crate::rigid::ROUGH_FRICTION`] on), a rough interface ties
/// the tangential velocity of touching bodies ([`BodyContact::touching`];
/// frictionless while a gap is still open, as for soil nodes). An adhesive
/// interface is frictionless here: its limit is a share of the soil's
/// cohesion, and between two rigid bodies there is no soil.
pub fn body_contact_cone(bodies: &[Rigid], c: &BodyContact) -> ContactCone {
    let (a, b) = (&bodies[c.a as usize], &bodies[c.b as usize]);
    let interface = match (a.is_free(), b.is_free()) {
        (true, false) => b.interface,
        (false, true) => a.interface,
        _ => Interface::Smooth,
    };
    match effective_interface(interface) {
        Interface::Smooth | Interface::Adhesion(_) => ContactCone::Frictionless,
        Interface::Rough if c.touching => ContactCone::Rough,
        Interface::Rough => ContactCone::Frictionless,
        Interface::Friction(mu) => ContactCone::Coulomb { mu },
    }
}

/// The kernel rows of a contact between rigid bodies, `s = G (v_a − v_b) +
/// g/Δt ∈ K`, with a non-free body's velocity moved into the constant
/// (`h ± G V`); a free body's stays an unknown. An overlap or a gap of
/// round-off size enters with a zero gap rate, as a soil contact's does
/// ([`closing_rate`]).
fn rows_of(c: &BodyContact, bodies: &[Rigid], dt: f64) -> ContactRows {
    let t = c.tangent();
    let rate = closing_rate(c.gap, c.point_a, dt);
    let mut rows = contact_rows::<D2>(body_contact_cone(bodies, c), &c.normal, &t, rate);
    for (body, sign) in [(c.a, 1.0), (c.b, -1.0)] {
        let r = &bodies[body as usize];
        if r.is_free() {
            continue;
        }
        for k in 0..rows.rows {
            rows.h[k] += sign * (rows.g[k][0] * r.velocity[0] + rows.g[k][1] * r.velocity[1]);
        }
    }
    rows
}

/// Rows of the contacts between rigid bodies: `s = G (v_a − v_b) + g/Δt`,
/// `v` a body's velocity at its contact point (`V + ω × r` for a free
/// body, `r` from its reference point to its point of the contact). In
/// Clarabel's form a free body's columns gain `∓G` on `V` and
/// `∓G·(−r_y, r_x)` on `ω` (`−` for `a`, `+` for `b`). The multipliers
/// give the force on `a`, `p = Σ z G`, and `−p` on `b`.
///
/// Emit it **once** per step, like [`super::assemble_free_bodies`].
pub fn assemble_body_contacts(contacts: &[BodyContact], bodies: &[Rigid], dt: f64) -> PartAssembly {
    let mut out = PartAssembly::default();
    for c in contacts {
        let rows = rows_of(c, bodies, dt);
        debug_assert_eq!(rows.n_aux, 0, "no auxiliary between rigid bodies");
        let mut r0 = 0;
        for (sub, cone) in rows.cones().iter().enumerate() {
            let d = cone.dim();
            out.begin_group(
                RowKey::Bodies(c.a, c.b, c.feature, sub as u8),
                *cone,
                &rows.h[r0..r0 + d],
            );
            for r in 0..d {
                let g = rows.g[r0 + r];
                for (body, point, sign) in [(c.a, c.point_a, 1.0), (c.b, c.point_b, -1.0)] {
                    let rb = &bodies[body as usize];
                    if !rb.is_free() {
                        continue;
                    }
                    let lever = [point[0] - rb.reference[0], point[1] - rb.reference[1]];
                    out.push(r as u8, ColKey::Body(body, 0), -sign * g[0]);
                    out.push(r as u8, ColKey::Body(body, 1), -sign * g[1]);
                    out.push(
                        r as u8,
                        ColKey::Body(body, 2),
                        -sign * (-g[0] * lever[1] + g[1] * lever[0]),
                    );
                }
            }
            r0 += d;
        }
    }
    out
}

/// Force on body `a` of each contact between rigid bodies, `p = Σ_r z_r
/// G_r`, from the multipliers of the solved program (`z_of(key)`); body
/// `b` feels `−p`.
pub fn body_contact_forces(
    contacts: &[BodyContact],
    bodies: &[Rigid],
    dt: f64,
    z_of: &dyn Fn(RowKey) -> Option<Vec<f64>>,
) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity(contacts.len());
    for c in contacts {
        let rows = rows_of(c, bodies, dt);
        let z = contact_multipliers(&rows, |sub| RowKey::Bodies(c.a, c.b, c.feature, sub), z_of);
        let mut p = [0.0; 2];
        contact_force::<D2>(&rows, &z, &mut p);
        out.push(p);
    }
    out
}
