//! Order of convergence of Prandtl's bearing capacity factor under uniform
//! refinement (docs/references.md, "Strip footing, plane strain,
//! rigid-plastic"; the exact value from tests/reference/published.toml).
//!
//! The scene is tests/scenes/footing_tresca_uniform.toml: the shipped
//! Tresca footing with one particle spacing `h` everywhere. Its graded
//! original (configs/footing_tresca.toml, spacing 0.02 at the corners,
//! 0.25 elsewhere) is accurate but not a convergence study: refining it
//! self-similarly (every spacing and the grading divided by k) gave
//! errors of +0.79, +0.44, +0.35, +0.26, +0.25, +0.13, +0.13 % for
//! k = 0.5, 0.71, 1, 1.41, 2, 2.83, 4 — steps and plateaus, local orders
//! from −0.2 to 1.9 — and refining only its corners took the error through
//! zero (+0.11 % at 0.01, −0.04 % at 0.005): a positive corner error and a
//! negative error of the graded background cancel, so no asymptotic order
//! can be read from it.
//!
//! With the uniform spacing the error falls on one straight line. Measured
//! (N_c − (2 + π))/(2 + π) for h = 0.25·2^(−k/2):
//!
//! | h      | 0.5    | 0.354  | 0.25   | 0.177  | 0.125  | 0.0884 | 0.0625 |
//! |--------|--------|--------|--------|--------|--------|--------|--------|
//! | error  | 16.42 %| 10.52 %| 7.21 % | 5.13 % | 3.81 % | 2.78 % | 1.96 % |
//! | order  |        | 1.28   | 1.09   | 0.98   | 0.86   | 0.91   | 1.01   |
//!
//! (local order between neighbours; h = 0.0442 gives 1.39 %, order 0.99,
//! in 35 s). From h = 0.5 to 0.354 the order is still 1.28, pre-asymptotic;
//! the test fits h = 0.25 … 0.0625, five points in about 20 s.
//!
//! Expected order: 1. The exact velocity field of Prandtl's mechanism jumps
//! across the lines bounding the rigid wedges and the fans, and the fans are
//! centred on the footing corners, where the velocity is discontinuous; a
//! continuous velocity (T6) smears each jump over one element, which adds
//! dissipation ∝ h.
//!
//! Tolerances:
//! - the least-squares order on log-log (measured 0.927) within 1 ± 0.15:
//!   first order with room for the residual curvature between h = 0.25 and
//!   0.0625 (local orders 0.86–1.09), while an order of ½ or 2 — a mechanism
//!   that no longer converges at first order, or a change that hides the
//!   slip lines — fails;
//! - every point within 5 % of the fitted line (measured ≤ 1.7 %), the
//!   evidence that the five points are in the asymptotic range;
//! - the finest error, at h = 0.0625, below 2.2 % (measured 1.96 %: 12 %
//!   above it, so a loss of accuracy of a tenth fails).

use crate::common::reference::reference;
use crate::common::{fresh_dir, run_in_process};
use pfem::scene::Scene;
use std::path::Path;

const SCENE: &str = "tests/scenes/footing_tresca_uniform.toml";

/// Least-squares line `ln e = ln C + p·ln h` through `(h, e)`: `(p, C)`.
fn log_log_fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (x, y): (Vec<f64>, Vec<f64>) = points.iter().map(|(h, e)| (h.ln(), e.ln())).unzip();
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let p = sxy / sxx;
    (p, (my - p * mx).exp())
}

#[test]
fn prandtl_error_converges_at_first_order_under_uniform_refinement() {
    let base = Scene::load(Path::new(SCENE)).unwrap();
    assert!(base.bodies[0].refine.is_empty(), "{SCENE} must be uniform");
    let prandtl = &reference().prandtl;
    let mut points = Vec::new();
    for k in 0..5 {
        let h = 0.25 * 0.5f64.powf(0.5 * f64::from(k));
        let mut scene = base.clone();
        scene.bodies[0].spacing = h;
        let s = run_in_process(&scene, &fresh_dir("convergence", &format!("h{k}")), 2);
        let n = s.bearing_capacity_factor.expect("bearing_capacity_factor");
        let e = ((n - prandtl.n_c) / prandtl.n_c).abs();
        println!(
            "h = {h:.4}: N_c = {n:.6}, |error| {:.4} % ({} particles, {} elements)",
            100.0 * e,
            s.particles,
            s.elements
        );
        points.push((h, e));
    }
    let (order, c) = log_log_fit(&points);
    let worst = points
        .iter()
        .map(|&(h, e)| (e / (c * h.powf(order))).ln().abs())
        .fold(0.0, f64::max);
    let (h, finest) = *points.last().unwrap();
    println!(
        "fitted |error| = {c:.4}·h^{order:.3}; largest deviation from the line {:.2} %; \
         finest (h = {h:.4}) {:.3} %",
        100.0 * worst,
        100.0 * finest
    );
    assert!(
        (order - 1.0).abs() <= 0.15,
        "order {order:.3} against first order ({}); points {points:?}",
        prandtl.source
    );
    assert!(
        worst <= 0.05f64.ln_1p(),
        "a point lies {:.1} % off the fitted line: not in the asymptotic range; {points:?}",
        100.0 * worst
    );
    assert!(finest < 0.022, "error {:.3} % at h = {h}", 100.0 * finest);
}
