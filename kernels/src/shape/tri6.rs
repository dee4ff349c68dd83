//! Six-node quadratic triangle.

use super::Element;
use crate::dim::D2;
use crate::quadrature::{QuadRule, TRI_MIDPOINTS};

/// Six-node triangle, quadratic velocity.
///
/// With barycentric `λ_0 = 1 − ξ − η`, `λ_1 = ξ`, `λ_2 = η`:
/// vertices `N_i = λ_i (2λ_i − 1)`, midside nodes on edges (0,1), (1,2), (2,0)
/// `N_3 = 4 λ_0 λ_1`, `N_4 = 4 λ_1 λ_2`, `N_5 = 4 λ_2 λ_0`.
#[derive(Debug, Clone, Copy)]
pub struct Tri6;

impl Element for Tri6 {
    type Dim = D2;
    const NODES: usize = 6;
    const VERTICES: usize = 3;
    const LINEAR_STRESS_RULE: QuadRule = TRI_MIDPOINTS;

    fn shape(xi: &[f64], n: &mut [f64]) {
        let (l1, l2) = (xi[0], xi[1]);
        let l0 = 1.0 - l1 - l2;
        n[0] = l0 * (2.0 * l0 - 1.0);
        n[1] = l1 * (2.0 * l1 - 1.0);
        n[2] = l2 * (2.0 * l2 - 1.0);
        n[3] = 4.0 * l0 * l1;
        n[4] = 4.0 * l1 * l2;
        n[5] = 4.0 * l2 * l0;
    }

    fn shape_grad_ref(xi: &[f64], dn: &mut [f64]) {
        let (l1, l2) = (xi[0], xi[1]);
        let l0 = 1.0 - l1 - l2;
        // dλ0/dξ = −1, dλ0/dη = −1; dλ1 = (1, 0); dλ2 = (0, 1)
        let g0 = 4.0 * l0 - 1.0;
        dn[0] = -g0;
        dn[1] = -g0;
        dn[2] = 4.0 * l1 - 1.0;
        dn[3] = 0.0;
        dn[4] = 0.0;
        dn[5] = 4.0 * l2 - 1.0;
        dn[6] = 4.0 * (l0 - l1);
        dn[7] = -4.0 * l1;
        dn[8] = 4.0 * l2;
        dn[9] = 4.0 * l1;
        dn[10] = -4.0 * l2;
        dn[11] = 4.0 * (l0 - l2);
    }

    fn node_ref(a: usize, xi: &mut [f64]) {
        const P: [[f64; 2]; 6] = [
            [0.0, 0.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [0.5, 0.0],
            [0.5, 0.5],
            [0.0, 0.5],
        ];
        xi[..2].copy_from_slice(&P[a]);
    }
}
