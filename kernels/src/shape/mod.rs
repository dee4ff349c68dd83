//! Simplex elements: shape functions and their reference gradients.
//!
//! One element per file; each implements [`Element`].

mod tri3;
mod tri6;

pub use tri3::*;
pub use tri6::*;

use crate::dim::Dim;
use crate::quadrature::QuadRule;

/// A Lagrange simplex element on straight-sided (affine) geometry.
///
/// Node order: vertices first, then midside nodes (see the crate glossary).
pub trait Element: Copy + Send + Sync + 'static {
    /// Spatial dimension.
    type Dim: Dim;
    /// Number of nodes.
    const NODES: usize;
    /// Number of vertices, `D + 1`.
    const VERTICES: usize;
    /// Quadrature rule exact for `∫ L_k B dΩ`, `L_k` a linear (vertex) shape
    /// function and `B` this element's strain-rate operator.
    const LINEAR_STRESS_RULE: QuadRule;

    /// Shape functions `N_a(ξ)`, `a < NODES`; `xi` has `D` entries, `n` has `NODES`.
    fn shape(xi: &[f64], n: &mut [f64]);

    /// Reference gradients `∂N_a/∂ξ_j`, stored row-major at `dn[a·D + j]`.
    fn shape_grad_ref(xi: &[f64], dn: &mut [f64]);

    /// Reference coordinates of node `a`, written into `xi` (`D` entries).
    fn node_ref(a: usize, xi: &mut [f64]);
}
