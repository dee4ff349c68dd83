//! Ten-node quadratic tetrahedron.

use super::tet4::{TET_BARY_GRAD, TET_VERTICES};
use super::Element;
use crate::dim::D3;
use crate::quadrature::{QuadRule, TET_FOUR_POINT};

/// Edges of [`Tet10`] carrying midside nodes 4..9, as vertex pairs.
pub const TET10_EDGES: [(usize, usize); 6] = [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)];

/// Ten-node tetrahedron, quadratic velocity.
///
/// With barycentric `λ_0 = 1 − ξ − η − ζ`, `λ_1 = ξ`, `λ_2 = η`, `λ_3 = ζ`:
/// vertices `N_i = λ_i (2λ_i − 1)`, `i < 4`; midside node `4 + e` on edge
/// `(i, j) = TET10_EDGES[e]`, i.e. (0,1), (1,2), (2,0), (0,3), (1,3), (2,3),
/// `N_{4+e} = 4 λ_i λ_j`.
///
/// `B` is linear, so `∫ λ_k B dV` is quadratic and integrated exactly by
/// [`TET_FOUR_POINT`].
#[derive(Debug, Clone, Copy)]
pub struct Tet10;

fn barycentric(xi: &[f64]) -> [f64; 4] {
    [1.0 - xi[0] - xi[1] - xi[2], xi[0], xi[1], xi[2]]
}

impl Element for Tet10 {
    type Dim = D3;
    const NODES: usize = 10;
    const VERTICES: usize = 4;
    const LINEAR_STRESS_RULE: QuadRule = TET_FOUR_POINT;

    fn shape(xi: &[f64], n: &mut [f64]) {
        let l = barycentric(xi);
        for i in 0..4 {
            n[i] = l[i] * (2.0 * l[i] - 1.0);
        }
        for (e, &(i, j)) in TET10_EDGES.iter().enumerate() {
            n[4 + e] = 4.0 * l[i] * l[j];
        }
    }

    fn shape_grad_ref(xi: &[f64], dn: &mut [f64]) {
        let l = barycentric(xi);
        let g = &TET_BARY_GRAD;
        for i in 0..4 {
            for k in 0..3 {
                dn[i * 3 + k] = (4.0 * l[i] - 1.0) * g[i][k];
            }
        }
        for (e, &(i, j)) in TET10_EDGES.iter().enumerate() {
            for k in 0..3 {
                dn[(4 + e) * 3 + k] = 4.0 * (l[i] * g[j][k] + l[j] * g[i][k]);
            }
        }
    }

    fn node_ref(a: usize, xi: &mut [f64]) {
        if a < 4 {
            xi[..3].copy_from_slice(&TET_VERTICES[a]);
        } else {
            let (i, j) = TET10_EDGES[a - 4];
            for k in 0..3 {
                xi[k] = 0.5 * (TET_VERTICES[i][k] + TET_VERTICES[j][k]);
            }
        }
    }
}
