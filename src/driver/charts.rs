//! `force_displacement.png`: every moving rigid body's resistance against
//! its displacement along its motion.

use crate::output::{line_chart, ChartText, Curve, OutputError};
use crate::report::PenetrationCurve;
use std::path::Path;

/// Draws `curves` as `F/(c·B)` against `d/B` (or, with `cohesion` 0, `F`
/// against `d`) into `path`.
///
/// # Errors
/// When the chart cannot be written.
pub fn force_displacement_chart(
    path: &Path,
    scene_name: &str,
    curves: &[PenetrationCurve],
    cohesion: f64,
) -> Result<ChartText, OutputError> {
    let c = cohesion;
    let norm = |k: &PenetrationCurve| {
        if c > 0.0 {
            (k.width, c * k.width)
        } else {
            (1.0, 1.0)
        }
    };
    let series: Vec<Curve> = curves
        .iter()
        .map(|k| {
            let (l, f) = norm(k);
            Curve {
                name: k.name.clone(),
                points: k
                    .depth
                    .iter()
                    .zip(&k.resistance)
                    .map(|(d, r)| (d / l, r / f))
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect(),
            }
        })
        .collect();
    let (xl, yl) = if c > 0.0 {
        ("displacement along the motion / B", "resistance F / (c·B)")
    } else {
        ("displacement along the motion (m)", "resistance F (N/m)")
    };
    line_chart(
        path,
        &format!("{scene_name}: force against displacement"),
        xl,
        yl,
        &series,
        false,
        false,
    )
}
