//! Simplex elements: shape functions and their reference gradients.
//!
//! One element per file; each implements [`Element`].

mod tet10;
mod tet4;
mod tri3;
mod tri6;

pub use tet10::*;
pub use tet4::*;
pub use tri3::*;
pub use tri6::*;

use crate::dim::Dim;
use crate::quadrature::QuadRule;

/// Largest number of nodes of an element in this crate (Tet10).
pub const MAX_NODES: usize = 10;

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
    /// Quadrature rule exact for the consistent mass `∫ N_a N_b dΩ`
    /// (degree `2p` for polynomial degree `p`). Defaults to the dimension's
    /// degree-4 rule [`Dim::DEGREE4_RULE`], enough for linear and quadratic
    /// elements; a higher-order element must override it.
    const MASS_RULE: QuadRule = <Self::Dim as Dim>::DEGREE4_RULE;

    /// Shape functions `N_a(ξ)`, `a < NODES`; `xi` has `D` entries, `n` has `NODES`.
    fn shape(xi: &[f64], n: &mut [f64]);

    /// Reference gradients `∂N_a/∂ξ_j`, stored row-major at `dn[a·D + j]`.
    fn shape_grad_ref(xi: &[f64], dn: &mut [f64]);

    /// Reference coordinates of node `a`, written into `xi` (`D` entries).
    fn node_ref(a: usize, xi: &mut [f64]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{assert_close, Lcg};

    /// Partition of unity, `Σ_a ∇N_a = 0`, `N_a(node_b) = δ_ab`, and reference
    /// gradients against central differences of `shape`.
    fn check_shape<E: Element>(seed: u64) {
        let d = <E::Dim as Dim>::D;
        let nn = E::NODES;
        let mut rng = Lcg::new(seed);
        let mut xi = [0.0; 3];
        let mut n = [0.0; MAX_NODES];
        let mut dn = [0.0; 3 * MAX_NODES];
        for _ in 0..50 {
            rng.ref_point::<E::Dim>(&mut xi);
            E::shape(&xi[..d], &mut n);
            assert_close(n[..nn].iter().sum(), 1.0, 1e-14);
            E::shape_grad_ref(&xi[..d], &mut dn);
            for j in 0..d {
                let s: f64 = (0..nn).map(|a| dn[a * d + j]).sum();
                assert!(s.abs() < 1e-13, "Σ ∂N/∂ξ_{j} = {s}");
            }
            // Central differences are exact for polynomials of degree ≤ 2, so
            // only rounding (~ε/h) remains; h is a power of two.
            let h = 1.0 / 128.0;
            for j in 0..d {
                let (mut np, mut nm) = ([0.0; MAX_NODES], [0.0; MAX_NODES]);
                let (mut xp, mut xm) = (xi, xi);
                xp[j] += h;
                xm[j] -= h;
                E::shape(&xp[..d], &mut np);
                E::shape(&xm[..d], &mut nm);
                for a in 0..nn {
                    let fd = (np[a] - nm[a]) / (2.0 * h);
                    assert_close(dn[a * d + j], fd, 1e-12);
                }
            }
        }
        for b in 0..nn {
            E::node_ref(b, &mut xi);
            E::shape(&xi[..d], &mut n);
            for a in 0..nn {
                let delta = if a == b { 1.0 } else { 0.0 };
                assert!((n[a] - delta).abs() < 1e-15, "N_{a}(node {b}) = {}", n[a]);
            }
        }
    }

    #[test]
    fn tri3_shape() {
        check_shape::<Tri3>(1);
    }
    #[test]
    fn tri6_shape() {
        check_shape::<Tri6>(2);
    }
    #[test]
    fn tet4_shape() {
        check_shape::<Tet4>(3);
    }
    #[test]
    fn tet10_shape() {
        check_shape::<Tet10>(4);
    }

    #[test]
    fn tet10_midside_nodes_on_their_edges() {
        let mut xi = [0.0; 3];
        let (mut xa, mut xb) = ([0.0; 3], [0.0; 3]);
        for (e, &(i, j)) in TET10_EDGES.iter().enumerate() {
            Tet10::node_ref(4 + e, &mut xi);
            Tet10::node_ref(i, &mut xa);
            Tet10::node_ref(j, &mut xb);
            for k in 0..3 {
                assert_eq!(xi[k], 0.5 * (xa[k] + xb[k]));
            }
        }
    }
}
