//! Three-node linear triangle.

use super::Element;
use crate::dim::D2;
use crate::quadrature::{QuadRule, TRI_CENTROID};

/// Three-node triangle, linear velocity: `N_a = λ_a` with
/// `λ_0 = 1 − ξ − η`, `λ_1 = ξ`, `λ_2 = η`.
#[derive(Debug, Clone, Copy)]
pub struct Tri3;

impl Element for Tri3 {
    type Dim = D2;
    const NODES: usize = 3;
    const VERTICES: usize = 3;
    const LINEAR_STRESS_RULE: QuadRule = TRI_CENTROID;

    fn shape(xi: &[f64], n: &mut [f64]) {
        n[0] = 1.0 - xi[0] - xi[1];
        n[1] = xi[0];
        n[2] = xi[1];
    }

    fn shape_grad_ref(_xi: &[f64], dn: &mut [f64]) {
        dn[..6].copy_from_slice(&[-1.0, -1.0, 1.0, 0.0, 0.0, 1.0]);
    }

    fn node_ref(a: usize, xi: &mut [f64]) {
        const P: [[f64; 2]; 3] = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        xi[..2].copy_from_slice(&P[a]);
    }
}
