//! Geometry of affine simplices and the strain-rate operator in Mandel order.

use crate::dim::Dim;
use crate::shape::Element;

/// Largest number of element nodes times `D` (Tet10: 30).
pub const MAX_NODE_DOFS: usize = 30;
/// Largest `NSYM · NODES · D` (Tet10: 6 · 30).
pub const MAX_B_LEN: usize = 180;

/// Jacobian of the affine map `x(ξ) = x_0 + J ξ` of a straight-sided simplex,
/// `J_ij = x_{j+1,i} − x_{0,i}`.
///
/// `vertices`: `(D+1) × D` row-major coordinates. Writes `J⁻¹` (`D × D`,
/// row-major) into `jinv` and returns `det J` (positive for counter-clockwise
/// triangles / positively oriented tetrahedra).
pub fn affine_jacobian<Dm: Dim>(vertices: &[f64], jinv: &mut [f64]) -> f64 {
    let d = Dm::D;
    let mut j = [0.0; 9];
    for i in 0..d {
        for k in 0..d {
            j[i * d + k] = vertices[(k + 1) * d + i] - vertices[i];
        }
    }
    Dm::invert(&j[..d * d], jinv)
}

/// Physical gradients `∂N_a/∂x_i = Σ_j ∂N_a/∂ξ_j (J⁻¹)_{ji}` at reference point `xi`.
///
/// `dndx` receives `NODES × D` row-major entries.
pub fn physical_gradients<E: Element>(xi: &[f64], jinv: &[f64], dndx: &mut [f64]) {
    let d = <E::Dim as Dim>::D;
    let mut dn = [0.0; MAX_NODE_DOFS];
    E::shape_grad_ref(xi, &mut dn);
    for a in 0..E::NODES {
        for i in 0..d {
            let mut s = 0.0;
            for j in 0..d {
                s += dn[a * d + j] * jinv[j * d + i];
            }
            dndx[a * d + i] = s;
        }
    }
}

/// Strain-rate operator `ε̇_M = B v` in Mandel order from physical gradients.
///
/// `dndx`: `nodes × D`; `b`: `NSYM × (nodes·D)` row-major, fully overwritten.
/// Diagonal rows `ε̇_ii = ∂v_i/∂x_i`; off-diagonal rows
/// `√2 ε̇_ij = (∂v_i/∂x_j + ∂v_j/∂x_i)/√2`.
pub fn strain_rate_operator<Dm: Dim>(dndx: &[f64], nodes: usize, b: &mut [f64]) {
    let d = Dm::D;
    let cols = nodes * d;
    b[..Dm::NSYM * cols].fill(0.0);
    let r = std::f64::consts::FRAC_1_SQRT_2;
    for a in 0..nodes {
        for i in 0..d {
            b[i * cols + a * d + i] = dndx[a * d + i];
        }
        for (m, &(i, j)) in Dm::OFF_DIAGONAL.iter().enumerate() {
            let row = (d + m) * cols;
            b[row + a * d + i] = r * dndx[a * d + j];
            b[row + a * d + j] = r * dndx[a * d + i];
        }
    }
}

/// Strain-rate operators conjugate to a stress field that is linear in the
/// element and held at its vertices:
///
/// `Ē_k = ∫_Ω λ_k B dΩ`,  `k < D+1`,
///
/// so that `∫_Ω σ·ε̇ dΩ = Σ_k σ_k · Ē_k v` exactly (`λ_k` the vertex
/// barycentric coordinate). Integrated with `E::LINEAR_STRESS_RULE`.
///
/// `vertices`: `(D+1) × D` coordinates; `out`: `(D+1) × NSYM × (NODES·D)`
/// row-major, overwritten. Returns the element measure (area / volume),
/// negative for a clockwise (inverted) element.
pub fn linear_stress_operators<E: Element>(vertices: &[f64], out: &mut [f64]) -> f64 {
    let d = <E::Dim as Dim>::D;
    let nsym = <E::Dim as Dim>::NSYM;
    let cols = E::NODES * d;
    let block = nsym * cols;
    let mut jinv = [0.0; 9];
    let det = affine_jacobian::<E::Dim>(vertices, &mut jinv);
    let mut dndx = [0.0; MAX_NODE_DOFS];
    let mut b = [0.0; MAX_B_LEN];
    out[..E::VERTICES * block].fill(0.0);
    let rule = E::LINEAR_STRESS_RULE;
    for (p, &w) in rule.points.iter().zip(rule.weights) {
        let xi = &p[..d];
        physical_gradients::<E>(xi, &jinv[..d * d], &mut dndx);
        strain_rate_operator::<E::Dim>(&dndx, E::NODES, &mut b);
        let l0 = 1.0 - xi.iter().sum::<f64>();
        for k in 0..E::VERTICES {
            let lk = if k == 0 { l0 } else { xi[k - 1] };
            let f = w * det.abs() * lk;
            if f != 0.0 {
                for (o, bv) in out[k * block..(k + 1) * block].iter_mut().zip(&b[..block]) {
                    *o += f * bv;
                }
            }
        }
    }
    det * <E::Dim as Dim>::REFERENCE_MEASURE
}
