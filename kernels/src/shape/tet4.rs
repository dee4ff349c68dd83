//! Four-node linear tetrahedron.

use super::Element;
use crate::dim::D3;
use crate::quadrature::{QuadRule, TET_CENTROID};

/// Four-node tetrahedron, linear velocity: `N_a = λ_a` with
/// `λ_0 = 1 − ξ − η − ζ`, `λ_1 = ξ`, `λ_2 = η`, `λ_3 = ζ`.
///
/// Reference vertices (0,0,0), (1,0,0), (0,1,0), (0,0,1). The strain rate is
/// constant, so `∫ λ_k B dV` is integrated exactly by [`TET_CENTROID`].
#[derive(Debug, Clone, Copy)]
pub struct Tet4;

impl Element for Tet4 {
    type Dim = D3;
    const NODES: usize = 4;
    const VERTICES: usize = 4;
    const LINEAR_STRESS_RULE: QuadRule = TET_CENTROID;

    fn shape(xi: &[f64], n: &mut [f64]) {
        n[0] = 1.0 - xi[0] - xi[1] - xi[2];
        n[1] = xi[0];
        n[2] = xi[1];
        n[3] = xi[2];
    }

    fn shape_grad_ref(_xi: &[f64], dn: &mut [f64]) {
        for (a, g) in TET_BARY_GRAD.iter().enumerate() {
            dn[a * 3..a * 3 + 3].copy_from_slice(g);
        }
    }

    fn node_ref(a: usize, xi: &mut [f64]) {
        xi[..3].copy_from_slice(&TET_VERTICES[a]);
    }
}

/// Reference gradients `∂λ_k/∂ξ_j` of the tetrahedron's barycentric coordinates.
pub(crate) const TET_BARY_GRAD: [[f64; 3]; 4] = [
    [-1.0, -1.0, -1.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
];

/// Reference coordinates of the tetrahedron's vertices.
pub(crate) const TET_VERTICES: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
];
