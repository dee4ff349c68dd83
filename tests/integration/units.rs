//! The program is unit-free (docs/design.md §2.4): a scene gives the same
//! answer whatever the scale of its stresses, so the solver's tolerances
//! are relative. Before scaling, a footing with c = 1e-9 reported
//! N_c = 183 instead of 5.16 and c = 1e9 hit the iteration limit.

use crate::common::{fresh_dir, run_in_process};
use pfem::scene::Scene;
use std::path::Path;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn bearing_capacity_factor_is_the_same_over_eighteen_decades_of_cohesion() {
    let mut base = Scene::load(Path::new("tests/scenes/footing_tresca_uniform.toml")).unwrap();
    base.time.steps = 1;
    let factor = |c: f64| {
        let mut s = base.clone();
        s.materials[0].cohesion = c;
        s.name = format!("footing_c{c:e}");
        let sum = run_in_process(&s, &fresh_dir("units", &s.name), 1);
        sum.bearing_capacity_factor
            .expect("bearing-capacity report")
    };
    let unit = factor(1.0);
    assert!(unit > 4.0, "the footing carries load: N_c = {unit}");
    for c in [1e-9, 1e9] {
        let scaled = factor(c);
        assert!(
            rel(scaled, unit) < 1e-7,
            "N_c at c = {c:e}: {scaled} against {unit} at c = 1"
        );
    }
}

#[test]
fn column_motion_is_the_same_for_any_density() {
    let mut base = Scene::load(Path::new("tests/scenes/column_tiny.toml")).unwrap();
    base.time.steps = 5;
    base.output.vtk = false;
    base.output.checkpoint_every = 0;
    let run = |scale: f64| {
        let mut s = base.clone();
        s.materials[0].density *= scale;
        s.name = format!("column_rho{scale:e}");
        let sum = run_in_process(&s, &fresh_dir("units", &s.name), 1);
        (
            sum.kinetic_energy_final / scale,
            sum.granular_column.expect("column report").runout,
        )
    };
    let (ke, runout) = run(1.0);
    assert!(ke > 0.0, "the column moves");
    let (ke_light, runout_light) = run(1e-9);
    assert!(
        rel(ke_light, ke) < 1e-6,
        "kinetic energy/ρ {ke_light} against {ke}"
    );
    assert!(
        rel(runout_light, runout) < 1e-9,
        "runout {runout_light} against {runout}"
    );
}

/// `v` with every number under the keys of `lengths` multiplied by `s`.
fn scale_lengths(v: &mut toml::Value, s: f64, lengths: &[&str], inside: bool) {
    match v {
        toml::Value::Float(x) if inside => *x *= s,
        toml::Value::Integer(i) if inside => *v = toml::Value::Float(*i as f64 * s),
        toml::Value::Array(a) => a
            .iter_mut()
            .for_each(|x| scale_lengths(x, s, lengths, inside)),
        toml::Value::Table(t) => {
            for (k, x) in t.iter_mut() {
                let inside = inside || lengths.contains(&k.as_str());
                scale_lengths(x, s, lengths, inside);
            }
        }
        _ => {}
    }
}

#[test]
fn bearing_capacity_factor_is_the_same_for_lengths_in_any_unit() {
    // Every length (shapes, spacing, the footing's velocity: the time step
    // stays) scaled by 10^k. The cloud's spacing at 1e-18 is 2.5e-19: the
    // triangulator once dropped such points as duplicates (an absolute
    // 4.4e-16) and the footing met one element, N_c = −0.0; at 1e-15 it
    // was 1.6 % low.
    let path = Path::new("tests/scenes/footing_tresca_uniform.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let factor = |s: f64| {
        let mut v: toml::Value = toml::from_str(&text).unwrap();
        scale_lengths(&mut v, s, &["shape", "spacing", "velocity"], false);
        let mut scene = Scene::from_toml(&toml::to_string(&v).unwrap(), path).unwrap();
        scene.name = format!("footing_length{s:e}");
        let sum = run_in_process(&scene, &fresh_dir("units", &scene.name), 2);
        sum.bearing_capacity_factor
            .expect("bearing-capacity report")
    };
    let unit = factor(1.0);
    assert!(unit > 4.0, "the footing carries load: N_c = {unit}");
    for s in [1e-18, 1e-15, 1e18] {
        let scaled = factor(s);
        assert!(
            rel(scaled, unit) < 1e-7,
            "N_c with lengths × {s:e}: {scaled} against {unit}"
        );
    }
}
