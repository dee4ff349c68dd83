//! Spatial dimension as a type.

use crate::quadrature::{QuadRule, TET_KEAST_11, TRI_SIX_POINT};

mod sealed {
    pub trait Sealed {}
    impl Sealed for super::D2 {}
    impl Sealed for super::D3 {}
}

/// Spatial dimension. Sealed: implemented only by [`D2`] and [`D3`].
pub trait Dim: sealed::Sealed + Copy + Clone + Send + Sync + 'static {
    /// Number of spatial dimensions `D`.
    const D: usize;
    /// Number of independent components of a symmetric tensor, `D(D+1)/2`.
    const NSYM: usize;
    /// Off-diagonal index pairs `(i, j)` of a symmetric tensor, in Mandel order
    /// (they follow the `D` diagonal entries).
    const OFF_DIAGONAL: &'static [(usize, usize)];
    /// Measure of the reference simplex: 1/2 in 2-D, 1/6 in 3-D.
    const REFERENCE_MEASURE: f64;
    /// A degree-4 rule on the reference simplex ([`TRI_SIX_POINT`] in 2-D,
    /// [`TET_KEAST_11`] in 3-D): exact for the consistent mass `∫ N_a N_b`
    /// of linear and quadratic elements. Default of [`crate::Element::MASS_RULE`].
    const DEGREE4_RULE: QuadRule;

    /// Inverts the `D × D` row-major matrix `m` into `inv`; returns `det m`.
    /// `inv` is left unspecified when the determinant is zero.
    fn invert(m: &[f64], inv: &mut [f64]) -> f64;
}

/// Two dimensions (plane strain).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct D2;
/// Three dimensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct D3;

impl Dim for D2 {
    const D: usize = 2;
    const NSYM: usize = 3;
    const OFF_DIAGONAL: &'static [(usize, usize)] = &[(0, 1)];
    const REFERENCE_MEASURE: f64 = 0.5;
    const DEGREE4_RULE: QuadRule = TRI_SIX_POINT;

    fn invert(m: &[f64], inv: &mut [f64]) -> f64 {
        let det = m[0] * m[3] - m[1] * m[2];
        let r = 1.0 / det;
        inv[0] = m[3] * r;
        inv[1] = -m[1] * r;
        inv[2] = -m[2] * r;
        inv[3] = m[0] * r;
        det
    }
}
impl Dim for D3 {
    const D: usize = 3;
    const NSYM: usize = 6;
    const OFF_DIAGONAL: &'static [(usize, usize)] = &[(1, 2), (0, 2), (0, 1)];
    const REFERENCE_MEASURE: f64 = 1.0 / 6.0;
    const DEGREE4_RULE: QuadRule = TET_KEAST_11;

    fn invert(m: &[f64], inv: &mut [f64]) -> f64 {
        let c00 = m[4] * m[8] - m[5] * m[7];
        let c01 = m[5] * m[6] - m[3] * m[8];
        let c02 = m[3] * m[7] - m[4] * m[6];
        let det = m[0] * c00 + m[1] * c01 + m[2] * c02;
        let r = 1.0 / det;
        inv[0] = c00 * r;
        inv[1] = (m[2] * m[7] - m[1] * m[8]) * r;
        inv[2] = (m[1] * m[5] - m[2] * m[4]) * r;
        inv[3] = c01 * r;
        inv[4] = (m[0] * m[8] - m[2] * m[6]) * r;
        inv[5] = (m[2] * m[3] - m[0] * m[5]) * r;
        inv[6] = c02 * r;
        inv[7] = (m[1] * m[6] - m[0] * m[7]) * r;
        inv[8] = (m[0] * m[4] - m[1] * m[3]) * r;
        det
    }
}
