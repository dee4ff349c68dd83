//! One atlas run and its outcome.

use super::{Case, Outcome, Reference};
use crate::common::{run_scene, runs_dir};
use crate::records::History;
use std::path::Path;

pub(super) fn run_case(out: &Path, c: &Case, first: Option<f64>) -> Outcome {
    let (result, wall) = run_scene(out, &c.scene, &c.path);
    let history = History::read(&runs_dir(out)).ok();
    let (retries, steps, energy_residual) = history.as_ref().map_or((0, 0, f64::NAN), |h| {
        (h.retries(), h.steps(), h.max_energy_residual())
    });
    match result {
        Ok(s) => {
            let answer = c.answer.read(&s);
            let reference = match c.reference {
                Reference::Value(v) => v,
                Reference::Lube => s.column().lube_normalised_runout(),
                Reference::First => first.unwrap_or(answer),
                Reference::None => f64::NAN,
            };
            Outcome {
                error: None,
                steps: s.steps(),
                retries,
                at_rest: s.stopped_at_rest(),
                area_drift: s.area_change(),
                energy_residual,
                answer,
                reference,
                wall,
            }
        }
        Err(e) => Outcome {
            error: Some(e.to_string().replace(['\n', '|'], " ")),
            steps,
            retries,
            at_rest: false,
            area_drift: f64::NAN,
            energy_residual,
            answer: f64::NAN,
            reference: f64::NAN,
            wall,
        },
    }
}
