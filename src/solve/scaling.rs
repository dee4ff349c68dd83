//! The unit-free program: columns, rows and objective are scaled before the
//! program reaches Clarabel and the solution is scaled back after, so that
//! the solver's tolerances — absolute floors on the gap and the residuals —
//! act on dimensionless numbers and a scene gives the same answer in any
//! consistent system of units (docs/design.md §2.4).
//!
//! With `x = D x̂`, rows scaled by `R⁻¹` (one factor per cone block) and the
//! objective by `1/σ`, Clarabel solves
//!
//! ```text
//! min ½ x̂ᵀ (D P D/σ) x̂ + (D q/σ)ᵀ x̂   s.t.  R⁻¹A D x̂ + ŝ = R⁻¹ b,  ŝ ∈ K
//! ```
//!
//! and `x = D x̂`, `s = R ŝ`, `z = σ R⁻¹ ẑ`, objective `σ·ô`: the same
//! optimality conditions `P x + q + Aᵀz = 0`. `D` is the physical unit of
//! each column (a reference velocity `V` for velocities, `V·L` for the
//! per-stress-point auxiliaries, whose rows are strain rates integrated over
//! an area, `V/L` for an angular velocity), with the reference length `L`
//! the finest nominal particle spacing and `V` the fastest driven body or
//! `√(|g| L)`. `R` and `σ` are read off the column-scaled data: the largest
//! coefficient of each cone block, and the largest objective coefficient.
//! Each is a quantity of the block's (objective's) own units, so the scaled
//! program is the same numbers in any units.

use crate::assembly::ColKey;
use crate::program::ConicProgram;
use crate::scene::{MotionKind, Scene};
use clarabel::algebra::CscMatrix;

/// Reference quantities of a scene: the units the program is made
/// dimensionless with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// Reference length `L`: the finest nominal particle spacing.
    pub length: f64,
    /// Reference velocity `V`: the fastest prescribed rigid-body speed, or
    /// `√(|g| L)` where that is larger, or `L/Δt` when both are zero.
    pub velocity: f64,
}

impl Units {
    /// The reference quantities of `scene` (validated: spacings positive).
    pub fn of(scene: &Scene) -> Units {
        let length = scene
            .bodies
            .iter()
            .flat_map(|b| std::iter::once(b.spacing).chain(b.refine.iter().map(|r| r.spacing)))
            .fold(f64::INFINITY, f64::min);
        let length = if length.is_finite() && length > 0.0 {
            length
        } else {
            1.0
        };
        let driven = scene
            .rigid_bodies
            .iter()
            .filter(|r| r.motion == MotionKind::Prescribed)
            .flat_map(|r| {
                let table = r
                    .velocity_table
                    .iter()
                    .flatten()
                    .map(|row| row[1].hypot(row[2]));
                std::iter::once(r.velocity[0].hypot(r.velocity[1])).chain(table)
            })
            .fold(0.0, f64::max);
        let falling = (scene.gravity[0].hypot(scene.gravity[1]) * length).sqrt();
        let velocity = driven.max(falling);
        let velocity = if velocity > 0.0 && velocity.is_finite() {
            velocity
        } else {
            length / scene.time.dt
        };
        Units { length, velocity }
    }

    /// Unit of a program column.
    fn of_column(&self, key: &ColKey) -> f64 {
        match key {
            ColKey::Vel(..) | ColKey::ContactAux(..) | ColKey::Body(_, 0 | 1) => self.velocity,
            ColKey::Body(..) => self.velocity / self.length,
            ColKey::Aux(..) => self.velocity * self.length,
        }
    }
}

/// The scaling of one program (`D`, `R`, `σ` of the module text).
#[derive(Debug, Clone)]
pub struct Scaling {
    /// Column units `D`.
    col: Vec<f64>,
    /// Row factors `R` (equal within a cone block).
    row: Vec<f64>,
    /// Objective factor `σ`.
    objective: f64,
}

/// A program's data as Clarabel receives it.
pub struct Scaled {
    /// `D P D/σ`.
    pub p: CscMatrix<f64>,
    /// `D q/σ`.
    pub q: Vec<f64>,
    /// `R⁻¹ A D`.
    pub a: CscMatrix<f64>,
    /// `R⁻¹ b`.
    pub b: Vec<f64>,
}

impl Scaling {
    /// The scaling of `prog` in the reference `units`.
    pub fn new(prog: &ConicProgram, units: &Units) -> Scaling {
        let col: Vec<f64> = prog.cols.iter().map(|k| units.of_column(k)).collect();
        let a = &prog.a;
        let mut largest = vec![0.0f64; prog.m()];
        for j in 0..a.n {
            for k in a.colptr[j]..a.colptr[j + 1] {
                let i = a.rowval[k];
                largest[i] = largest[i].max((a.nzval[k] * col[j]).abs());
            }
        }
        let mut row = vec![1.0; prog.m()];
        for g in &prog.groups {
            let rows = g.row..g.row + g.cone.dim();
            let mut r = largest[rows.clone()].iter().copied().fold(0.0, f64::max);
            if r == 0.0 {
                r = prog.b[rows.clone()]
                    .iter()
                    .fold(0.0f64, |m, b| m.max(b.abs()));
            }
            if r > 0.0 && r.is_finite() {
                row[rows].fill(r);
            }
        }
        let linear = prog
            .q
            .iter()
            .zip(&col)
            .fold(0.0f64, |m, (q, d)| m.max((q * d).abs()));
        let quadratic = diagonal(&prog.p)
            .map(|(j, p)| (p * col[j] * col[j]).abs())
            .fold(0.0f64, f64::max);
        let objective = linear.max(quadratic);
        let objective = if objective > 0.0 && objective.is_finite() {
            objective
        } else {
            1.0
        };
        Scaling {
            col,
            row,
            objective,
        }
    }

    /// The scaled data of `prog` (the program this scaling was made from).
    pub fn apply(&self, prog: &ConicProgram) -> Scaled {
        let mut p = prog.p.clone();
        for j in 0..p.n {
            for k in p.colptr[j]..p.colptr[j + 1] {
                p.nzval[k] *= self.col[p.rowval[k]] * self.col[j] / self.objective;
            }
        }
        let mut a = prog.a.clone();
        for j in 0..a.n {
            for k in a.colptr[j]..a.colptr[j + 1] {
                a.nzval[k] *= self.col[j] / self.row[a.rowval[k]];
            }
        }
        let b = prog.b.iter().zip(&self.row).map(|(b, r)| b / r).collect();
        Scaled {
            p,
            q: self.q(&prog.q),
            a,
            b,
        }
    }

    /// `D q/σ`: a new linear objective in the scaling of the first.
    pub fn q(&self, q: &[f64]) -> Vec<f64> {
        q.iter()
            .zip(&self.col)
            .map(|(q, d)| q * d / self.objective)
            .collect()
    }

    /// Primal unknowns back in the scene's units: `x = D x̂`.
    pub fn x(&self, x: &[f64]) -> Vec<f64> {
        x.iter().zip(&self.col).map(|(x, d)| x * d).collect()
    }

    /// Slacks back in the scene's units: `s = R ŝ`.
    pub fn s(&self, s: &[f64]) -> Vec<f64> {
        s.iter().zip(&self.row).map(|(s, r)| s * r).collect()
    }

    /// Multipliers back in the scene's units: `z = σ R⁻¹ ẑ`.
    pub fn z(&self, z: &[f64]) -> Vec<f64> {
        z.iter()
            .zip(&self.row)
            .map(|(z, r)| z * self.objective / r)
            .collect()
    }

    /// Objective value back in the scene's units.
    pub fn objective(&self, value: f64) -> f64 {
        value * self.objective
    }
}

/// The diagonal entries `(j, P_jj)` of an upper-triangular CSC matrix.
fn diagonal(p: &CscMatrix<f64>) -> impl Iterator<Item = (usize, f64)> + '_ {
    (0..p.n).flat_map(move |j| {
        (p.colptr[j]..p.colptr[j + 1])
            .filter(move |&k| p.rowval[k] == j)
            .map(move |k| (j, p.nzval[k]))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::RowKey;
    use crate::mesh::NodeKey;
    use crate::program::GroupRows;
    use pfem_kernels::ConeKind;

    /// A two-column program with one equality row and one 2-D cone.
    fn program(length: f64) -> ConicProgram {
        let v = ColKey::Vel(NodeKey(1, 1), 0);
        let u = ColKey::Aux([1, 2, 3], 0, 0);
        // Rows: v = 2 (equality); (u·L, v) ∈ SOC(2).
        let a = CscMatrix::new_from_triplets(
            3,
            2,
            vec![0, 2, 1],
            vec![0, 0, 1],
            vec![1.0, -1.0, -length],
        );
        ConicProgram {
            p: CscMatrix::new_from_triplets(2, 2, vec![0], vec![0], vec![3.0]),
            q: vec![-1.0, 5.0],
            a,
            b: vec![2.0, 0.0, 0.0],
            cones: vec![ConeKind::Zero(1), ConeKind::SecondOrder(2)],
            cols: vec![v, u],
            groups: vec![
                GroupRows {
                    key: RowKey::Flux(NodeKey(1, 1)),
                    cone: ConeKind::Zero(1),
                    row: 0,
                },
                GroupRows {
                    key: RowKey::Flux(NodeKey(2, 2)),
                    cone: ConeKind::SecondOrder(2),
                    row: 1,
                },
            ],
            equilibrate: true,
        }
    }

    #[test]
    fn scaled_data_round_trips_and_cone_blocks_share_one_factor() {
        let prog = program(0.5);
        let units = Units {
            length: 0.5,
            velocity: 4.0,
        };
        let sc = Scaling::new(&prog, &units);
        assert_eq!(sc.row[1], sc.row[2], "one factor per cone block");
        // Largest scaled coefficient of every block is 1.
        let scaled = sc.apply(&prog);
        let mut largest = [0.0f64; 3];
        for j in 0..2 {
            for k in scaled.a.colptr[j]..scaled.a.colptr[j + 1] {
                let i = scaled.a.rowval[k];
                largest[i] = largest[i].max(scaled.a.nzval[k].abs());
            }
        }
        assert!((largest[0] - 1.0).abs() < 1e-15);
        assert!((largest[1].max(largest[2]) - 1.0).abs() < 1e-15);
        // x = D x̂ and the multipliers' map keep P x + q + Aᵀ z = 0.
        let xh = [0.3, -0.7];
        let x = sc.x(&xh);
        let zh = [0.2, 0.9, -0.4];
        let z = sc.z(&zh);
        // Residual of the scaled conditions, mapped: σ⁻¹ D (P x + q + Aᵀ z).
        let scaled_res: Vec<f64> = (0..2)
            .map(|j| {
                let mut r = scaled.q[j];
                if j == 0 {
                    r += scaled.p.nzval[0] * xh[0];
                }
                for k in scaled.a.colptr[j]..scaled.a.colptr[j + 1] {
                    r += scaled.a.nzval[k] * zh[scaled.a.rowval[k]];
                }
                r
            })
            .collect();
        for j in 0..2 {
            let mut r = prog.q[j];
            if j == 0 {
                r += prog.p.nzval[0] * x[0];
            }
            for k in prog.a.colptr[j]..prog.a.colptr[j + 1] {
                r += prog.a.nzval[k] * z[prog.a.rowval[k]];
            }
            let expected = scaled_res[j] * sc.objective / sc.col[j];
            assert!(
                (r - expected).abs() < 1e-12 * (1.0 + r.abs()),
                "{r} {expected}"
            );
        }
    }

    #[test]
    fn the_scaled_program_is_the_same_numbers_in_other_units() {
        // The same physical program with lengths × 1000, velocities × 20:
        // columns change by their units (v × 20, u × 2·10⁴), each cone
        // block's rows by an arbitrary factor of its own, the objective by
        // another.
        let (ell, vel, mu, kappa) = (1000.0, 20.0, [7.0, 0.01], 3e-5);
        let p1 = program(0.5);
        let lambda = [vel, vel * ell];
        let block = [mu[0], mu[1], mu[1]];
        let mut p2 = p1.clone();
        for j in 0..2 {
            for k in p2.a.colptr[j]..p2.a.colptr[j + 1] {
                p2.a.nzval[k] *= block[p2.a.rowval[k]] / lambda[j];
            }
            p2.q[j] *= kappa / lambda[j];
        }
        p2.p.nzval[0] *= kappa / (lambda[0] * lambda[0]);
        for (b, m) in p2.b.iter_mut().zip(block) {
            *b *= m;
        }
        let u1 = Units {
            length: 0.5,
            velocity: 4.0,
        };
        let u2 = Units {
            length: 0.5 * ell,
            velocity: 4.0 * vel,
        };
        let (a1, a2) = (
            Scaling::new(&p1, &u1).apply(&p1),
            Scaling::new(&p2, &u2).apply(&p2),
        );
        let close = |x: &[f64], y: &[f64]| {
            x.iter()
                .zip(y)
                .all(|(x, y)| (x - y).abs() <= 1e-14 * (1.0 + x.abs()))
        };
        assert!(close(&a1.a.nzval, &a2.a.nzval));
        assert!(close(&a1.b, &a2.b));
        assert!(close(&a1.q, &a2.q));
        assert!(close(&a1.p.nzval, &a2.p.nzval));
    }
}
