use super::*;
use crate::energy::EnergyBudget;
use crate::output::{History, HistoryFile};
use serde::de::DeserializeOwned;

/// history.csv of tests/scenes/pipe_weight_small.toml cut to 4 steps, as
/// the pfem of the hand-made cell writer wrote it: four rigid bodies.
const PIPE_HISTORY: &str = include_str!("history_pipe_weight_small.csv");

/// Reals that a text form can get wrong: thirds, the extremes, a
/// subnormal, negative zero, large and small exponents, non-finite values.
const REALS: [f64; 12] = [
    1.0 / 3.0,
    1e-300,
    f64::MAX,
    0.1 + 0.2,
    f64::MIN_POSITIVE,
    5e-324,
    -2.5e-17,
    1e21,
    -0.0,
    6.02214076e23,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

/// Record `k` of a history with `bodies` rigid bodies: [`REALS`] in
/// rotation through every real.
fn record(k: usize, bodies: usize) -> StepRecord {
    let mut i = k;
    let mut v = || {
        i += 1;
        REALS[i % REALS.len()]
    };
    StepRecord {
        step: k + 1,
        time: v(),
        dt: v(),
        retries: k as u32,
        particles: usize::MAX - k,
        elements: 200 + k,
        area: v(),
        kinetic_energy: v(),
        ipm_iterations: u32::MAX,
        pressure_iterations: 1,
        pressure_change: v(),
        bodies: (0..bodies)
            .map(|_| BodyRecord {
                x: [v(), v()],
                force: [v(), v()],
                centroid: [v(), v()],
                displacement: [v(), v()],
                velocity: [v(), v()],
                omega: v(),
                angle: v(),
                moment: v(),
            })
            .collect(),
        energy: EnergyRecord {
            budget: EnergyBudget {
                inertia: v(),
                kinetic_change: v(),
                numerical_dissipation: v(),
                work_gravity_soil: v(),
                work_gravity_bodies: v(),
                work_applied: v(),
                work_driven: v(),
                dissipation_plastic: v(),
                dissipation_contact: v(),
                solver_gap: v(),
            },
            residual: v(),
            misfit: v(),
        },
    }
}

/// Every real of a record, as bits (so that `-0.0` differs from `0.0`).
fn bits(r: &StepRecord) -> Vec<u64> {
    let mut v = vec![r.time, r.dt, r.area, r.kinetic_energy, r.pressure_change];
    for b in &r.bodies {
        for p in [b.x, b.force, b.centroid, b.displacement, b.velocity] {
            v.extend(p);
        }
        v.extend([b.omega, b.angle, b.moment]);
    }
    let e = &r.energy;
    let t = &e.budget;
    v.extend([
        t.inertia,
        t.kinetic_change,
        t.numerical_dissipation,
        t.work_gravity_soil,
        t.work_gravity_bodies,
        t.work_applied,
        t.work_driven,
        t.dissipation_plastic,
        t.dissipation_contact,
        t.solver_gap,
        e.residual,
        e.misfit,
    ]);
    v.iter().map(|x| x.to_bits()).collect()
}

/// `header` and `rows` as CSV text, as the csv crate writes them.
fn csv_text<T: Serialize>(header: &[String], rows: &[T]) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.write_record(header).unwrap();
    for r in rows {
        w.serialize(r).unwrap();
    }
    String::from_utf8(w.into_inner().unwrap()).unwrap()
}

/// The records of CSV `text`, read by its header's names.
fn read_csv<T: DeserializeOwned>(text: &str) -> Vec<T> {
    csv::Reader::from_reader(text.as_bytes())
        .deserialize()
        .collect::<Result<_, _>>()
        .unwrap()
}

#[test]
fn the_headers_are_the_serde_field_names() {
    let names = ["pipe".to_string(), "left_wall".to_string()];
    let h = StepRecord::header(&names);
    let mut want: Vec<String> = "step time dt retries particles elements area kinetic_energy \
         ipm_iterations pressure_iterations pressure_change"
        .split(' ')
        .map(String::from)
        .collect();
    for n in &names {
        for c in "x y fx fy cx cy dx dy vx vy omega angle moment".split(' ') {
            want.push(format!("{n}_{c}"));
        }
    }
    want.extend(
        "energy_inertia energy_kinetic_change energy_numerical work_gravity_soil \
         work_gravity_bodies work_applied work_driven dissipation_plastic dissipation_contact \
         energy_solver_gap energy_residual energy_misfit"
            .split(' ')
            .map(String::from),
    );
    assert_eq!(h, want);
    assert_eq!(StepRecord::width(2), h.len());
    assert_eq!(StepRecord::bodies_of(&h), Some(names.to_vec()));
    assert_eq!(StepRecord::bodies_of(&h[..11]), Some(vec![]));
    let mut odd = h.clone();
    odd.push("pipe_z".into());
    assert_eq!(StepRecord::bodies_of(&odd), None);
    assert_eq!(
        TimingRecord::header(),
        ["step", "t_mesh", "t_assemble", "t_solve", "t_output"]
    );
    assert_eq!(
        AdaptRecord::header(),
        ["step", "cycle", "particles", "objective"]
    );
    assert!(columns::<SeriesEntry>().is_empty());
}

#[test]
fn a_step_record_written_and_read_back_is_the_same_bits() {
    for bodies in [0, 1, 3] {
        let names: Vec<String> = (0..bodies).map(|b| format!("body_{b}")).collect();
        let written: Vec<StepRecord> = (0..REALS.len()).map(|k| record(k, bodies)).collect();
        let text = csv_text(&StepRecord::header(&names), &written);
        let back: Vec<StepRecord> = read_csv(&text);
        assert_eq!(back.len(), written.len());
        for (got, want) in back.iter().zip(&written) {
            assert_eq!(bits(got), bits(want));
            assert_eq!(got, want);
        }
        // Reals as `{}` writes them: never an exponent.
        assert!(
            !text.lines().skip(1).any(|l| l.contains('e')),
            "an exponent: {text}"
        );
        assert!(text.contains(",inf,") && text.contains(",-inf,") && text.contains(",-0,"));
    }
}

#[test]
fn a_history_row_is_read_by_column_name_not_position() {
    let want = record(3, 2);
    let names = ["a".to_string(), "b".to_string()];
    let text = csv_text(&StepRecord::header(&names), std::slice::from_ref(&want));
    let reversed_line = |l: &str| l.rsplit(',').collect::<Vec<_>>().join(",");
    // Every column in reverse order: the bodies are read in the order of
    // their first column, so they come back swapped.
    let reversed: String = text.lines().map(|l| reversed_line(l) + "\n").collect();
    let back: Vec<StepRecord> = read_csv(&reversed);
    let mut swapped = want.clone();
    swapped.bodies.reverse();
    assert_eq!(bits(&back[0]), bits(&swapped));
    // A column no history has, or one a record needs missing, is an error.
    for bad in [
        text.replacen("step,", "stop,", 1),
        text.replacen(",a_omega,", ",a_spin,", 1),
        text.replacen("energy_misfit", "b_omega", 1),
    ] {
        let r: Result<Vec<StepRecord>, _> = csv::Reader::from_reader(bad.as_bytes())
            .deserialize()
            .collect();
        assert!(r.is_err(), "{bad}");
    }
}

#[test]
fn a_history_of_the_old_cell_writer_is_written_back_byte_for_byte() {
    let mut lines = PIPE_HISTORY.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let names = StepRecord::bodies_of(&header).unwrap();
    assert_eq!(names, ["pipe", "left_wall", "right_wall", "floor"]);
    assert_eq!(StepRecord::header(&names), header);
    let records: Vec<StepRecord> = read_csv(PIPE_HISTORY);
    assert_eq!(records.len(), 4);
    assert_eq!(csv_text(&header, &records), PIPE_HISTORY);
    // Through the history.csv writer and reader of a run.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("history.csv");
    let mut h = History::create(&path, &names).unwrap();
    for r in &records {
        h.push(r).unwrap();
    }
    assert_eq!(std::fs::read_to_string(&path).unwrap(), PIPE_HISTORY);
    let file = HistoryFile::read(&path).unwrap();
    assert_eq!(
        (file.bodies, file.records),
        (names.clone(), records.clone())
    );
    // Resumed after 2 steps: the kept rows read back, the rest appended.
    drop(h);
    let (mut h, kept) = History::resume(&path, &names, 2).unwrap();
    assert_eq!(kept, records[..2]);
    for r in &records[2..] {
        h.push(r).unwrap();
    }
    assert_eq!(std::fs::read_to_string(&path).unwrap(), PIPE_HISTORY);
}

#[test]
fn a_history_without_the_solver_gap_column_reads_with_a_zero_gap() {
    // Histories written before `energy_solver_gap` existed.
    let mut lines: Vec<Vec<&str>> = PIPE_HISTORY
        .lines()
        .map(|l| l.split(',').collect())
        .collect();
    let at = lines[0]
        .iter()
        .position(|c| *c == "energy_solver_gap")
        .unwrap();
    for l in &mut lines {
        l.remove(at);
    }
    let old: String = lines.iter().map(|l| l.join(",") + "\n").collect();
    let records: Vec<StepRecord> = read_csv(&old);
    assert_eq!(records, read_csv::<StepRecord>(PIPE_HISTORY));
    assert!(records.iter().all(|r| r.energy.budget.solver_gap == 0.0));
}

#[test]
fn timings_and_adapt_rows_round_trip_in_the_csv_crates_float_text() {
    let timings = [
        TimingRecord {
            step: 1,
            t_mesh: 0.007240028000000001,
            t_assemble: 0.110880752,
            t_solve: 0.573485824,
            t_output: 3e-7,
        },
        TimingRecord {
            step: 2,
            t_mesh: 1.0,
            t_assemble: 0.0,
            t_solve: 1e21,
            t_output: 1.0 / 3.0,
        },
    ];
    let text = csv_text(&TimingRecord::header(), &timings);
    assert_eq!(
        text,
        "step,t_mesh,t_assemble,t_solve,t_output\n\
         1,0.007240028000000001,0.110880752,0.573485824,3e-7\n\
         2,1.0,0.0,1e21,0.3333333333333333\n"
    );
    assert_eq!(read_csv::<TimingRecord>(&text), timings);
    let adapt = [
        AdaptRecord {
            step: 1,
            cycle: 0,
            particles: 78,
            objective: -0.9476327843493729,
        },
        AdaptRecord {
            step: 6,
            cycle: 1,
            particles: 97,
            objective: -34.965283486404374,
        },
    ];
    let text = csv_text(&AdaptRecord::header(), &adapt);
    assert_eq!(
        text,
        "step,cycle,particles,objective\n\
         1,0,78,-0.9476327843493729\n\
         6,1,97,-34.965283486404374\n"
    );
    assert_eq!(read_csv::<AdaptRecord>(&text), adapt);
    // Read by name: the columns in another order give the same rows.
    let shuffled = "objective,particles,step,cycle\n-0.9476327843493729,78,1,0\n";
    assert_eq!(read_csv::<AdaptRecord>(shuffled), adapt[..1]);
}

#[test]
fn checkpoints_keep_series_and_adapt_entries_as_tuples() {
    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Kept {
        series: Vec<SeriesEntry>,
        #[serde(with = "adapt_tuples")]
        adapt: Vec<AdaptRecord>,
    }
    let kept = Kept {
        series: vec![SeriesEntry {
            time: 0.008,
            file: "rigid_00003.vtu".into(),
            part: 1,
        }],
        adapt: vec![AdaptRecord {
            step: 1,
            cycle: 2,
            particles: 96,
            objective: -0.9888379631030015,
        }],
    };
    let json = serde_json::to_string(&kept).unwrap();
    assert_eq!(
        json,
        r#"{"series":[[0.008,"rigid_00003.vtu",1]],"adapt":[[1,2,96,-0.9888379631030015]]}"#
    );
    assert_eq!(serde_json::from_str::<Kept>(&json).unwrap(), kept);
}
