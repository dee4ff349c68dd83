//! Quadrature rules on reference simplices.
//!
//! Reference triangle: vertices (0,0), (1,0), (0,1), area 1/2.
//! Reference tetrahedron: vertices (0,0,0), (1,0,0), (0,1,0), (0,0,1), volume 1/6.
//! Points are stored padded to three coordinates; only the first `D` are used.

/// A quadrature rule: points (padded to 3 coordinates) and weights summing to
/// the reference volume.
#[derive(Debug, Clone, Copy)]
pub struct QuadRule {
    /// Reference coordinates of the points, padded to 3 entries.
    pub points: &'static [[f64; 3]],
    /// Weights, summing to the reference volume.
    pub weights: &'static [f64],
    /// Polynomial degree integrated exactly.
    pub degree: usize,
}

/// One-point centroid rule on the triangle (degree 1).
pub const TRI_CENTROID: QuadRule = QuadRule {
    points: &[[1.0 / 3.0, 1.0 / 3.0, 0.0]],
    weights: &[0.5],
    degree: 1,
};

/// Three-point edge-midpoint rule on the triangle (degree 2): exact for the
/// quadratic integrand of `∫ Bᵀσ dA` with T6 velocity and linear stress.
pub const TRI_MIDPOINTS: QuadRule = QuadRule {
    points: &[[0.5, 0.0, 0.0], [0.5, 0.5, 0.0], [0.0, 0.5, 0.0]],
    weights: &[1.0 / 6.0, 1.0 / 6.0, 1.0 / 6.0],
    degree: 2,
};
