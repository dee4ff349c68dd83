//! The gathered conic program `min ½xᵀPx + qᵀx  s.t.  A x + s = b, s ∈ K`,
//! in canonical order.
//!
//! Row groups are sorted by cone class (all equality rows first, merged into
//! one zero cone; then all non-negative rows, merged; then the second-order
//! cones one by one) and within a class by key; columns are sorted by key;
//! objective terms are summed in (column, source) order. The program is
//! therefore the same bytes whatever order or number of parts produced it.

use crate::assembly::{ColKey, ColTerm, PartAssembly, RowKey};
use clarabel::algebra::CscMatrix;
use pfem_kernels::ConeKind;

/// Placement of one row group in the gathered program.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupRows {
    /// Key.
    pub key: RowKey,
    /// Cone block.
    pub cone: ConeKind,
    /// First row.
    pub row: usize,
}

/// The gathered conic program.
#[derive(Debug, Clone, PartialEq)]
pub struct ConicProgram {
    /// Quadratic objective (upper triangle; diagonal here).
    pub p: CscMatrix<f64>,
    /// Linear objective.
    pub q: Vec<f64>,
    /// Constraint matrix.
    pub a: CscMatrix<f64>,
    /// Right-hand side.
    pub b: Vec<f64>,
    /// Cones in row order (zero and non-negative blocks merged).
    pub cones: Vec<ConeKind>,
    /// Column keys, sorted: column `j` is `cols[j]`.
    pub cols: Vec<ColKey>,
    /// Row groups in row order.
    pub groups: Vec<GroupRows>,
    /// Whether Clarabel equilibrates the program (its Ruiz scaling, on top
    /// of [`crate::solve::Scaling`]): not where a near-Tresca stress point
    /// ties its volumetric rate to an auxiliary by `sinφ` ≪ 1
    /// ([`crate::assembly::MaterialForm::near_tresca`]). Measured on a
    /// footing, such rows with equilibration stall or fail for
    /// 1e-5° ≲ φ ≲ 1e-2°, and without it solve fully from 1e-7° to 5°.
    /// An unequilibrated program is also refined unless the scene sets
    /// `solver.refinement` ([`crate::solve::ProgramSolver::new`]).
    pub equilibrate: bool,
}

fn class(c: &ConeKind) -> u8 {
    match c {
        ConeKind::Zero(_) => 0,
        ConeKind::Nonnegative(_) => 1,
        ConeKind::SecondOrder(_) => 2,
    }
}

impl ConicProgram {
    /// Gathers keyed part assemblies into one program.
    ///
    /// # Panics
    /// In debug builds, if two parts emit the same row group.
    pub fn gather(parts: &[PartAssembly]) -> ConicProgram {
        // Columns: every key that has a coefficient or an objective term.
        let mut cols: Vec<ColKey> = parts
            .iter()
            .flat_map(|p| {
                p.entries
                    .iter()
                    .map(|e| e.col)
                    .chain(p.cols.iter().map(|c| c.col))
            })
            .collect();
        cols.sort_unstable();
        cols.dedup();
        let col_of = |k: &ColKey| cols.binary_search(k).expect("column key collected");

        // Row groups in canonical order.
        let mut order: Vec<(u8, RowKey, usize, usize)> = parts
            .iter()
            .enumerate()
            .flat_map(|(pi, p)| {
                p.groups
                    .iter()
                    .enumerate()
                    .map(move |(gi, g)| (class(&g.cone), g.key, pi, gi))
            })
            .collect();
        order.sort_unstable_by_key(|x| (x.0, x.1));
        debug_assert!(
            order.windows(2).all(|w| w[0].1 != w[1].1),
            "duplicate row group"
        );

        let nnz: usize = parts.iter().map(|p| p.entries.len()).sum();
        let (mut ri, mut ci, mut vi) = (
            Vec::with_capacity(nnz),
            Vec::with_capacity(nnz),
            Vec::with_capacity(nnz),
        );
        let mut b = Vec::new();
        let mut groups = Vec::with_capacity(order.len());
        let mut cones: Vec<ConeKind> = Vec::new();
        for &(_, key, pi, gi) in &order {
            let part = &parts[pi];
            let g = &part.groups[gi];
            let row = b.len();
            let d = g.cone.dim();
            b.extend_from_slice(&part.b[g.b_start as usize..g.b_start as usize + d]);
            for e in &part.entries[g.e_start as usize..(g.e_start + g.e_len) as usize] {
                ri.push(row + e.row as usize);
                ci.push(col_of(&e.col));
                vi.push(e.value);
            }
            groups.push(GroupRows {
                key,
                cone: g.cone,
                row,
            });
            match (cones.last_mut(), g.cone) {
                (Some(ConeKind::Zero(n)), ConeKind::Zero(k)) => *n += k,
                (Some(ConeKind::Nonnegative(n)), ConeKind::Nonnegative(k)) => *n += k,
                (_, c) => cones.push(c),
            }
        }
        let m = b.len();
        let n = cols.len();
        let a = CscMatrix::new_from_triplets(m, n, ri, ci, vi);

        let terms: Vec<_> = parts.iter().flat_map(|p| p.cols.iter().copied()).collect();
        let (q, pd) = sum_terms(&cols, terms);
        let (pi, pv): (Vec<usize>, Vec<f64>) = pd
            .iter()
            .enumerate()
            .filter(|(_, v)| **v != 0.0)
            .map(|(i, v)| (i, *v))
            .unzip();
        let p = CscMatrix::new_from_triplets(n, n, pi.clone(), pi, pv);
        ConicProgram {
            p,
            q,
            a,
            b,
            cones,
            cols,
            groups,
            equilibrate: true,
        }
    }

    /// The linear objective of `terms` on the columns `cols` (sorted), summed
    /// as [`ConicProgram::gather`] sums it.
    pub fn objective(cols: &[ColKey], terms: Vec<ColTerm>) -> Vec<f64> {
        sum_terms(cols, terms).0
    }

    /// Number of unknowns.
    pub fn n(&self) -> usize {
        self.cols.len()
    }

    /// Number of constraint rows.
    pub fn m(&self) -> usize {
        self.b.len()
    }

    /// Number of non-zeros of `A`.
    pub fn nnz(&self) -> usize {
        self.a.nzval.len()
    }

    /// Bit-exact comparison (the canonical-order invariant).
    pub fn same_bits(&self, o: &ConicProgram) -> bool {
        self.same_but_q(o) && same(&self.q, &o.q)
    }

    /// Bit-exact comparison of everything but the linear objective `q`:
    /// whether a solver set up for `o` can solve `self` after `update_q`.
    pub fn same_but_q(&self, o: &ConicProgram) -> bool {
        let mat = |x: &CscMatrix<f64>, y: &CscMatrix<f64>| {
            x.m == y.m
                && x.n == y.n
                && x.colptr == y.colptr
                && x.rowval == y.rowval
                && same(&x.nzval, &y.nzval)
        };
        mat(&self.p, &o.p)
            && mat(&self.a, &o.a)
            && same(&self.b, &o.b)
            && self.cones == o.cones
            && self.cols == o.cols
            && self.groups == o.groups
            && self.equilibrate == o.equilibrate
    }
}

/// Bit-for-bit equality of two vectors.
fn same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// `q` and the diagonal of `P` from objective terms: summed in (column,
/// source) order, stably, so that terms of one source keep their emission
/// order and the sums are formed in the same order whatever the number of
/// parts.
fn sum_terms(cols: &[ColKey], mut terms: Vec<ColTerm>) -> (Vec<f64>, Vec<f64>) {
    terms.sort_by_key(|x| (x.col, x.source));
    let mut q = vec![0.0; cols.len()];
    let mut pd = vec![0.0; cols.len()];
    let mut j = 0;
    for t in &terms {
        while cols[j] != t.col {
            j += 1;
        }
        q[j] += t.q;
        pd[j] += t.p;
    }
    (q, pd)
}
