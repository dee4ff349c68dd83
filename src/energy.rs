//! The discrete energy budget of a step.
//!
//! Multiplying the step's optimality conditions by the solved velocities
//! (`P x + q + Aᵀz = 0` times `x`, with `Ax + s = b`) gives, for the
//! backward-Euler velocity-form program of docs/design.md §2.7,
//!
//! `(v − vₙ)ᵀM v = Δt·(fᵀv + W_driven − D_plastic − D_contact + zᵀs)`,
//!
//! summed over the program's soil nodes and free rigid bodies, where
//! `(v − vₙ)ᵀM v = ½vᵀMv − ½vₙᵀMvₙ + ½(v − vₙ)ᵀM(v − vₙ)` (the change of
//! kinetic energy plus backward Euler's numerical dissipation), `f` the
//! gravity and applied loads, `W_driven = Σ p·V` the power of prescribed
//! bodies on the soil, `D_plastic` the dissipation function of the solved
//! strain rates (the program's own objective terms, `σ·Ēv + zᵀs` per
//! stress point), `D_contact = −Σ p·(v − V − ω × r) + zᵀs` over the
//! contacts (the interface's objective terms and the gap term `p_n g/Δt`
//! of gaps closing within the step), and `zᵀs` the complementarity gap the
//! interior point leaves: zero at an exact optimum, of the order of the
//! solver's tolerance at its answer. Written with the multipliers alone
//! (`σ·Ēv`, `−p·Δv`), the dissipations carried `−zᵀs` and came out
//! negative for a body at rest — a cohesionless fill dissipates exactly
//! nothing, yet read −1.3e-9 J a step. The identity holds to the solver's
//! residuals; [`EnergyBudget::residual`] measures how well.

/// One step's energy terms (energies: powers × Δt).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnergyBudget {
    /// `(v − vₙ)ᵀM v`, soil nodes and free bodies.
    pub inertia: f64,
    /// `½vᵀMv − ½vₙᵀMvₙ` over the program's nodes and free bodies.
    pub kinetic_change: f64,
    /// Backward Euler's `½(v − vₙ)ᵀM(v − vₙ)`.
    pub numerical_dissipation: f64,
    /// `Δt·gᵀMv` on the soil.
    pub work_gravity_soil: f64,
    /// `Δt·(M g)·V` on the free bodies.
    pub work_gravity_bodies: f64,
    /// `Δt·(F·V + M_a ω)` of the applied loads on free bodies.
    pub work_applied: f64,
    /// `Δt·Σ p·V` of prescribed bodies on the soil and on free rigid bodies.
    pub work_driven: f64,
    /// `Δt·D_plastic`.
    pub dissipation_plastic: f64,
    /// `Δt·D_contact`.
    pub dissipation_contact: f64,
    /// `Δt·zᵀs`: the interior point's complementarity gap, the energy the
    /// solver's tolerance lets into the step (≥ 0; zero at an exact optimum).
    #[serde(default)]
    pub solver_gap: f64,
}

impl EnergyBudget {
    /// `Δt·(fᵀv + W_driven − D_plastic − D_contact)`.
    pub fn right_side(&self) -> f64 {
        self.work_gravity_soil + self.work_gravity_bodies + self.work_applied + self.work_driven
            - self.dissipation_plastic
            - self.dissipation_contact
            + self.solver_gap
    }

    /// The sum of the magnitudes of all terms: the yardstick of a step's
    /// residual.
    pub fn scale(&self) -> f64 {
        self.inertia.abs()
            + self.work_gravity_soil.abs()
            + self.work_gravity_bodies.abs()
            + self.work_applied.abs()
            + self.work_driven.abs()
            + self.dissipation_plastic.abs()
            + self.dissipation_contact.abs()
            + self.solver_gap.abs()
    }

    /// `|inertia − right side|` relative to [`EnergyBudget::scale`] (0 when
    /// every term vanishes).
    pub fn residual(&self) -> f64 {
        let scale = self.scale();
        if scale == 0.0 {
            0.0
        } else {
            (self.inertia - self.right_side()).abs() / scale
        }
    }

    /// `|inertia − right side|`: the absolute misfit, the one figure that
    /// means anything at rest, where every term is solver noise.
    pub fn misfit(&self) -> f64 {
        (self.inertia - self.right_side()).abs()
    }

    /// Adds a lumped node of mass `m`, old velocity `vn`, new `v`, under
    /// gravity `g`, for a step `dt` (inertia counted only when `inertia`).
    pub fn add_node(
        &mut self,
        m: f64,
        vn: [f64; 2],
        v: [f64; 2],
        g: [f64; 2],
        dt: f64,
        inertia: bool,
    ) {
        if inertia {
            for c in 0..2 {
                let dv = v[c] - vn[c];
                self.inertia += m * dv * v[c];
                self.kinetic_change += 0.5 * m * (v[c] * v[c] - vn[c] * vn[c]);
                self.numerical_dissipation += 0.5 * m * dv * dv;
            }
        }
        self.work_gravity_soil += dt * m * (g[0] * v[0] + g[1] * v[1]);
    }
}
