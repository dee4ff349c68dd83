//! Rigid penetrators: a driven smooth footing (Prandtl at first contact,
//! a smooth curve, area conserved, the same bytes on 1 and 3 parts), a free
//! body dropped on clay (the discrete energy budget closes every step, it
//! comes to rest) and the alpha-shape never bridging a penetrator.

use crate::common::reference::reference;
use crate::common::*;
use pfem::record::StepRecord;
use pfem::scene::{Scene, Shape};
use std::path::{Path, PathBuf};

/// Runs `scene` with `--parts parts` into a fresh directory `name`.
fn run(scene: &str, name: &str, parts: usize) -> PathBuf {
    let out = fresh_dir("penetration", name);
    run_binary(Path::new(scene), &out, parts);
    out
}

/// Per-step values of a run, one list per accessor (`b`: the index of
/// rigid body `body` in the records).
fn columns(dir: &Path, body: &str, fields: &[fn(&StepRecord, usize) -> f64]) -> Vec<Vec<f64>> {
    let h = read_history(&dir.join("history.csv"));
    let b = h.body(body).unwrap_or_else(|| panic!("no body {body}"));
    fields
        .iter()
        .map(|f| h.records.iter().map(|r| f(r, b)).collect())
        .collect()
}

const FOOTING: &str = "tests/scenes/footing_penetration_small.toml";

/// Smooth footing, B = 1, c = 1, pushed 6 × 0.02·B: the first step's
/// resistance is Prandtl's (2 + π)·c·B within 2 %; after the first 0.05·B no
/// step changes it by more than 5 %; the mesh area changes by ≤ 1 %; the
/// quasi-static power balance closes to 1e-6; the chart is written.
#[test]
fn footing_penetration_starts_at_prandtl_and_stays_smooth() {
    let dir = run(FOOTING, "footing1", 1);
    let c = columns(
        &dir,
        "footing",
        &[
            |r, b| r.bodies[b].force[1],
            |r, b| r.bodies[b].displacement[1],
            |r, _| r.area,
            |r, _| r.energy.residual,
        ],
    );
    let (f, d, area, res) = (&c[0], &c[1], &c[2], &c[3]);
    let prandtl = &reference().prandtl;
    let first = f[0] / prandtl.n_c;
    eprintln!(
        "first contact F/(cB) = {} ({:+.3} %)",
        f[0],
        100.0 * (first - 1.0)
    );
    assert!(
        (first - 1.0).abs() <= 0.02,
        "first contact F/(cB) = {} against {} ({})",
        f[0],
        prandtl.n_c,
        prandtl.source
    );
    for k in 1..f.len() {
        if -d[k] >= 0.05 {
            let jump = (f[k] - f[k - 1]).abs() / f[k - 1];
            assert!(
                jump <= 0.05,
                "step {}: F {} → {} ({jump})",
                k + 1,
                f[k - 1],
                f[k]
            );
        }
    }
    let da = (area[area.len() - 1] - area[0]).abs() / area[0];
    assert!(da <= 0.01, "area change {da}");
    for (k, r) in res.iter().enumerate() {
        assert!(*r <= 1e-6, "step {}: power balance residual {r}", k + 1);
    }
    let s = read_summary(&dir);
    let p = s.penetration.as_ref().expect("penetration");
    assert_eq!(p.first_contact_factor, Some(f[0]));
    let png = std::fs::read(dir.join("force_displacement.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

/// The same penetration on 3 in-process parts writes the same history
/// and summary, byte for byte: contacts are found across parts.
#[test]
fn footing_penetration_is_the_same_on_one_and_three_parts() {
    let one = run(FOOTING, "footing_p1", 1);
    let three = run(FOOTING, "footing_p3", 3);
    assert_history_equal(&one, &three);
    assert_summary_equal(&one, &three);
}

const DROPPED: &str = "tests/scenes/dropped_small.toml";

/// A free cylinder dropped on clay: every step, (v − vₙ)ᵀMv (change of
/// kinetic energy plus backward Euler's ½(v − vₙ)ᵀM(v − vₙ)) equals
/// Δt·(work of gravity − plastic − contact dissipation) to 1e-6 relative,
/// recomputed here from the columns; the first step is free fall
/// (V = g·Δt); the body comes to rest embedded in the soil; 1 and 3 parts
/// give the same history.
#[test]
fn dropped_penetrator_energy_budget_closes_and_it_comes_to_rest() {
    dropped(DROPPED, "dropped", true);
}

/// The same for a body of revolution (tests/scenes/dropped_ball_axisymmetric.toml:
/// a steel ball on the axis, rough): the budget closes every step, the
/// first step is free fall, it comes to rest embedded and 1 and 3 parts
/// give the same history; besides, every step its radial and angular
/// velocities are exactly 0 (it moves along the axis only), and at rest
/// the soil carries its weight `M g` to 1e-6 (forces are totals over the
/// full circle).
#[test]
fn dropped_ball_of_revolution_moves_along_the_axis_and_comes_to_rest_on_its_weight() {
    const BALL: &str = "tests/scenes/dropped_ball_axisymmetric.toml";
    let dir = dropped(BALL, "dropped_ball", false);
    let c = columns(
        &dir,
        "penetrator",
        &[
            |r, b| r.bodies[b].velocity[0],
            |r, b| r.bodies[b].omega,
            |r, b| r.bodies[b].velocity[1],
            |r, b| r.bodies[b].force[1],
        ],
    );
    assert!(c[0].iter().chain(&c[1]).all(|&v| v == 0.0));
    let scene = Scene::load(Path::new(BALL)).unwrap();
    let body = &scene.rigid_bodies[0];
    let weight = body.mass.unwrap() * -scene.gravity[1];
    let last = c[2].len() - 1;
    assert!(c[2][last].abs() < 1e-6, "final V_y = {}", c[2][last]);
    let f = c[3][last];
    assert!(
        (f / weight - 1.0).abs() < 1e-6,
        "soil force {f} against M g = {weight}"
    );
}

/// [`dropped_penetrator_energy_budget_closes_and_it_comes_to_rest`] for
/// `scene`, the dissipations' signs exactly or not
/// (`exact_signs`); its one-part run directory.
fn dropped(scene: &str, name: &str, exact_signs: bool) -> PathBuf {
    let dir = run(scene, &format!("{name}1"), 1);
    let c = columns(
        &dir,
        "penetrator",
        &[
            |r, _| r.energy.budget.inertia,
            |r, _| r.energy.budget.work_gravity_soil,
            |r, _| r.energy.budget.work_gravity_bodies,
            |r, _| r.energy.budget.work_applied,
            |r, _| r.energy.budget.work_driven,
            |r, _| r.energy.budget.dissipation_plastic,
            |r, _| r.energy.budget.dissipation_contact,
            |r, _| r.energy.budget.kinetic_change,
            |r, _| r.energy.budget.numerical_dissipation,
            |r, b| r.bodies[b].velocity[1],
            |r, b| r.bodies[b].force[1],
            |r, _| r.dt,
            |r, _| r.energy.budget.solver_gap,
        ],
    );
    let steps = c[0].len();
    let scale: Vec<f64> = (0..steps)
        .map(|k| (0..7).chain([12]).map(|i| c[i][k].abs()).sum())
        .collect();
    let largest = scale.iter().cloned().fold(0.0, f64::max);
    let (mut worst, mut at_rest): (f64, usize) = (0.0, 0);
    for k in 0..steps {
        let lhs = c[0][k];
        let rhs = c[1][k] + c[2][k] + c[3][k] + c[4][k] - c[5][k] - c[6][k] + c[12][k];
        // Dissipation is never negative; the solver's gap lets energy in.
        // A term is read from the solved columns, which hold the cone rows
        // only to the solver's tolerance. Where the axisymmetric dual's
        // auxiliaries sit on their cones' boundary (soil at rest), that
        // reads as slightly negative. So in axisymmetry the signs are
        // asserted to the budget's own 1e-6 of the step's terms while the
        // body moves, and not once it rests (those terms are then noise
        // below the floor, as below). In plane strain the dissipations are
        // asserted exactly at every step. The solver's gap is not a sum of
        // its own terms but the objective less σ·Ēv, which is zᵀs only
        // where the program's rows hold exactly: they hold to the solver's
        // residuals, so the gap is asserted to the budget's 1e-6 of the
        // step's terms in both (the plane-strain run reads −5e-11 J
        // against a step's 2.2 J at step 77).
        let floor = 1e-6 * largest;
        if exact_signs || scale[k] >= floor {
            let slack = if exact_signs { 0.0 } else { 1e-6 * scale[k] };
            assert!(
                c[5][k] >= -slack && c[6][k] >= -slack && c[12][k] >= -1e-6 * scale[k],
                "step {}: {} {} {}",
                k + 1,
                c[5][k],
                c[6][k],
                c[12][k]
            );
        }
        // Relative to the step's own terms; once the body is at rest every
        // term is below 1e-6 of the run's largest step (solver-tolerance
        // noise), and the misfit is measured against that floor instead.
        if scale[k] < floor {
            at_rest += 1;
        }
        let r = (lhs - rhs).abs() / scale[k].max(floor);
        worst = worst.max(r);
        assert!(r <= 1e-6, "step {}: {lhs} vs {rhs} (residual {r})", k + 1);
        // the algebraic split of the inertia term
        let split = c[7][k] + c[8][k];
        assert!(
            (split - lhs).abs() <= 1e-9 * lhs.abs().max(1.0),
            "step {}",
            k + 1
        );
    }
    eprintln!("worst energy residual {worst:e} over {steps} steps ({at_rest} at rest)");
    let g = -Scene::load(Path::new(scene)).unwrap().gravity[1];
    assert!(
        (c[9][0] + g * c[11][0]).abs() < 1e-9,
        "first step V_y = {}",
        c[9][0]
    );
    let vmax = c[9].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let vend = c[9][steps - 1].abs();
    assert!(vend < 0.05 * vmax, "final speed {vend} of {vmax}");
    assert!(c[10].iter().any(|f| *f > 0.0), "never touched the soil");
    let s = read_summary(&dir);
    let e = s
        .penetration
        .expect("penetration")
        .embedment_below_initial_surface;
    assert!(e > 0.0, "embedment {e}");
    let three = run(scene, &format!("{name}3"), 3);
    assert_history_equal(&dir, &three);
    dir
}

/// A hexagonal cloud with a circular hole (soil closed round a pipe):
/// with the rigid body excluded as in the driver, no surviving triangle
/// has an edge passing through the pipe — for a pipe much larger than the
/// spacing (the alpha filter alone removes bridges) and for one smaller
/// than α·h (the exclusion must).
#[test]
fn alpha_shape_never_bridges_a_penetrator() {
    let h = 0.1;
    for radius in [5.0 * h, 0.8 * h, 0.6 * h] {
        let pipe = Shape::Circle {
            center: [0.0, 0.0],
            radius,
        };
        let mut pos = Vec::new();
        let rows = (2.0 / (h * 0.866)) as i64;
        for j in -rows..=rows {
            for i in -20i64..=20 {
                let x = (i as f64 + 0.5 * (j.rem_euclid(2)) as f64) * h + 1e-7 * (i * 7 + j) as f64;
                let y = j as f64 * h * 0.866_025_403_784_438_6;
                if !pipe.contains([x, y]) {
                    pos.push([x, y]);
                }
            }
        }
        let ids: Vec<u64> = (0..pos.len() as u64).collect();
        let hs = vec![h; pos.len()];
        let depth = |c: [f64; 2]| -pipe.project(c).distance;
        let tris = pfem::remesh::mesh(&ids, &pos, &hs, 1, 1.3, &depth);
        assert!(tris.len() > 100);
        let mut bridged = 0;
        for t in &tris {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                let (p, q) = (pos[a as usize], pos[b as usize]);
                // distance from the centre to the segment pq
                let d = [q[0] - p[0], q[1] - p[1]];
                let s =
                    (-(p[0] * d[0] + p[1] * d[1]) / (d[0] * d[0] + d[1] * d[1])).clamp(0.0, 1.0);
                let m = [p[0] + s * d[0], p[1] + s * d[1]];
                if m[0].hypot(m[1]) < 0.5 * radius {
                    bridged += 1;
                }
            }
        }
        assert_eq!(
            bridged, 0,
            "radius {radius}: {bridged} edges cross the pipe"
        );
    }
}

/// A footing driven by a velocity table `v(t) = −1 − 100·t` to `t = 0.02`,
/// then `−3`: each step of 0.01 moves it by the exact integral of the
/// piecewise-linear table (the mid-step value of a linear segment), so the
/// displacement at the start of steps 1–4 is 0, −0.015, −0.04, −0.07.
#[test]
fn velocity_table_drives_a_body_by_its_integral() {
    let dir = run("tests/scenes/table_footing.toml", "table", 1);
    let c = columns(
        &dir,
        "footing",
        &[
            |r, b| r.bodies[b].displacement[1],
            |r, b| r.bodies[b].velocity[1],
        ],
    );
    let expect_d = [0.0, -0.015, -0.04, -0.07];
    let expect_v = [-1.5, -2.5, -3.0, -3.0];
    for k in 0..4 {
        assert!(
            (c[0][k] - expect_d[k]).abs() < 1e-12,
            "step {}: dy {}",
            k + 1,
            c[0][k]
        );
        assert!(
            (c[1][k] - expect_v[k]).abs() < 1e-12,
            "step {}: vy {}",
            k + 1,
            c[1][k]
        );
    }
}

/// A footing whose velocity table brings it to rest still has a bearing
/// capacity: F/(c·B) is read along the first step's motion, whose force it
/// is (it was read along the last velocity, zero, and written as null).
/// The quasi-static limit load does not depend on the speed, so it is the
/// factor of the table that keeps moving, to the solver's tolerance.
#[test]
fn a_footing_brought_to_rest_by_its_table_keeps_its_bearing_capacity() {
    let text = std::fs::read_to_string("tests/scenes/table_footing.toml").unwrap();
    let moving = "velocity_table = [[0.0, 0.0, -1.0], [0.02, 0.0, -3.0]]";
    assert_eq!(text.matches(moving).count(), 1);
    let dir = fresh_dir("penetration", "table_stops");
    std::fs::create_dir_all(&dir).unwrap();
    let stopping = dir.join("table_stops.toml");
    std::fs::write(
        &stopping,
        text.replace(
            moving,
            "velocity_table = [[0.0, 0.0, -1.0], [0.02, 0.0, 0.0]]",
        ),
    )
    .unwrap();
    let factor = |scene: &Path, name: &str| {
        let out = fresh_dir("penetration", name);
        run_binary(scene, &out, 1);
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        s["bearing_capacity_factor"]
            .as_f64()
            .unwrap_or_else(|| panic!("{name}: no bearing_capacity_factor in {s}"))
    };
    let (go, stop) = (
        factor(Path::new("tests/scenes/table_footing.toml"), "table_goes"),
        factor(&stopping, "table_stopped"),
    );
    assert!((stop - go).abs() < 1e-5 * go, "{stop} against {go}");
}

/// A free square out of contact under gravity, an applied force and
/// moment (tests/scenes/free_spin.toml): V = V₀ + Δt·(g + F/M) and
/// ω = ω₀ + Δt·M_a/I each step, with I the uniform square's M·(w² + h²)/12;
/// the centroid moves by Δt·V and the angle by Δt·ω (backward Euler).
#[test]
fn free_body_out_of_contact_follows_newton() {
    const SCENE: &str = "tests/scenes/free_spin.toml";
    let scene = Scene::load(Path::new(SCENE)).unwrap();
    let body = &scene.rigid_bodies[0];
    let Shape::Rectangle { min, max } = body.shape else {
        panic!("{SCENE}: the free body is not a rectangle")
    };
    assert_eq!(body.inertia, None, "{SCENE}: I must come from the shape");
    let (m, dt, g) = (body.mass.unwrap(), scene.time.dt, scene.gravity);
    let inertia = m * ((max[0] - min[0]).powi(2) + (max[1] - min[1]).powi(2)) / 12.0;
    let dir = run(SCENE, "spin", 1);
    let h = read_history(&dir.join("history.csv"));
    let b = h.body(&body.name).unwrap();
    assert_eq!(h.records.len(), scene.time.steps);
    let (mut v, mut w) = (body.velocity, body.angular_velocity);
    let (mut x, mut a) = ([0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1])], 0.0);
    for r in &h.records {
        let got = &r.bodies[b];
        // positions are at the start of the step
        assert!(
            (got.angle - a).abs() < 1e-12
                && (got.centroid[0] - x[0]).abs() < 1e-12
                && (got.centroid[1] - x[1]).abs() < 1e-12,
            "step {}: centroid {:?}, angle {} against {x:?}, {a}",
            r.step,
            got.centroid,
            got.angle
        );
        v = [
            v[0] + dt * (g[0] + body.force[0] / m),
            v[1] + dt * (g[1] + body.force[1] / m),
        ];
        w += dt * body.moment / inertia;
        for k in 0..2 {
            assert!(
                (got.velocity[k] - v[k]).abs() < 1e-9,
                "step {}: V {:?} against {v:?}",
                r.step,
                got.velocity
            );
        }
        assert!(
            (got.omega - w).abs() < 1e-9,
            "step {}: ω {} against {w}",
            r.step,
            got.omega
        );
        a += dt * w;
        x = [x[0] + dt * v[0], x[1] + dt * v[1]];
    }
}

/// A footing pushed 0.32·B from a uniform cloud with `[adapt]` every second
/// step (tests/scenes/footing_penetration_adaptive_small.toml, 16 steps
/// instead of its 12: the zones the mechanism left are quiet at two
/// adapted steps running, and each step's first cycle judges them, from
/// step 13 here): some cycle removes particles, the area changes by
/// at most 0.5 %, and the run — its refined and coarsened clouds, adapt.csv
/// and history.csv — is the same bytes on 2 parts as on 1.
#[test]
fn adaptive_penetration_coarsens_behind_the_mechanism_and_keeps_its_area() {
    let mut s = Scene::load(Path::new(
        "tests/scenes/footing_penetration_adaptive_small.toml",
    ))
    .unwrap();
    s.time.steps = 16;
    let run = |name: &str, parts: usize| {
        let out = fresh_dir("penetration", name);
        run_in_process(&s, &out, parts);
        out
    };
    let (one, two) = (run("adaptive1", 1), run("adaptive2", 2));
    for file in ["adapt.csv", "history.csv", "summary.json"] {
        assert_eq!(
            std::fs::read(one.join(file)).unwrap(),
            std::fs::read(two.join(file)).unwrap(),
            "{file} differs between 2 parts and 1"
        );
    }
    let particles: Vec<usize> = read_adapt(&one).iter().map(|r| r.0).collect();
    assert!(
        particles.windows(2).any(|w| w[1] < w[0]),
        "no cycle removed particles: {particles:?}"
    );
    let h = read_history(&one.join("history.csv"));
    let (first, last) = (h.records[0].area, h.records.last().unwrap().area);
    assert!(
        (last - first).abs() <= 5e-3 * first,
        "area {first} → {last}"
    );
}

/// `adapt.marking = "share"` (docs/design.md §11, item 7): the first
/// adapted step is the same as with the default level, and every later
/// one marks by share, so the footing pushed 0.24·B refines as it goes
/// where the level refines almost nothing. Its first later adapted step
/// inserts more particles than the level's, and the run ends on more
/// than twice the particles.
#[test]
fn share_marking_keeps_refining_where_a_learned_level_stops() {
    use pfem::scene::MarkingRule;
    let path = "tests/scenes/footing_penetration_adaptive_small.toml";
    let rows = |marking: MarkingRule, name: &str| {
        let mut s = Scene::load(Path::new(path)).unwrap();
        s.adapt.as_mut().expect("[adapt]").marking = marking;
        let out = fresh_dir("penetration", name);
        run_in_process(&s, &out, 1);
        pfem::driver::read_adapt_csv(&out.join("adapt.csv")).unwrap()
    };
    let level = rows(MarkingRule::Level, "marking_level");
    let share = rows(MarkingRule::Share, "marking_share");
    let first = |r: &[pfem::record::AdaptRecord]| -> Vec<(usize, usize, u64)> {
        r.iter()
            .filter(|r| r.step == 1)
            .map(|r| (r.cycle, r.particles, r.objective.to_bits()))
            .collect()
    };
    assert_eq!(
        first(&level),
        first(&share),
        "the first adapted step differs"
    );
    let later = level
        .iter()
        .map(|r| r.step)
        .find(|&s| s > 1)
        .expect("a later adapted step");
    let added = |r: &[pfem::record::AdaptRecord]| {
        let at: Vec<usize> = r
            .iter()
            .filter(|r| r.step == later)
            .map(|r| r.particles)
            .collect();
        at.get(1).copied().unwrap_or(at[0]) as i64 - at[0] as i64
    };
    let (by_level, by_share) = (added(&level), added(&share));
    assert!(
        by_share > by_level,
        "step {later}: share added {by_share} particles, the level {by_level}"
    );
    let end = |r: &[pfem::record::AdaptRecord]| r.last().unwrap().particles;
    assert!(
        end(&share) > 2 * end(&level),
        "share ends on {}, the level on {}",
        end(&share),
        end(&level)
    );
}
