//! The fuzzer's class changes and output-directory rules on known scenes.

use super::classes::{friction, scale_by, split_layer};
use super::dirs::{judge, prepare, snapshot, DirState};
use super::mutate::Rng;
use std::path::Path;
use toml::Value;

/// A base scene of tests/scenes/ as a TOML tree.
fn scene(name: &str) -> Value {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../tests/scenes/{name}.toml"));
    Value::Table(std::fs::read_to_string(path).unwrap().parse().unwrap())
}

fn num(v: &Value, path: &[&str]) -> f64 {
    let mut cur = v;
    for p in path {
        cur = match p.parse::<usize>() {
            Ok(i) => &cur[i],
            Err(_) => &cur[*p],
        };
    }
    cur.as_float()
        .or(cur.as_integer().map(|i| i as f64))
        .unwrap()
}

#[test]
fn a_length_scale_multiplies_every_length_and_velocity_and_nothing_else() {
    let base = scene("dropped_small");
    for similar in [false, true] {
        let mut s = base.clone();
        scale_by(&mut s, -12, similar);
        let f = 1e-12;
        for path in [
            &["gravity", "1"][..],
            &["bodies", "0", "spacing"],
            &["bodies", "0", "shape", "rectangle", "min", "0"],
            &["bodies", "0", "shape", "rectangle", "max", "1"],
            &["rigid_bodies", "0", "shape", "circle", "center", "1"],
            &["rigid_bodies", "0", "shape", "circle", "radius"],
            &["rigid_bodies", "3", "shape", "rectangle", "max", "0"],
        ] {
            let (a, b) = (num(&base, path), num(&s, path));
            assert!(
                (b - a * f).abs() <= 1e-15 * (a * f).abs(),
                "{path:?}: {a} → {b}"
            );
        }
        for path in [&["time", "dt"][..], &["materials", "0", "density"]] {
            assert_eq!(num(&s, path), num(&base, path), "{path:?}");
        }
        let (c, m) = (
            ["materials", "0", "cohesion"],
            ["rigid_bodies", "0", "mass"],
        );
        let (cf, mf) = if similar { (1e-24, 1e-24) } else { (1.0, 1.0) };
        for (path, f) in [(&c, cf), (&m, mf)] {
            let (a, b) = (num(&base, path), num(&s, path));
            assert!(
                (b - a * f).abs() <= 1e-15 * (a * f).abs(),
                "{path:?}: {a} → {b}"
            );
        }
    }
}

#[test]
fn a_split_body_becomes_two_layers_that_share_an_edge_and_cover_it() {
    let base = scene("footing_tiny");
    let rect = |b: &Value| {
        [
            num(b, &["shape", "rectangle", "min", "0"]),
            num(b, &["shape", "rectangle", "min", "1"]),
            num(b, &["shape", "rectangle", "max", "0"]),
            num(b, &["shape", "rectangle", "max", "1"]),
        ]
    };
    let whole = rect(&base["bodies"][0]);
    for seed in 0..40 {
        let mut s = base.clone();
        split_layer(&mut s, &mut Rng(seed));
        let bodies = s["bodies"].as_array().unwrap();
        assert_eq!(bodies.len(), 2);
        let (a, b) = (rect(&bodies[0]), rect(&bodies[1]));
        let (lo, hi) = if a[1] < b[1] { (a, b) } else { (b, a) };
        assert_eq!(lo[3], hi[1], "seed {seed}: the layers share the edge");
        assert_eq!([lo[0], lo[1], lo[2], hi[3]], whole, "seed {seed}");
        assert!(lo[1] < lo[3] && hi[1] < hi[3], "seed {seed}: {lo:?} {hi:?}");
        assert_ne!(bodies[0]["name"], bodies[1]["name"]);
        let material = bodies[1]["material"].as_str().unwrap();
        let materials = s["materials"].as_array().unwrap();
        assert!(materials
            .iter()
            .any(|m| m["name"].as_str() == Some(material)));
    }
}

#[test]
fn friction_goes_on_the_moving_bodies_and_sometimes_on_every_body() {
    let base = scene("footing_tiny");
    let mut walls = 0;
    for seed in 0..30 {
        let mut s = base.clone();
        friction(&mut s, &mut Rng(seed));
        let r = s["rigid_bodies"].as_array().unwrap();
        let mu = r[0]["interface"]["friction"].as_float().unwrap();
        assert!((0.0..=1e15).contains(&mu), "seed {seed}: μ = {mu}");
        if r[1]["interface"].get("friction").is_some() {
            walls += 1;
        } else {
            assert_eq!(r[1]["interface"].as_str(), Some("rough"));
        }
    }
    assert!(walls > 0 && walls < 30, "{walls} of 30");
}

#[test]
fn a_refusal_that_touches_a_users_file_and_a_run_over_them_are_caught() {
    let root = std::env::temp_dir().join(format!("pfem_fuzz_rules_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let out = root.join("out");
    prepare(DirState::UserFiles, &out, None).unwrap();
    let before = snapshot(&out);
    assert_eq!(
        judge(DirState::UserFiles, false, Some(2), &before, &out),
        None
    );
    // Exit 0 without --overwrite into a user's files breaks the rule.
    assert!(judge(DirState::UserFiles, false, Some(0), &before, &out).is_some());
    // With --overwrite, a run that kept the user's files is fine; one that
    // changed notes.txt is not, and neither is a refusal that did.
    assert_eq!(
        judge(DirState::UserFiles, true, Some(0), &before, &out),
        None
    );
    std::fs::write(out.join("notes.txt"), "changed").unwrap();
    assert!(judge(DirState::UserFiles, true, Some(0), &before, &out).is_some());
    assert!(judge(DirState::UserFiles, false, Some(2), &before, &out).is_some());
    // An absent directory that a refusal created.
    let absent = root.join("absent");
    let none = snapshot(&absent);
    assert_eq!(
        judge(DirState::Absent, false, Some(2), &none, &absent),
        None
    );
    std::fs::create_dir_all(&absent).unwrap();
    assert!(judge(DirState::Absent, false, Some(2), &none, &absent).is_some());
    std::fs::remove_dir_all(&root).unwrap();
}
