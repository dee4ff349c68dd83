//! The local particle spacing `h(x)` of a body and the lattice level it needs.

use crate::scene::Body;

/// Deepest lattice level the fill will ever use (`h_l = spacing / 2^l`).
pub const MAX_LEVEL: u32 = 24;

/// Local spacing `h(x) = min(spacing, min_z (s_z + g_z·max(0, |x − c_z| − R_z)))`
/// over the body's refinement zones `z` (spacing `s`, grading `g`, centre `c`,
/// radius `R`).
pub fn local_spacing(body: &Body, x: [f64; 2]) -> f64 {
    body.refine.iter().fold(body.spacing, |h, z| {
        let d = (x[0] - z.center[0]).hypot(x[1] - z.center[1]);
        h.min(z.spacing + z.grading * (d - z.radius).max(0.0))
    })
}

/// Smallest spacing anywhere in the body: `min(spacing, min_z s_z)`.
pub fn min_spacing(body: &Body) -> f64 {
    body.refine
        .iter()
        .fold(body.spacing, |h, z| h.min(z.spacing))
}

/// Lattice level required at spacing `h`:
/// `l_req = max(0, ceil(log2(spacing / h) − 1e-9))`, at most [`MAX_LEVEL`].
pub fn level_for(spacing: f64, h: f64) -> u32 {
    let l = ((spacing / h).log2() - 1e-9).ceil();
    if l.is_nan() || l <= 0.0 {
        0
    } else {
        (l as u32).min(MAX_LEVEL)
    }
}

/// Lattice level required at `x` in `body`: [`level_for`] of [`local_spacing`].
pub fn required_level(body: &Body, x: [f64; 2]) -> u32 {
    level_for(body.spacing, local_spacing(body, x))
}
