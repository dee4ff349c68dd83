//! Lumped mass matrices.

/// HRZ-lumped mass fractions of the six-node triangle: each vertex receives
/// 3/57 (= 1/19) and each midside node 16/57 of the element mass
/// (Hinton, Rock & Zienkiewicz 1976). Node order as [`crate::Tri6`].
pub const TRI6_HRZ_FRACTIONS: [f64; 6] = [
    3.0 / 57.0,
    3.0 / 57.0,
    3.0 / 57.0,
    16.0 / 57.0,
    16.0 / 57.0,
    16.0 / 57.0,
];
