//! The granular column collapse (Lube et al. 2005): runout, height, fronts,
//! deposit slope and failure plane, against Lube's laws and the static
//! bounds on a deposit at rest.

use crate::particles::fill_bodies;
use crate::scene::Scene;
use crate::state::State;
use crate::step::{material_of, StepResult};

/// The `granular_column` block of summary.json.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ColumnSummary {
    /// Initial width L0.
    pub initial_width: f64,
    /// Initial height H0.
    pub initial_height: f64,
    /// a = H0/L0.
    pub aspect_ratio: f64,
    /// Runout L∞ from the wall, off the final mesh.
    pub runout: f64,
    /// Final height H∞, off the final mesh.
    pub final_height: f64,
    /// (L∞ − L0)/L0.
    pub normalised_runout: f64,
    /// The front behind which 99 % of the column's area lies, as (x − L0)/L0.
    pub normalised_front_99: f64,
    /// The same for 95 %.
    pub normalised_front_95: f64,
    /// Lube et al.'s (L∞ − L0)/L0 for this a.
    pub lube_normalised_runout: f64,
    /// H∞/H0.
    pub final_height_over_initial: f64,
    /// The first step's failure-plane angle.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub failure_angle_deg: Option<f64>,
    /// The steepest slope the material stands at rest.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub repose_friction_angle_deg: Option<f64>,
    /// The deposit's free-surface slope.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub deposit_slope_deg: Option<f64>,
    /// The least (L∞ − L0)/L0 of any deposit at rest ([`static_deposit_bounds`]).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub static_bound_normalised_runout: Option<f64>,
    /// The greatest H∞ of any deposit at rest.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub static_bound_final_height: Option<f64>,
}

/// Whether each of `n` particles belongs to one of `triangles`, and whether
/// it lies on their boundary (an edge of one triangle only).
pub fn meshed_particles(n: usize, triangles: &[[u64; 3]]) -> (Vec<bool>, Vec<bool>) {
    let mut meshed = vec![false; n];
    for &id in triangles.iter().flatten() {
        meshed[id as usize] = true;
    }
    let mut boundary = vec![false; n];
    for &id in crate::remesh::boundary_edges(triangles).iter().flatten() {
        boundary[id as usize] = true;
    }
    (meshed, boundary)
}

/// Headline numbers of a granular column collapse (Lube et al. 2005).
pub struct ColumnReport {
    body: u32,
    /// Initial left side (the wall), base (the floor), width L₀, height H₀.
    x0: f64,
    y0: f64,
    l0: f64,
    h0: f64,
    spacing: f64,
    /// tan of the steepest slope the column's material can stand at rest
    /// ([`repose_friction`]); `None` for a cohesive material.
    tan_repose: Option<f64>,
}

impl ColumnReport {
    /// The report of body `name`, measured on the scene's initial particles.
    pub fn new(scene: &Scene, name: &str) -> Option<Self> {
        let body = scene.bodies.iter().position(|b| b.name == name)? as u32;
        let p = fill_bodies(scene);
        let pts: Vec<[f64; 2]> = (0..p.len())
            .filter(|&i| p.body[i] == body)
            .map(|i| p.pos[i])
            .collect();
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for q in &pts {
            for c in 0..2 {
                lo[c] = lo[c].min(q[c]);
                hi[c] = hi[c].max(q[c]);
            }
        }
        let h0 = hi[1] - lo[1];
        Some(ColumnReport {
            body,
            x0: lo[0],
            y0: lo[1],
            l0: hi[0] - lo[0],
            h0,
            spacing: scene.bodies[body as usize].spacing,
            tan_repose: repose_friction(material_of(scene, &scene.bodies[body as usize]))
                .map(f64::tan),
        })
    }

    /// Angle to the horizontal of the early failure plane, from the
    /// particles' positions in `state` and their speeds in `res`: see
    /// [`failure_plane_angle`], with moving meaning faster than a tenth of
    /// the fastest particle. The driver measures it on the first step, whose
    /// `state` is the initial configuration (with `[adapt]`, the cloud of
    /// the step's last cycle, still unmoved): the
    /// mechanism by which the column at rest starts to collapse. (Later the
    /// moving wedge has left the rows of the initial lattice, and with
    /// critical-state dilatancy the band has lost its dilation.)
    pub fn failure_angle(&self, state: &State, res: &StepResult) -> Option<f64> {
        let p = &state.particles;
        let ids: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] == self.body).collect();
        let speed = |i: usize| res.velocity[i][0].hypot(res.velocity[i][1]);
        let vmax = ids.iter().map(|&i| speed(i)).fold(0.0, f64::max);
        let points: Vec<([f64; 2], bool)> = ids
            .iter()
            .map(|&i| (p.pos[i], speed(i) > 0.1 * vmax))
            .collect();
        failure_plane_angle(&points, [self.x0 + self.l0, self.y0], self.spacing)
    }

    /// Runout and height are read off the particles that belong to the
    /// triangles of the final mesh; isolated particles thrown ahead of the
    /// front do not count.
    pub fn summary(
        &self,
        state: &State,
        triangles: &[[u64; 3]],
        failure_angle: Option<f64>,
    ) -> ColumnSummary {
        let (meshed, boundary) = meshed_particles(state.particles.len(), triangles);
        let p = &state.particles;
        let ids = (0..p.len()).filter(|&i| p.body[i] == self.body && meshed[i]);
        let runout = ids.clone().map(|i| p.pos[i][0]).fold(f64::MIN, f64::max) - self.x0;
        let height = ids.map(|i| p.pos[i][1]).fold(f64::MIN, f64::max) - self.y0;
        // The fronts behind which 99 % and 95 % of the column's area lie
        // (every particle, in the mesh or not, weighted by h²): they do not
        // hang on whether the last particles of a thin front are in a
        // triangle.
        let all: Vec<(f64, f64)> = (0..p.len())
            .filter(|&i| p.body[i] == self.body)
            .map(|i| {
                (
                    p.pos[i][0],
                    state.particles.spacing[i] * state.particles.spacing[i],
                )
            })
            .collect();
        let front = |q: f64| (weighted_quantile(&all, q) - self.x0 - self.l0) / self.l0;
        let a = self.h0 / self.l0;
        let lube = lube_runout(a);
        let bounds = self.tan_repose.map(|t| static_deposit_bounds(a, t));
        let surface: Vec<[f64; 2]> = (0..p.len())
            .filter(|&i| p.body[i] == self.body && boundary[i])
            .map(|i| [p.pos[i][0] - self.x0, p.pos[i][1] - self.y0])
            .collect();
        let slope = deposit_slope(&surface, self.spacing);
        ColumnSummary {
            initial_width: self.l0,
            initial_height: self.h0,
            aspect_ratio: a,
            runout,
            final_height: height,
            normalised_runout: (runout - self.l0) / self.l0,
            normalised_front_99: front(0.99),
            normalised_front_95: front(0.95),
            lube_normalised_runout: lube,
            final_height_over_initial: height / self.h0,
            failure_angle_deg: failure_angle,
            repose_friction_angle_deg: self.tan_repose.map(|t| t.atan().to_degrees()),
            deposit_slope_deg: slope,
            static_bound_normalised_runout: bounds.map(|b| b.0),
            static_bound_final_height: bounds.map(|b| b.1 * self.l0),
        }
    }
}

/// Lube et al. (2005): (L∞ − L0)/L0 of a column of aspect ratio `a`,
/// 1.2·a below a = 1.8 and 1.9·a^(2/3) beyond (the law's second regime
/// starts at 2.8; between them this takes the second).
pub fn lube_runout(a: f64) -> f64 {
    if a < 1.8 {
        1.2 * a
    } else {
        1.9 * a.powf(2.0 / 3.0)
    }
}

/// Lube et al. (2005): H∞/L0 of a column of aspect ratio `a`, a (the top
/// untouched) below a = 1.15 and a^0.4 beyond.
pub fn lube_height(a: f64) -> f64 {
    if a < 1.15 {
        a
    } else {
        a.powf(0.4)
    }
}

/// Slope (degrees, falling away from the wall) of a deposit's free surface
/// between 20 % and 80 % of its height: a least-squares line through the
/// highest of its boundary particles `points` (x from the wall, y from the
/// floor) in each bin of width `h` whose height lies in that band. (The
/// highest of all particles in a bin would be an interior one wherever the
/// surface particles lie more than h apart, as they do on a face that has
/// flowed.) `None` with fewer than three
/// such bins (a deposit with no slope to speak of).
pub fn deposit_slope(points: &[[f64; 2]], h: f64) -> Option<f64> {
    let height = points.iter().map(|q| q[1]).fold(f64::MIN, f64::max);
    let mut top = std::collections::BTreeMap::<i64, f64>::new();
    for q in points {
        let bin = (q[0] / h).round() as i64;
        let y = top.entry(bin).or_insert(f64::MIN);
        *y = y.max(q[1]);
    }
    let band: Vec<(f64, f64)> = top
        .into_iter()
        .filter(|&(_, y)| y > 0.2 * height && y < 0.8 * height)
        .map(|(b, y)| (b as f64 * h, y))
        .collect();
    if band.len() < 3 {
        return None;
    }
    let n = band.len() as f64;
    let (mx, my) = band
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / n, b + y / n));
    let (sxy, sxx) = band.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    Some((-sxy / sxx).atan().to_degrees())
}

/// The friction angle (radians) of the steepest free surface a material can
/// stand at rest: its yield cone's φ, which for Davis's reduction is φ*.
/// A pressure-iteration material yields by the φ-cone (it only flows by
/// the ψ-cone), so any slope up to φ has a statically admissible stress
/// field. `None` for cohesive materials (a cohesive slope stands steeper up
/// to a height) and for φ = 0.
pub fn repose_friction(m: &crate::scene::Material) -> Option<f64> {
    use crate::scene::{Model, NonAssociated};
    let phi = m.friction_angle.to_radians();
    if m.cohesion > 0.0 || phi <= 0.0 || m.model == Model::Tresca {
        return None;
    }
    if m.nonassociated == NonAssociated::PressureIteration {
        return Some(phi);
    }
    let psi = m.dilation_angle.map_or(phi, f64::to_radians);
    Some(crate::assembly::davis(0.0, phi, psi).1)
}

/// Bounds on the deposit at rest of a cohesionless column of aspect ratio
/// `a` = H0/L0 against a wall, whatever its dynamics, from three facts: its
/// area is kept (ψ = 0), it is nowhere higher than H0, and no part of its
/// surface is steeper than the repose angle (tan = `tan_phi`). Its height
/// profile then lies above `min(H, tan_phi·(L∞ − x))` for its height H at
/// the wall, so `H0·L0 ≥ H·L∞ − H²/(2·tan_phi)`. Returns the least
/// (L∞ − L0)/L0 and the greatest H∞/L0:
/// - `a ≤ 2·tan_phi`: `a/(2·tan_phi)` and `a` (a trapezoid with its top
///   untouched);
/// - beyond: `√(2a/tan_phi) − 1` and `√(2a·tan_phi)` (a triangle at the
///   repose angle: the top must come down).
///
/// With φ = 19.8°, a = 0.5: 0.694, above Lube et al.'s 1.2·a = 0.6 by 16 %.
pub fn static_deposit_bounds(a: f64, tan_phi: f64) -> (f64, f64) {
    if a <= 2.0 * tan_phi {
        (a / (2.0 * tan_phi), a)
    } else {
        ((2.0 * a / tan_phi).sqrt() - 1.0, (2.0 * a * tan_phi).sqrt())
    }
}

/// The smallest x such that the weights of the points at or before it make
/// up at least the fraction `q` of the total (`points`: (x, weight)).
pub fn weighted_quantile(points: &[(f64, f64)], q: f64) -> f64 {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = sorted.iter().map(|p| p.1).sum();
    let mut acc = 0.0;
    for &(x, w) in &sorted {
        acc += w;
        if acc >= q * total {
            return x;
        }
    }
    sorted.last().map_or(f64::NAN, |p| p.0)
}

/// Angle (degrees, to the horizontal) of the plane through the toe `toe`
/// that separates the moving from the resting particles, fitted by least
/// squares over the rows of the initial lattice.
///
/// `points` holds each particle's initial position and whether it moves.
/// Particles within a quarter `spacing` in height form a row. In a row the
/// plane crosses midway between the leftmost moving particle and its
/// resting neighbour on the left; rows that move whole, or not at all, or
/// lie at the toe's height, say nothing. With `(Δx_r, Δy_r)` the crossing's
/// offset from the toe, `cot θ = Σ Δy_r·Δx_r / Σ Δy_r²`. `None` with fewer
/// than two rows.
pub fn failure_plane_angle(
    points: &[([f64; 2], bool)],
    toe: [f64; 2],
    spacing: f64,
) -> Option<f64> {
    let mut sorted: Vec<&([f64; 2], bool)> = points
        .iter()
        .filter(|(q, _)| q[0] <= toe[0] + 1e-9 * spacing)
        .collect();
    sorted.sort_by(|a, b| a.0[1].total_cmp(&b.0[1]).then(a.0[0].total_cmp(&b.0[0])));
    let (mut sxy, mut syy, mut rows) = (0.0, 0.0, 0);
    let mut start = 0;
    while start < sorted.len() {
        let mut end = start + 1;
        while end < sorted.len() && sorted[end].0[1] - sorted[end - 1].0[1] < 0.25 * spacing {
            end += 1;
        }
        let mut row: Vec<&([f64; 2], bool)> = sorted[start..end].to_vec();
        row.sort_by(|a, b| a.0[0].total_cmp(&b.0[0]));
        let y = row.iter().map(|(q, _)| q[1]).sum::<f64>() / row.len() as f64;
        let dy = y - toe[1];
        if let Some(k) = row.iter().position(|(_, moving)| *moving) {
            if k > 0 && dy > 0.25 * spacing {
                let crossing = 0.5 * (row[k - 1].0[0] + row[k].0[0]);
                sxy += dy * (toe[0] - crossing);
                syy += dy * dy;
                rows += 1;
            }
        }
        start = end;
    }
    (rows >= 2 && sxy > 0.0).then(|| syy.atan2(sxy).to_degrees())
}

#[cfg(test)]
mod tests {

    /// 100 unit-weight points at x = 1 … 100: the 95 % point is x = 95 and
    /// the 99 % point x = 99; a heavy point moves the quantile to itself.
    #[test]
    fn weighted_quantile_counts_weights() {
        let mut pts: Vec<(f64, f64)> = (1..=100).rev().map(|k| (k as f64, 1.0)).collect();
        assert_eq!(super::weighted_quantile(&pts, 0.95), 95.0);
        assert_eq!(super::weighted_quantile(&pts, 0.99), 99.0);
        assert_eq!(super::weighted_quantile(&pts, 1.0), 100.0);
        pts.push((0.5, 900.0));
        assert_eq!(super::weighted_quantile(&pts, 0.9), 0.5);
        assert_eq!(super::weighted_quantile(&pts, 0.95), 50.0);
    }

    /// A trapezoid deposit on a square lattice (spacing h): flat top of
    /// height 0.1 to x = 0.1, then a face at 20° down to the floor; every
    /// lattice point under the surface. The fit of the face's middle 60 %
    /// reads 20° within the lattice's bound (the column top is within h of
    /// the face in each bin: under 1° over a face 14 h long).
    #[test]
    fn deposit_slope_reads_a_trapezoids_face() {
        let (h, top, beta) = (0.005, 0.1, 20f64.to_radians());
        let toe = 0.1 + top / beta.tan();
        let mut pts = Vec::new();
        for i in 0..=((toe / h) as i64 + 1) {
            let x = i as f64 * h;
            let surface = top.min((toe - x) * beta.tan());
            for j in 0..=((top / h).round() as i64) {
                let y = j as f64 * h;
                if y <= surface + 1e-12 {
                    pts.push([x, y]);
                }
            }
        }
        let angle = super::deposit_slope(&pts, h).unwrap();
        assert!((angle - 20.0).abs() < 1.0, "{angle}°");
        // A flat layer has no face.
        let flat: Vec<[f64; 2]> = (0..50).map(|i| [i as f64 * h, 0.01]).collect();
        assert_eq!(super::deposit_slope(&flat, h), None);
    }

    /// Pressure iteration yields by the φ-cone: it stands up to φ. Davis's
    /// ψ = 0 stands up to φ* = atan(sin φ); associated flow up to φ; a
    /// cohesive material has no repose angle.
    #[test]
    fn repose_friction_is_the_yield_cones_angle() {
        use crate::scene::{Material, Model, NonAssociated};
        let m = |c: f64, psi: Option<f64>, na: NonAssociated| Material {
            name: "bars".into(),
            model: Model::MohrCoulomb,
            cohesion: c,
            friction_angle: 19.8,
            dilation_angle: psi,
            nonassociated: na,
            dilatancy_strain: None,
            density: 2650.0,
        };
        let phi = 19.8f64.to_radians();
        let pi = super::repose_friction(&m(0.0, Some(0.0), NonAssociated::PressureIteration));
        assert_eq!(pi, Some(phi));
        let davis = super::repose_friction(&m(0.0, Some(0.0), NonAssociated::Davis)).unwrap();
        assert!((davis.tan() - phi.sin()).abs() < 1e-15);
        assert_eq!(
            super::repose_friction(&m(0.0, None, NonAssociated::Davis)),
            Some(phi)
        );
        assert_eq!(
            super::repose_friction(&m(1.0, Some(0.0), NonAssociated::Davis)),
            None
        );
    }

    /// The bounds against a brute-force search over the deposits they
    /// assume: every profile `min(H, t·(L − x))` with H ≤ H0 and the
    /// column's area, on a fine grid of H. The least L and the greatest H
    /// found must match the closed forms on both sides of a = 2t.
    #[test]
    fn static_deposit_bounds_match_a_search_over_profiles() {
        let t = 19.8f64.to_radians().tan();
        for a in [0.25, 0.5, 0.7, 0.75, 1.0, 2.0, 4.0] {
            let (l0, h0) = (1.0, a);
            let (mut least_l, mut most_h) = (f64::MAX, 0.0f64);
            for k in 1..=200_000 {
                let h = h0 * k as f64 / 200_000.0;
                // Area of min(h, t(L − x)) over 0 ≤ x ≤ L, with L ≥ h/t.
                let l = (l0 * h0 + h * h / (2.0 * t)) / h;
                if l >= h / t {
                    least_l = least_l.min(l);
                    most_h = most_h.max(h);
                }
            }
            let (r, hmax) = super::static_deposit_bounds(a, t);
            assert!((least_l - 1.0 - r).abs() < 1e-6 * (1.0 + r), "a = {a}");
            assert!((most_h - hmax).abs() < 1e-4 * hmax, "a = {a}");
        }
        // The default column (configs/column_collapse.toml, a = 0.5): 16 %
        // above Lube's 1.2·a.
        let (r, h) = super::static_deposit_bounds(0.5, t);
        assert!((r - 0.6944).abs() < 1e-4 && h == 0.5);
    }

    /// A wedge cut off by a plane through the toe at a known angle, on a
    /// staggered lattice. Each row's crossing is within h/2 of the plane,
    /// so `|Δcot θ| ≤ (h/2)·Σ Δy/Σ Δy²` and `|Δθ| ≤ |Δcot θ|·sin²θ`; the fit
    /// must fall within that bound (under 3.2° for this 0.2 × 0.1 column at
    /// h = 0.01). The top row alone, the measure this replaced, is
    /// quantised to `atan(H/(k·h))`: 45.0°, 48.0°, 51.3°, 55.0°, 59.0°.
    /// (60° is a lattice direction: the plane then runs through particles,
    /// and which side they fall is a tie.)
    #[test]
    fn failure_plane_angle_recovers_a_wedge() {
        let (h, width, height) = (0.01, 0.2, 0.1);
        for deg in [45.0f64, 50.0, 54.9, 58.0] {
            let cot = 1.0 / deg.to_radians().tan();
            let mut points = Vec::new();
            let mut r = 0;
            while r as f64 * 0.5 * 3f64.sqrt() * h <= height + 1e-12 {
                let y = r as f64 * 0.5 * 3f64.sqrt() * h;
                let mut x = if r % 2 == 1 { 0.5 * h } else { 0.0 };
                while x <= width + 1e-12 {
                    points.push(([x, y], x > width - y * cot));
                    x += h;
                }
                r += 1;
            }
            let fitted = super::failure_plane_angle(&points, [width, 0.0], h).unwrap();
            let dy: Vec<f64> = (1..r).map(|k| k as f64 * 0.5 * 3f64.sqrt() * h).collect();
            let bound = 0.5 * h * dy.iter().sum::<f64>() / dy.iter().map(|y| y * y).sum::<f64>()
                * deg.to_radians().sin().powi(2);
            assert!(bound.to_degrees() < 3.2);
            assert!(
                (fitted - deg).abs() <= bound.to_degrees(),
                "{deg}° fitted as {fitted}° (bound {}°)",
                bound.to_degrees()
            );
        }
        // Nothing moving, or everything: no plane.
        let still = vec![
            ([0.0, 0.0], false),
            ([0.0, 0.01], false),
            ([0.0, 0.02], false),
        ];
        assert_eq!(super::failure_plane_angle(&still, [0.2, 0.0], 0.01), None);
    }
}
