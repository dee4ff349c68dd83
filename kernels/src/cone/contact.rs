//! Contact cones between soil nodes and rigid bodies, in kinematic
//! (velocity) form.
//!
//! A contact between a soil node and a rigid body with outward unit normal
//! `n` (`D` entries) and orthonormal tangent basis `t` (`D − 1` vectors of
//! `D` entries) acts on the relative velocity `Δv = v_soil − V_body` and the
//! gap rate `g/Δt` (`g ≥ 0` the current normal gap). It contributes rows
//!
//! `s = G Δv + H u + h ∈ K`
//!
//! with at most one auxiliary variable `u` per contact, and an objective term
//! `c u`. In Clarabel's form `A x + s = b` the rows enter as `A = −[G, H]`,
//! `b = h`, so the stationarity condition `P x + q + Aᵀz = 0` on the soil
//! velocities gains `−Gᵀz`: the contact force **on the soil** is
//! `p = Σ_r z_r G_r` ([`contact_force`]), the force on the body is `−p`.
//! This is the same sign convention as [`super::stress_from_multipliers`].
//!
//! For a body moving at a prescribed velocity `V`, the caller writes the rows
//! on `v_soil` by moving `−G V` into the constant: `h' = h − G V`.

use super::ConeKind;
use crate::dim::Dim;

/// Most rows one contact emits (3-D adhesive: 1 + 3).
pub const MAX_CONTACT_ROWS: usize = 4;

/// The contact law between a soil node and a rigid body.
///
/// Dual (force) sets, with `p_n = p·n`, `p_t = (p·t_i)_i`:
///
/// | variant | force set | kinematic rows |
/// |---|---|---|
/// | `Frictionless` | `p_n ≥ 0`, `p_t = 0` | `nᵀΔv + g/Δt ∈ R₊` |
/// | `Coulomb { mu }` | `‖p_t‖ ≤ μ p_n` | `(nᵀΔv + g/Δt, μ tᵀΔv) ∈ SOC(D)` |
/// | `Adhesive { limit }` | `‖p_t‖ ≤ limit`, `p_n ≥ 0` | `nᵀΔv + g/Δt ∈ R₊`, `(u, tᵀΔv) ∈ SOC(D)`, objective `limit·u` |
/// | `Rough` | `p_n ≥ 0`, `p_t` free | `nᵀΔv + g/Δt ∈ R₊`, `tᵀΔv = 0` |
///
/// Coulomb friction is associated: a sliding contact opens at the rate
/// `nᵀΔv + g/Δt = μ ‖tᵀΔv‖`, i.e. it dilates by `μ‖tᵀΔv‖Δt` per step
/// (vanishing with Δt). The adhesive (Tresca) interface dissipates
/// `limit·‖tᵀΔv‖` through its auxiliary variable `u ≥ ‖tᵀΔv‖`; `limit` is
/// a force, e.g. the adhesion `a` times the contact length (2-D) or area
/// (3-D) attributed to the node (docs/design.md §3.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactCone {
    /// No friction: only the normal non-penetration row.
    Frictionless,
    /// Associated Coulomb friction with coefficient `mu = tan δ ≥ 0`.
    Coulomb {
        /// Friction coefficient μ ≥ 0.
        mu: f64,
    },
    /// Adhesive (Tresca) interface: tangential force at most `limit ≥ 0`,
    /// no tension.
    Adhesive {
        /// Tangential force limit (a force, not a stress), ≥ 0.
        limit: f64,
    },
    /// Fully rough: tangential relative velocity tied to zero, no tension.
    Rough,
}

/// Rows of one contact: `s = G Δv + H u + h ∈ K`, objective `c u`.
///
/// Only the first `rows` entries of `g`, `h`, `h_aux` and the first
/// `n_cones` entries of `cones` are meaningful; each `g[r]` uses its first
/// `D` entries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactRows {
    /// Number of rows `m ≤ MAX_CONTACT_ROWS`.
    pub rows: usize,
    /// Cone blocks in row order (`n_cones` of them, dimensions summing to `rows`).
    pub cones: [ConeKind; 2],
    /// Number of cone blocks.
    pub n_cones: usize,
    /// `G_r`: the row's coefficients on `Δv` (`D` entries used).
    pub g: [[f64; 3]; MAX_CONTACT_ROWS],
    /// `h_r`: the row's constant (the gap rate `g/Δt` in the normal row).
    pub h: [f64; MAX_CONTACT_ROWS],
    /// Number of auxiliary variables `u` (0 or 1).
    pub n_aux: usize,
    /// `H_r`: the row's coefficient on the auxiliary `u` (zero when `n_aux = 0`).
    pub h_aux: [f64; MAX_CONTACT_ROWS],
    /// Objective coefficient `c` of the auxiliary (`limit` for `Adhesive`, else 0).
    pub objective: f64,
}

impl ContactRows {
    /// The cone blocks, in row order.
    pub fn cones(&self) -> &[ConeKind] {
        &self.cones[..self.n_cones]
    }

    /// Slacks `s = G Δv + H u + h` for relative velocity `dv` (`D` entries)
    /// and auxiliaries `aux` (`n_aux` entries); `s` receives `rows` entries.
    pub fn slacks<Dm: Dim>(&self, dv: &[f64], aux: &[f64], s: &mut [f64]) {
        for (r, sr) in s[..self.rows].iter_mut().enumerate() {
            let mut v = self.h[r];
            for (g, x) in self.g[r][..Dm::D].iter().zip(dv) {
                v += g * x;
            }
            if self.n_aux > 0 {
                v += self.h_aux[r] * aux[0];
            }
            *sr = v;
        }
    }
}

/// Kinematic rows of one contact (see [`ContactCone`] for the table).
///
/// - `normal`: the body's outward unit normal `n`, `D` entries;
/// - `tangents`: `D − 1` orthonormal tangents, `(D−1) × D` row-major;
/// - `gap_rate`: `g/Δt` (`g ≥ 0` the current gap, Δt the step).
///
/// Row order: the normal row first, then the tangential rows (`Coulomb`:
/// one `SOC(D)` block `(nᵀΔv + g/Δt, μ t₁ᵀΔv, …)`; `Adhesive`: `R₊(1)` then
/// `SOC(D)` `(u, t₁ᵀΔv, …)`; `Rough`: `R₊(1)` then `Zero(D−1)`). No heap
/// allocation.
///
/// # Panics
/// If `mu` or `limit` is negative or not finite. In debug builds, if `n` and
/// `t` are not orthonormal (to 1e-10).
pub fn contact_rows<Dm: Dim>(
    cone: ContactCone,
    normal: &[f64],
    tangents: &[f64],
    gap_rate: f64,
) -> ContactRows {
    let d = Dm::D;
    debug_assert!(frame_is_orthonormal(d, normal, tangents));
    let mut out = ContactRows {
        rows: 0,
        cones: [ConeKind::Zero(0); 2],
        n_cones: 0,
        g: [[0.0; 3]; MAX_CONTACT_ROWS],
        h: [0.0; MAX_CONTACT_ROWS],
        n_aux: 0,
        h_aux: [0.0; MAX_CONTACT_ROWS],
        objective: 0.0,
    };
    // normal row
    out.g[0][..d].copy_from_slice(&normal[..d]);
    out.h[0] = gap_rate;
    let tangent = |k: usize| &tangents[k * d..(k + 1) * d];
    match cone {
        ContactCone::Frictionless => {
            out.rows = 1;
            out.cones[0] = ConeKind::Nonnegative(1);
            out.n_cones = 1;
        }
        ContactCone::Coulomb { mu } => {
            assert!(
                mu.is_finite() && mu >= 0.0,
                "friction coefficient must be >= 0, got {mu}"
            );
            for k in 0..d - 1 {
                for (g, t) in out.g[1 + k][..d].iter_mut().zip(tangent(k)) {
                    *g = mu * t;
                }
            }
            out.rows = d;
            out.cones[0] = ConeKind::SecondOrder(d);
            out.n_cones = 1;
        }
        ContactCone::Adhesive { limit } => {
            assert!(
                limit.is_finite() && limit >= 0.0,
                "adhesion limit must be >= 0, got {limit}"
            );
            // row 1: u; rows 2..: tᵀΔv
            out.h_aux[1] = 1.0;
            for k in 0..d - 1 {
                out.g[2 + k][..d].copy_from_slice(tangent(k));
            }
            out.rows = 1 + d;
            out.cones = [ConeKind::Nonnegative(1), ConeKind::SecondOrder(d)];
            out.n_cones = 2;
            out.n_aux = 1;
            out.objective = limit;
        }
        ContactCone::Rough => {
            for k in 0..d - 1 {
                out.g[1 + k][..d].copy_from_slice(tangent(k));
            }
            out.rows = d;
            out.cones = [ConeKind::Nonnegative(1), ConeKind::Zero(d - 1)];
            out.n_cones = 2;
        }
    }
    out
}

fn frame_is_orthonormal(d: usize, n: &[f64], t: &[f64]) -> bool {
    let vec = |k: usize| {
        if k == 0 {
            &n[..d]
        } else {
            &t[(k - 1) * d..k * d]
        }
    };
    (0..d).all(|a| {
        (0..d).all(|b| {
            let dot: f64 = vec(a).iter().zip(vec(b)).map(|(x, y)| x * y).sum();
            (dot - if a == b { 1.0 } else { 0.0 }).abs() < 1e-10
        })
    })
}

/// Contact force on the soil node, `p = Σ_r z_r G_r`, from the multipliers
/// `z` (`rows` entries) of the contact's rows, with Clarabel's sign
/// convention (`P x + q + Aᵀz = 0`, rows entering as `A = −[G, H]`); the
/// body receives `−p`. `force` receives `D` entries.
///
/// At an optimum `z ∈ K*` and, for `Adhesive`, `z_u = limit` (stationarity
/// in `u`), so `p` lies in the force set of [`ContactCone`]:
/// `p_n = z_0 ≥ 0`, and `‖p_t‖ ≤ μ p_n` (Coulomb) or `≤ limit` (Adhesive).
pub fn contact_force<Dm: Dim>(rows: &ContactRows, z: &[f64], force: &mut [f64]) {
    let d = Dm::D;
    force[..d].fill(0.0);
    for (gr, zr) in rows.g[..rows.rows].iter().zip(z) {
        for (f, g) in force[..d].iter_mut().zip(gr) {
            *f += zr * g;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::{D2, D3};
    use crate::testing::Lcg;

    /// A random orthonormal frame `(n, t)` in `Dm` (Gram–Schmidt).
    fn frame<Dm: Dim>(rng: &mut Lcg) -> ([f64; 3], [f64; 6]) {
        let d = Dm::D;
        let mut v = [[0.0; 3]; 3];
        for k in 0..d {
            loop {
                rng.fill(&mut v[k][..d], -1.0, 1.0);
                for j in 0..k {
                    let p: f64 = (0..d).map(|i| v[k][i] * v[j][i]).sum();
                    for i in 0..d {
                        v[k][i] -= p * v[j][i];
                    }
                }
                let nrm: f64 = v[k][..d].iter().map(|x| x * x).sum::<f64>().sqrt();
                if nrm > 0.1 {
                    for x in &mut v[k][..d] {
                        *x /= nrm;
                    }
                    break;
                }
            }
        }
        let mut t = [0.0; 6];
        for k in 1..d {
            t[(k - 1) * d..k * d].copy_from_slice(&v[k][..d]);
        }
        (v[0], t)
    }

    /// Relative velocity `α n + Σ β_k t_k`.
    fn compose(d: usize, n: &[f64], t: &[f64], a: f64, b: &[f64]) -> [f64; 3] {
        let mut dv = [0.0; 3];
        for i in 0..d {
            dv[i] = a * n[i] + (0..d - 1).map(|k| b[k] * t[k * d + i]).sum::<f64>();
        }
        dv
    }

    fn margins(rows: &ContactRows, s: &[f64]) -> f64 {
        let mut off = 0;
        let mut m = f64::INFINITY;
        for k in rows.cones() {
            m = m.min(k.margin(&s[off..]));
            off += k.dim();
        }
        assert_eq!(off, rows.rows);
        m
    }

    const MU: f64 = 0.4;
    const LIMIT: f64 = 2.5;
    const LAWS: [ContactCone; 4] = [
        ContactCone::Frictionless,
        ContactCone::Coulomb { mu: MU },
        ContactCone::Adhesive { limit: LIMIT },
        ContactCone::Rough,
    ];

    fn check_kinematics<Dm: Dim>(seed: u64) {
        let d = Dm::D;
        let mut rng = Lcg::new(seed);
        for _ in 0..50 {
            let (n, t) = frame::<Dm>(&mut rng);
            let gap_rate = rng.uniform(0.0, 0.5);
            let mut beta = [0.0; 2];
            rng.fill(&mut beta[..d - 1], -1.0, 1.0);
            let bnorm = beta[..d - 1].iter().map(|x| x * x).sum::<f64>().sqrt();
            for law in LAWS {
                let rows = contact_rows::<Dm>(law, &n, &t[..(d - 1) * d], gap_rate);
                let mut s = [0.0; MAX_CONTACT_ROWS];
                let eval = |dv: &[f64], u: f64, s: &mut [f64]| {
                    rows.slacks::<Dm>(dv, &[u], s);
                    margins(&rows, &s[..rows.rows])
                };
                // separating: normal opening well beyond any tangential part
                let tangential = if law == ContactCone::Rough {
                    [0.0; 2]
                } else {
                    beta
                };
                let dv = compose(d, &n, &t, 2.0 * bnorm + 0.1, &tangential);
                let m = eval(&dv, 2.0 * bnorm + 0.1, &mut s);
                if law == ContactCone::Rough {
                    assert!(s[0] > 0.0 && s[1..rows.rows].iter().all(|v| v.abs() < 1e-14));
                } else {
                    assert!(m > 0.0, "{law:?}: separating margin {m}");
                }
                // penetrating: normal closing faster than the gap allows
                let dv = compose(d, &n, &t, -gap_rate - 0.2, &tangential);
                assert!(
                    eval(&dv, 2.0 * bnorm + 0.1, &mut s) < 0.0,
                    "{law:?}: penetration accepted"
                );
                assert!(s[0] < 0.0);
                // tied tangential velocity violated for Rough
                if law == ContactCone::Rough {
                    let dv = compose(d, &n, &t, 1.0, &beta);
                    assert!(eval(&dv, 0.0, &mut s) < -1e-3);
                }
            }
            // Coulomb boundary: nᵀΔv + g/Δt = μ‖tᵀΔv‖
            let rows =
                contact_rows::<Dm>(ContactCone::Coulomb { mu: MU }, &n, &t[..(d - 1) * d], 0.0);
            let dv = compose(d, &n, &t, MU * bnorm, &beta);
            let mut s = [0.0; MAX_CONTACT_ROWS];
            rows.slacks::<Dm>(&dv, &[], &mut s);
            assert!(margins(&rows, &s[..rows.rows]).abs() < 1e-14);
            // |tᵀΔv| = (nᵀΔv)/μ (brief's statement of the boundary, 2-D form)
            let tv: f64 = (0..d - 1)
                .map(|k| (0..d).map(|i| t[k * d + i] * dv[i]).sum::<f64>().powi(2))
                .sum::<f64>()
                .sqrt();
            let nv: f64 = (0..d).map(|i| n[i] * dv[i]).sum();
            assert!((tv - nv / MU).abs() < 1e-13);
            // adhesive objective at its optimum u = ‖tᵀΔv‖ is limit·‖tᵀΔv‖
            let rows = contact_rows::<Dm>(
                ContactCone::Adhesive { limit: LIMIT },
                &n,
                &t[..(d - 1) * d],
                0.1,
            );
            let dv = compose(d, &n, &t, 0.5, &beta);
            rows.slacks::<Dm>(&dv, &[bnorm], &mut s);
            assert!(margins(&rows, &s[..rows.rows]).abs() < 1e-14);
            assert!((rows.objective * bnorm - LIMIT * bnorm).abs() < 1e-15);
            rows.slacks::<Dm>(&dv, &[0.99 * bnorm], &mut s);
            assert!(margins(&rows, &s[..rows.rows]) < 0.0);
        }
    }

    #[test]
    fn contact_kinematics_2d() {
        check_kinematics::<D2>(51);
    }

    #[test]
    fn contact_kinematics_3d() {
        check_kinematics::<D3>(52);
    }

    /// Dual multipliers on the boundary of `K*` give forces on the boundary
    /// of the physical force set, and `zᵀs = p·Δv + z_0 g/Δt (+ z_u u)`.
    fn check_forces<Dm: Dim>(seed: u64) {
        let d = Dm::D;
        let mut rng = Lcg::new(seed);
        for _ in 0..50 {
            let (n, t) = frame::<Dm>(&mut rng);
            let split = |p: &[f64]| {
                let pn: f64 = (0..d).map(|i| p[i] * n[i]).sum();
                let pt: f64 = (0..d - 1)
                    .map(|k| (0..d).map(|i| p[i] * t[k * d + i]).sum::<f64>().powi(2))
                    .sum::<f64>()
                    .sqrt();
                (pn, pt)
            };
            let z0 = rng.uniform(0.1, 2.0);
            let mut w = [0.0; 2];
            rng.fill(&mut w[..d - 1], -1.0, 1.0);
            let wn = w[..d - 1].iter().map(|x| x * x).sum::<f64>().sqrt();
            let mut p = [0.0; 3];
            for law in LAWS {
                let rows = contact_rows::<Dm>(law, &n, &t[..(d - 1) * d], 0.3);
                let mut z = [0.0; MAX_CONTACT_ROWS];
                z[0] = z0;
                match law {
                    ContactCone::Frictionless => {}
                    ContactCone::Coulomb { .. } => {
                        for k in 0..d - 1 {
                            z[1 + k] = z0 * w[k] / wn; // on ∂SOC
                        }
                    }
                    ContactCone::Adhesive { limit } => {
                        z[1] = limit; // stationarity in u
                        for k in 0..d - 1 {
                            z[2 + k] = limit * w[k] / wn;
                        }
                    }
                    ContactCone::Rough => {
                        for k in 0..d - 1 {
                            z[1 + k] = 5.0 * w[k]; // free
                        }
                    }
                }
                contact_force::<Dm>(&rows, &z[..rows.rows], &mut p);
                let (pn, pt) = split(&p);
                assert!((pn - z0).abs() < 1e-14, "{law:?}: p_n = {pn}");
                match law {
                    ContactCone::Frictionless => assert!(pt < 1e-14),
                    ContactCone::Coulomb { mu } => assert!((pt - mu * pn).abs() < 1e-14),
                    ContactCone::Adhesive { limit } => assert!((pt - limit).abs() < 1e-14),
                    ContactCone::Rough => assert!((pt - 5.0 * wn).abs() < 1e-13),
                }
                // complementarity bookkeeping: zᵀs = p·Δv + z_0·g/Δt + z_u·u
                let mut dv = [0.0; 3];
                rng.fill(&mut dv[..d], -1.0, 1.0);
                let u = 0.7;
                let mut s = [0.0; MAX_CONTACT_ROWS];
                rows.slacks::<Dm>(&dv, &[u], &mut s);
                let zs: f64 = z[..rows.rows].iter().zip(&s).map(|(a, b)| a * b).sum();
                let pv: f64 = (0..d).map(|i| p[i] * dv[i]).sum();
                let zu = if rows.n_aux > 0 { z[1] * u } else { 0.0 };
                assert!((zs - (pv + z0 * 0.3 + zu)).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn contact_forces_2d() {
        check_forces::<D2>(53);
    }

    #[test]
    fn contact_forces_3d() {
        check_forces::<D3>(54);
    }

    #[test]
    fn contact_row_layout() {
        let n = [0.0, 1.0];
        let t = [1.0, 0.0];
        let r = contact_rows::<D2>(ContactCone::Coulomb { mu: 0.5 }, &n, &t, 0.2);
        assert_eq!(r.cones(), &[ConeKind::SecondOrder(2)]);
        assert_eq!((r.rows, r.n_aux), (2, 0));
        assert_eq!(r.g[1][..2], [0.5, 0.0]);
        assert_eq!(r.h[..2], [0.2, 0.0]);
        let r = contact_rows::<D3>(
            ContactCone::Adhesive { limit: 1.0 },
            &[0.0, 0.0, 1.0],
            &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            0.0,
        );
        assert_eq!(
            r.cones(),
            &[ConeKind::Nonnegative(1), ConeKind::SecondOrder(3)]
        );
        assert_eq!((r.rows, r.n_aux, r.objective), (4, 1, 1.0));
        let r = contact_rows::<D3>(
            ContactCone::Rough,
            &[0.0, 0.0, 1.0],
            &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            0.0,
        );
        assert_eq!(r.cones(), &[ConeKind::Nonnegative(1), ConeKind::Zero(2)]);
    }

    #[test]
    #[should_panic(expected = "friction coefficient")]
    fn negative_friction_is_rejected() {
        contact_rows::<D2>(
            ContactCone::Coulomb { mu: -0.1 },
            &[0.0, 1.0],
            &[1.0, 0.0],
            0.0,
        );
    }
}
