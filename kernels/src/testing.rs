//! Deterministic helpers shared by the unit tests (compiled only for tests).

use crate::dim::Dim;

/// Tiny 64-bit linear congruential generator (Knuth's MMIX constants).
pub struct Lcg(u64);

impl Lcg {
    pub fn new(seed: u64) -> Self {
        Self(
            seed.wrapping_mul(2862933555777941757)
                .wrapping_add(3037000493),
        )
    }

    /// Uniform in `[0, 1)`, 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// Fills `x` with uniform values in `[lo, hi)`.
    pub fn fill(&mut self, x: &mut [f64], lo: f64, hi: f64) {
        for v in x {
            *v = self.uniform(lo, hi);
        }
    }

    /// A point strictly inside the reference simplex of `Dm` (`D` entries).
    pub fn ref_point<Dm: Dim>(&mut self, xi: &mut [f64]) {
        loop {
            self.fill(&mut xi[..Dm::D], 0.0, 1.0);
            if xi[..Dm::D].iter().sum::<f64>() < 1.0 {
                return;
            }
        }
    }

    /// Vertices (`(D+1) × D`) of a randomly distorted, positively oriented
    /// simplex away from the origin.
    pub fn simplex<Dm: Dim>(&mut self) -> [f64; 12] {
        let d = Dm::D;
        loop {
            let mut v = [0.0; 12];
            for a in 0..=d {
                for i in 0..d {
                    let base = if a == i + 1 { 1.0 } else { 0.0 };
                    v[a * d + i] = 0.7 + base + self.uniform(-0.3, 0.3);
                }
            }
            let mut jinv = [0.0; 9];
            let det = crate::affine_jacobian::<Dm>(&v[..(d + 1) * d], &mut jinv);
            if det > 0.2 {
                return v;
            }
        }
    }
}

/// Physical point `x = x_0 + J ξ` of the affine simplex `vertices`.
pub fn to_physical<Dm: Dim>(vertices: &[f64], xi: &[f64], x: &mut [f64]) {
    let d = Dm::D;
    for i in 0..d {
        x[i] = vertices[i];
        for k in 0..d {
            x[i] += (vertices[(k + 1) * d + i] - vertices[i]) * xi[k];
        }
    }
}

/// Asserts `|a − b| ≤ tol·max(1, |b|)`.
#[track_caller]
pub fn assert_close(a: f64, b: f64, tol: f64) {
    assert!(
        (a - b).abs() <= tol * b.abs().max(1.0),
        "{a} vs {b} (diff {:e}, tol {tol:e})",
        (a - b).abs()
    );
}
