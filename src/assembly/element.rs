//! The velocity element of the plane-strain program, as a type: its node
//! and stress-point counts, its strain-rate operators and its lumped mass.
//! Assembly and recovery are generic over it and the element kind of a
//! scene picks the type once ([`ElementKind`] → [`T6`] or [`T3`]); a new
//! element (or the 3-D tetrahedra) is a new implementation, not new
//! branches in the loops.

use crate::mesh::ElemKey;
use crate::scene::ElementKind;
use pfem_kernels::{linear_stress_operators, Tri3, Tri6, TRI6_HRZ_FRACTIONS};

/// Length of the operator buffer: up to 3 stress points × 3 strain-rate
/// components × 12 velocity columns (T6).
pub const OPS_LEN: usize = 3 * 3 * 12;

/// A plane-strain velocity element.
pub trait VelocityElement: Send + Sync + 'static {
    /// Velocity nodes: the three vertices, then any midside nodes.
    const NODES: usize;
    /// Stress points.
    const POINTS: usize;
    /// Velocity columns, `2·NODES`.
    const COLS: usize = 2 * Self::NODES;

    /// The strain-rate operators `Ē_k` of the stress points, written into
    /// `ops` as `POINTS × 3 × COLS` (Mandel order); returns the area.
    fn operators(vertices: &[f64; 6], ops: &mut [f64; OPS_LEN]) -> f64;

    /// Share of the element's mass lumped at node `a`.
    fn lumped_fraction(a: usize) -> f64;

    /// A particle field (lagged pressure, plastic strain) at stress point
    /// `k` of the element with vertices `key`.
    fn point_value(key: &ElemKey, k: usize, value: &(dyn Fn(u64) -> f64 + Sync)) -> f64;

    /// The stress point whose value vertex `v` carries.
    fn vertex_point(v: usize) -> usize;
}

/// The 6-node triangle: quadratic velocity, linear stress held at the three
/// vertices (`Ē_k = ∫ λ_k B`), HRZ-lumped mass.
#[derive(Debug, Clone, Copy)]
pub struct T6;

impl VelocityElement for T6 {
    const NODES: usize = 6;
    const POINTS: usize = 3;

    fn operators(vertices: &[f64; 6], ops: &mut [f64; OPS_LEN]) -> f64 {
        linear_stress_operators::<Tri6>(vertices, ops)
    }

    fn lumped_fraction(a: usize) -> f64 {
        TRI6_HRZ_FRACTIONS[a]
    }

    fn point_value(key: &ElemKey, k: usize, value: &(dyn Fn(u64) -> f64 + Sync)) -> f64 {
        value(key[k])
    }

    fn vertex_point(v: usize) -> usize {
        v
    }
}

/// The 3-node triangle: linear velocity, one constant-stress point
/// (`Ē = ∫ B`), mass in thirds.
#[derive(Debug, Clone, Copy)]
pub struct T3;

impl VelocityElement for T3 {
    const NODES: usize = 3;
    const POINTS: usize = 1;

    fn operators(vertices: &[f64; 6], ops: &mut [f64; OPS_LEN]) -> f64 {
        let mut vtx = [0.0; 3 * 3 * 6];
        let area = linear_stress_operators::<Tri3>(vertices, &mut vtx);
        for i in 0..18 {
            ops[i] = vtx[i] + vtx[18 + i] + vtx[36 + i];
        }
        area
    }

    fn lumped_fraction(_: usize) -> f64 {
        1.0 / 3.0
    }

    fn point_value(key: &ElemKey, _: usize, value: &(dyn Fn(u64) -> f64 + Sync)) -> f64 {
        key.iter().map(|&i| value(i)).sum::<f64>() / 3.0
    }

    fn vertex_point(_: usize) -> usize {
        0
    }
}

/// Stress points per element of `kind`.
pub fn stress_points(kind: ElementKind) -> usize {
    match kind {
        ElementKind::T6 => T6::POINTS,
        ElementKind::T3 => T3::POINTS,
    }
}

/// Calls `$f::<E>($args)` with `E` the element type of `$kind`: the one
/// place an element kind becomes a type.
#[macro_export]
macro_rules! with_element {
    ($kind:expr, $f:ident($($args:expr),* $(,)?)) => {
        match $kind {
            $crate::scene::ElementKind::T6 => $f::<$crate::assembly::T6>($($args),*),
            $crate::scene::ElementKind::T3 => $f::<$crate::assembly::T3>($($args),*),
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both elements lump the whole mass, and T3's single point is the sum
    /// of its three vertex operators: the same ∫ B over the element.
    #[test]
    fn lumped_mass_sums_to_one_and_t3_operator_is_the_integral_of_b() {
        let t6: f64 = (0..T6::NODES).map(T6::lumped_fraction).sum();
        let t3: f64 = (0..T3::NODES).map(T3::lumped_fraction).sum();
        assert!((t6 - 1.0).abs() < 1e-15 && (t3 - 1.0).abs() < 1e-15);
        let v = [0.0, 0.0, 2.0, 0.1, 0.3, 1.5];
        let mut ops = [0.0; OPS_LEN];
        let area = T3::operators(&v, &mut ops);
        assert!((area - 0.5 * (2.0 * 1.5 - 0.3 * 0.1)).abs() < 1e-14);
        // ∫ ε̇x = ∫ ∂vx/∂x: a velocity vx = x (nodal values = x) gives area.
        let vx: Vec<f64> = (0..3).flat_map(|a| [v[2 * a], 0.0]).collect();
        let exx: f64 = (0..T3::COLS).map(|c| ops[c] * vx[c]).sum();
        assert!((exx - area).abs() < 1e-14, "{exx} vs {area}");
    }

    #[test]
    fn point_values_follow_the_stress_points() {
        let key = [4, 7, 9];
        let f = |id: u64| id as f64;
        assert_eq!(T6::point_value(&key, 1, &f), 7.0);
        assert_eq!(T3::point_value(&key, 0, &f), 20.0 / 3.0);
        assert_eq!((T6::vertex_point(2), T3::vertex_point(2)), (2, 0));
        assert_eq!(
            (
                stress_points(ElementKind::T6),
                stress_points(ElementKind::T3)
            ),
            (3, 1)
        );
    }
}
