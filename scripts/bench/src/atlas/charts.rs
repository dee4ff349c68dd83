//! The atlas's charts: per sweep, the answers and the area drift.

use super::{Case, Outcome};
use pfem::output::{line_chart, Curve};
use std::path::Path;

/// Writes OUT/atlas_SWEEP.png and OUT/atlas_SWEEP_drift.png for each sweep.
pub(super) fn write(out: &Path, cases: &[Case], outcomes: &[Outcome]) -> Result<(), pfem::Error> {
    let mut sweeps: Vec<&str> = cases.iter().map(|c| c.sweep).collect();
    sweeps.dedup();
    for sweep in sweeps {
        let mut answers: Vec<Curve> = Vec::new();
        let mut drifts: Vec<Curve> = Vec::new();
        // A sweep with no reference at all charts its answers as they are.
        let raw = cases
            .iter()
            .zip(outcomes)
            .filter(|(c, _)| c.sweep == sweep)
            .all(|(_, o)| !o.reference.is_finite());
        for (c, o) in cases.iter().zip(outcomes).filter(|(c, _)| c.sweep == sweep) {
            let rel = if raw {
                o.answer
            } else {
                100.0 * (o.answer - o.reference) / o.reference
            };
            for (curves, y) in [(&mut answers, rel), (&mut drifts, 100.0 * o.area_drift)] {
                if !y.is_finite() {
                    continue;
                }
                match curves.iter_mut().find(|s| s.name == c.scene_label) {
                    Some(s) => s.points.push((c.x, y)),
                    None => curves.push(Curve {
                        name: c.scene_label.clone(),
                        points: vec![(c.x, y)],
                    }),
                }
            }
        }
        let log_x = sweep == "dt";
        let x_label = match sweep {
            "dt" => "Δt / accuracy-limited Δt",
            "alpha" => "α",
            "disorder" => "jitter / h",
            "random" => "0 = lattice, k = random cloud of seed k",
            "element" => "0 = T3, 1 = T6",
            "interface" => "μ (2 = rough)",
            "material" => "0: ψ = 0, 1: ψ = φ → 0 (critical state), 2: ψ = φ",
            "blade" => "blade width / h",
            "slope" => "γH/c",
            _ => "aspect ratio a (columns), depth / B or D (footing, pipe)",
        };
        let (title, y_label) = if raw {
            (format!("atlas, {sweep}: answer"), "answer (table's units)")
        } else {
            (
                format!("atlas, {sweep}: answer against its reference"),
                "answer vs reference [%]",
            )
        };
        if !answers.is_empty() {
            line_chart(
                &out.join(format!("atlas_{sweep}.png")),
                &title,
                x_label,
                y_label,
                &answers,
                log_x,
                false,
            )?;
        }
        if !drifts.is_empty() {
            line_chart(
                &out.join(format!("atlas_{sweep}_drift.png")),
                &format!("atlas, {sweep}: area drift over the run"),
                x_label,
                "area change [%]",
                &drifts,
                log_x,
                false,
            )?;
        }
    }
    Ok(())
}
