//! Lumped mass matrices.

use crate::dim::Dim;
use crate::shape::{Element, MAX_NODES};

/// HRZ-lumped mass fractions of the six-node triangle: each vertex receives
/// 3/57 (= 1/19) and each midside node 16/57 of the element mass
/// (Hinton, Rock & Zienkiewicz 1976). Node order as [`crate::Tri6`].
/// Equal to what [`hrz_lumped_fractions::<Tri6>`](hrz_lumped_fractions) computes.
pub const TRI6_HRZ_FRACTIONS: [f64; 6] = [
    3.0 / 57.0,
    3.0 / 57.0,
    3.0 / 57.0,
    16.0 / 57.0,
    16.0 / 57.0,
    16.0 / 57.0,
];

/// HRZ (Hinton–Rock–Zienkiewicz 1976) lumped mass fractions of element `E`:
///
/// `f_a = M_aa / Σ_b M_bb`,  `M_aa = ∫_Ω N_a² dΩ` (consistent mass diagonal),
///
/// so that the lumped mass of node `a` is `f_a · ρ |Ω|`. Each `f_a > 0` for
/// the simplices here and `Σ_a f_a = 1`. On an affine element the ratio does
/// not depend on the geometry, so it is computed once on the reference
/// simplex with `E::MASS_RULE` (exact for `N_a²`).
///
/// Values: `Tri3` 1/3 each; `Tri6` 3/57 (vertices), 16/57 (midsides);
/// `Tet4` 1/4 each; `Tet10` 1/36 (vertices), 4/27 (midsides).
///
/// `out` receives `E::NODES` entries.
///
/// # Panics
/// If `out` is shorter than `E::NODES`.
pub fn hrz_lumped_fractions<E: Element>(out: &mut [f64]) {
    let d = <E::Dim as Dim>::D;
    let out = &mut out[..E::NODES];
    out.fill(0.0);
    let mut n = [0.0; MAX_NODES];
    let rule = E::MASS_RULE;
    for (p, &w) in rule.points.iter().zip(rule.weights) {
        E::shape(&p[..d], &mut n);
        for (o, na) in out.iter_mut().zip(&n) {
            *o += w * na * na;
        }
    }
    let total: f64 = out.iter().sum();
    for o in out.iter_mut() {
        *o /= total;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{Tet10, Tet4, Tri3, Tri6};

    fn fractions<E: Element>() -> Vec<f64> {
        let mut f = vec![0.0; E::NODES];
        hrz_lumped_fractions::<E>(&mut f);
        assert!((f.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        f
    }

    #[test]
    fn hrz_tri6_matches_the_constant() {
        let f = fractions::<Tri6>();
        for (a, b) in f.iter().zip(&TRI6_HRZ_FRACTIONS) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
    }

    #[test]
    fn hrz_linear_elements_are_uniform() {
        for v in fractions::<Tri3>() {
            assert!((v - 1.0 / 3.0).abs() < 1e-14);
        }
        for v in fractions::<Tet4>() {
            assert!((v - 0.25).abs() < 1e-14);
        }
    }

    #[test]
    fn hrz_tet10() {
        // M_aa/|Ω|: vertices ∫λ²(2λ−1)² = 1/70, midsides ∫16λᵢ²λⱼ² = 8/105.
        let f = fractions::<Tet10>();
        for (a, v) in f.iter().enumerate() {
            let exact = if a < 4 { 1.0 / 36.0 } else { 4.0 / 27.0 };
            assert!((v - exact).abs() < 1e-14, "node {a}: {v} vs {exact}");
        }
    }
}
