//! `pfem::output`'s other files: the `.pvd` series, history.csv, summary.json
//! and the charts, checked byte for byte or value for value.

use super::output_vtk::{no_tmp_left, test_dir};
use pfem::output::*;
use pfem::record::{BodyRecord, EnergyRecord, StepRecord};

#[test]
fn pvd_escapes_names_and_rejects_non_finite_times() {
    let dir = test_dir("pvd");
    let mut s = Series::new();
    s.push(1e-7, "a&b.vtu");
    s.push_part(123456.5, "bodies_\"1\".vtu", 1);
    let text = s.to_xml(&dir.join("s.pvd")).unwrap();
    assert!(
        text.contains("timestep=\"0.0000001\" group=\"\" part=\"0\" file=\"a&amp;b.vtu\""),
        "{text}"
    );
    assert!(
        text.contains(
            "timestep=\"123456.5\" group=\"\" part=\"1\" file=\"bodies_&quot;1&quot;.vtu\""
        ),
        "{text}"
    );
    s.push(f64::NAN, "x.vtu");
    let err = s.write(&dir.join("s.pvd")).unwrap_err();
    assert!(matches!(err, OutputError::InvalidData { .. }), "{err}");
    assert!(!dir.join("s.pvd").exists());
}

#[test]
fn history_csv_round_trips_exactly() {
    let dir = test_dir("history");
    let path = dir.join("history.csv");
    let reals = [
        1.0 / 3.0,
        1e-300,
        f64::MAX,
        0.1 + 0.2,
        f64::MIN_POSITIVE,
        -2.5e-17,
        1e21,
        -0.0,
        6.02214076e23,
    ];
    // Record k carries the extreme values in rotation through every field.
    let record = |k: usize| {
        let v = |i: usize| reals[(k + i) % reals.len()];
        StepRecord {
            step: k + 1,
            time: v(0),
            dt: v(1),
            retries: k as u32,
            particles: 100 + k,
            elements: 200 + k,
            area: v(2),
            kinetic_energy: v(3),
            ipm_iterations: 17,
            pressure_iterations: 1,
            pressure_change: v(4),
            bodies: vec![BodyRecord {
                x: [v(5), v(6)],
                force: [v(7), v(8)],
                centroid: [v(0), v(1)],
                displacement: [v(2), v(3)],
                velocity: [v(4), v(5)],
                omega: v(6),
                angle: v(7),
                moment: v(8),
            }],
            energy: EnergyRecord {
                residual: v(1),
                misfit: v(2),
                ..EnergyRecord::default()
            },
        }
    };
    let names = vec!["footing".to_string()];
    let mut h = History::create(&path, &names).unwrap();
    let written: Vec<StepRecord> = (0..reals.len()).map(record).collect();
    for r in &written {
        h.push(r).unwrap();
    }
    let mut wrong = record(0);
    wrong.bodies.clear();
    let err = h.push(&wrong).unwrap_err();
    assert!(
        matches!(
            err,
            OutputError::ColumnCount {
                expected: 36,
                found: 23,
                ..
            }
        ),
        "{err}"
    );
    assert_eq!(h.rows(), reals.len());
    // Flushed per row: readable while `h` is still open, bit for bit.
    let back = HistoryFile::read(&path).unwrap();
    assert_eq!(back.bodies, names);
    let bits = |r: &StepRecord| -> Vec<u64> {
        let mut v = vec![r.time, r.dt, r.area, r.kinetic_energy, r.pressure_change];
        let b = &r.bodies[0];
        v.extend(
            b.x.iter()
                .chain(&b.force)
                .chain(&b.centroid)
                .chain(&b.displacement),
        );
        v.extend(b.velocity.iter().chain(&[b.omega, b.angle, b.moment]));
        v.extend([r.energy.residual, r.energy.misfit]);
        v.iter().map(|x| x.to_bits()).collect()
    };
    assert_eq!(back.records, written);
    for (got, want) in back.records.iter().zip(&written) {
        assert_eq!(bits(got), bits(want));
    }
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("step,time,dt,retries,particles,elements,area,kinetic_energy,"));
    assert!(text.contains(",footing_x,footing_y,footing_fx,"));
    assert!(
        !text.lines().skip(1).any(|l| l.contains('e')),
        "values must be written without exponents: {text}"
    );
    drop(h);
    for bad in ["a,b", "a\"b", "line\nbreak"] {
        assert!(matches!(
            History::create(&path, &[bad.to_string()]),
            Err(OutputError::InvalidData { .. })
        ));
    }
}

#[test]
fn summary_json_is_pretty_with_trailing_newline() {
    let dir = test_dir("summary");
    let path = dir.join("summary.json");
    let v = serde_json::json!({"limit_load_factor": 5.14, "runout": 0.25, "wall_s": 1.5});
    write_json_atomic(&path, &v).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.ends_with("}\n"));
    assert!(text.contains("\n  \"runout\": 0.25"));
    assert_eq!(serde_json::from_str::<serde_json::Value>(&text).unwrap(), v);
    no_tmp_left(&dir);
}

#[test]
fn charts_have_the_right_format_and_size() {
    let dir = test_dir("chart");
    let series = [
        Curve {
            name: "T6".into(),
            points: vec![(200.0, 0.05), (800.0, 0.02), (3200.0, 0.008)],
        },
        Curve {
            name: "T3 crossed".into(),
            points: vec![(200.0, 0.06), (800.0, 0.03), (3200.0, 0.01)],
        },
    ];
    let png = dir.join("convergence.png");
    let text = line_chart(
        &png,
        "Prandtl footing",
        "elements",
        "relative error",
        &series,
        true,
        true,
    )
    .unwrap();
    eprintln!("chart text: {text:?}");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&bytes[12..16], b"IHDR");
    let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((width, height), (1000, 700));
    // The labels need a TrueType font, which scripts/setup.sh installs
    // (fonts-dejavu-core): a chart without text fails here.
    assert!(
        matches!(text, ChartText::Drawn { .. }),
        "{text:?}: no font found (run scripts/setup.sh, or set PFEM_FONT)"
    );

    let svg = dir.join("history.SVG");
    line_chart(&svg, "energy", "time", "E", &series, false, false).unwrap();
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(
        s.starts_with("<svg") && s.contains("width=\"1000\"") && s.contains("height=\"700\""),
        "{}",
        &s[..200]
    );
    line_chart(&dir.join("empty.png"), "empty", "x", "y", &[], false, true).unwrap();

    let bad = [Curve {
        name: "drop".into(),
        points: vec![(1.0, 1.0), (2.0, 0.0)],
    }];
    let err = line_chart(&dir.join("bad.png"), "t", "x", "y", &bad, false, true).unwrap_err();
    match &err {
        OutputError::LogAxis { series, axis, .. } => {
            assert_eq!((series.as_str(), *axis), ("drop", "y"))
        }
        other => panic!("expected LogAxis, got {other:?}"),
    }
    assert!(err.to_string().contains("drop"), "{err}");
    let nan = [Curve {
        name: "n".into(),
        points: vec![(f64::NAN, 1.0)],
    }];
    assert!(matches!(
        line_chart(&dir.join("nan.png"), "t", "x", "y", &nan, false, false),
        Err(OutputError::InvalidData { .. })
    ));
    assert!(matches!(
        line_chart(&dir.join("c.jpg"), "t", "x", "y", &series, false, false),
        Err(OutputError::InvalidData { .. })
    ));
    assert!(!dir.join("bad.png").exists());
    no_tmp_left(&dir);
}

/// A fresh run into a directory an earlier run wrote leaves none of that
/// run's files behind (a later `--resume` used to pick up its checkpoint),
/// and touches no other file.
#[test]
fn a_fresh_run_clears_an_earlier_runs_files_only() {
    const STALE: [&str; 6] = [
        "particles_09999.vtu",
        "rigid_09999.vtu",
        "particles_09999_r3.vtu",
        "particles_09999.pvtu",
        "checkpoint.json",
        "series.pvd",
    ];
    let dir = crate::common::fresh_dir("output_files", "stale");
    std::fs::create_dir_all(&dir).unwrap();
    for stale in STALE {
        std::fs::write(dir.join(stale), "old run").unwrap();
    }
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let mut scene =
        pfem::scene::Scene::load(std::path::Path::new("tests/scenes/footing_small.toml")).unwrap();
    scene.time.steps = 1;
    scene.output.checkpoint_every = 0;
    scene.output.vtk = false;
    crate::common::run_in_process(&scene, &dir, 1);
    for stale in STALE {
        assert!(!dir.join(stale).exists(), "{stale} left behind");
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(dir.join("summary.json").exists());
}
