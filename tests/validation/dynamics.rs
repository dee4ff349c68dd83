//! Dynamic mode against rigid-body mechanics with contact
//! (docs/references.md, "Rigid-body mechanics with contact"):
//!
//! - free fall of an unsupported Tresca block, `y(t) = y₀ − ½gt²`
//!   (tests/scenes/dyn_free_fall.toml);
//! - a block sliding on a Coulomb floor decelerates at `μg` and stops after
//!   `v₀²/(2μg)`, and a run to rest ends when it stops
//!   (tests/scenes/dyn_sliding_block.toml).
//!
//! The laws are evaluated from each scene's own g, μ, v₀ and Δt. Time
//! integration is backward Euler (`x⁺ = x + Δt·v⁺`), so after `N` steps of
//! free fall a body has fallen exactly `g·Δt²·N(N+1)/2 = ½gt²(1 + 1/N)`.

use crate::common::{fresh_dir, read_history, run_in_process};
use pfem::record::StepRecord;
use pfem::report::Summary;
use pfem::scene::Scene;
use pfem::state::State;
use std::path::{Path, PathBuf};

/// Runs `scene` on one part into a fresh directory `name`.
fn run_scene(scene: &Scene, name: &str) -> (Summary, PathBuf) {
    let out = fresh_dir("dynamics", name);
    (run_in_process(scene, &out, 1), out)
}

/// The step records of a run's history.csv.
fn history(out: &Path) -> Vec<StepRecord> {
    read_history(&out.join("history.csv")).records
}

/// The magnitude of the scene's (vertical) gravity.
fn g(scene: &Scene) -> f64 {
    assert_eq!(
        scene.gravity[0], 0.0,
        "{}: gravity is not vertical",
        scene.name
    );
    -scene.gravity[1]
}

/// The Coulomb friction of the sliding block's floor and the block's launch speed.
fn friction_and_speed(scene: &Scene) -> (f64, f64) {
    let mu = match scene.rigid_bodies[0].interface {
        pfem::scene::Interface::Friction(mu) => mu,
        other => panic!("floor interface {other:?}"),
    };
    (mu, scene.bodies[0].velocity[0])
}

/// Centroid and bounding box of the particles of body 0 in the initial state.
fn initial_body(scene: &Scene) -> ([f64; 2], [f64; 2], [f64; 2]) {
    let st = State::new(scene);
    let p = &st.particles;
    let ids: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] == 0).collect();
    let n = ids.len() as f64;
    let mut c = [0.0; 2];
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for &i in &ids {
        for k in 0..2 {
            c[k] += p.pos[i][k] / n;
            lo[k] = lo[k].min(p.pos[i][k]);
            hi[k] = hi[k].max(p.pos[i][k]);
        }
    }
    (c, lo, hi)
}

/// Free fall of an unsupported rigid-plastic block, `y(t) = y₀ − ½gt²`
/// (docs/references.md, "Rigid-body mechanics with contact").
///
/// Tolerances: after N = 2000 steps of Δt = 0.25 ms (t = 0.5 s) the fall of
/// the block's centroid, bottom and top is within 0.1 % of ½gt² (the scheme
/// gives ½gt²(1 + 1/N), +0.05 %); it equals the backward-Euler sum
/// `g·Δt²·N(N+1)/2` to 1e-9 relative; width and height are unchanged to 1e-9
/// relative and the mesh area to 1e-12 relative.
#[test]
fn free_fall_half_g_t_squared() {
    let scene = Scene::load(Path::new("tests/scenes/dyn_free_fall.toml")).unwrap();
    let (dt, n) = (scene.time.dt, scene.time.steps as f64);
    let t = dt * n;
    let (c0, lo0, hi0) = initial_body(&scene);
    let (s, _) = run_scene(&scene, "free-fall");
    assert_eq!(s.retries, 0);
    let b = &s.bodies[0];
    let (c, lo, hi) = (b.centroid, b.min, b.max);

    let g = g(&scene);
    let exact = 0.5 * g * t * t;
    let discrete = g * dt * dt * n * (n + 1.0) / 2.0;
    for (what, fall) in [
        ("centroid", c0[1] - c[1]),
        ("bottom", lo0[1] - lo[1]),
        ("top", hi0[1] - hi[1]),
    ] {
        let e = (fall - exact) / exact;
        let ed = (fall - discrete) / discrete;
        println!(
            "free fall of the {what}: {fall:.12} m; ½gt² = {exact:.12} (error {:+.4} %), \
             gΔt²N(N+1)/2 = {discrete:.12} (rel. diff {ed:+.2e})",
            100.0 * e
        );
        assert!(e.abs() < 1e-3, "{what}: error {e:e} against ½gt²");
        assert!(ed.abs() < 1e-9, "{what}: {ed:e} off the discrete formula");
    }
    assert!(
        (c[0] - c0[0]).abs() < 1e-9,
        "the block drifts sideways by {}",
        c[0] - c0[0]
    );

    let (w0, h0) = (hi0[0] - lo0[0], hi0[1] - lo0[1]);
    let (w, h) = (hi[0] - lo[0], hi[1] - lo[1]);
    println!(
        "width {w} (initial {w0}), height {h} (initial {h0}); rel. changes {:.1e}, {:.1e}",
        (w - w0) / w0,
        (h - h0) / h0
    );
    assert!(((w - w0) / w0).abs() < 1e-9, "width {w0} → {w}");
    assert!(((h - h0) / h0).abs() < 1e-9, "height {h0} → {h}");
    let (a0, a1) = (s.area_initial.unwrap(), s.area_final);
    println!("area {a0} → {a1}");
    assert!(((a1 - a0) / a0).abs() < 1e-12, "area {a0} → {a1}");
}

/// One sliding-block run: the scene at Δt, run to time `t_end`.
struct Slide {
    /// Centroid x travelled.
    distance: f64,
    /// Height of the block's bottom above its initial height.
    rise: f64,
    /// Per step: end-of-step time and speed `√(2·KE/(ρ·A))`.
    speed: Vec<(f64, f64)>,
}

fn slide(base: &Scene, dt: f64, t_end: f64, tag: &str) -> Slide {
    let mut scene = base.clone();
    scene.time.dt = dt;
    scene.time.steps = (t_end / dt).round() as usize;
    let (c0, lo0, _) = initial_body(&scene);
    let (s, out) = run_scene(&scene, tag);
    assert_eq!(s.retries, 0, "step retries at Δt = {dt}");
    let b = &s.bodies[0];
    let rho = scene.materials[0].density;
    let speed = history(&out)
        .iter()
        .map(|r| {
            (
                r.time + r.dt,
                (2.0 * r.kinetic_energy / (rho * r.area)).max(0.0).sqrt(),
            )
        })
        .collect();
    let _ = std::fs::remove_dir_all(&out);
    Slide {
        distance: b.centroid[0] - c0[0],
        rise: b.min[1] - lo0[1],
        speed,
    }
}

/// Least-squares slope of `v(t)`.
fn slope(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len() as f64;
    let mt = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let mv = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let num: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - mv)).sum();
    let den: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
    num / den
}

/// A block sliding on a horizontal floor with Coulomb friction μ decelerates
/// at μg and stops after v₀²/(2μg) (docs/references.md, "Rigid-body mechanics
/// with contact"); μ = 0.3, v₀ = 1.5 m/s: 2.943 m/s², 0.3823 m.
///
/// Tolerances: at the finest Δt (1.25 ms) deceleration and stopping distance
/// within 2 % (measured: 0.0003 % and −0.25 %); both errors shrink at every
/// halving of Δt (10, 5, 2.5, 1.25 ms). The deceleration is the slope of the
/// speed `√(2·KE/(ρA))` from history.csv while the block slides in steady
/// contact (t > 0.2 s, 0.1 v₀ < v < 0.6 v₀).
///
/// Associated friction lifts a sliding contact at rate μ|v_t|: in steady
/// sliding the block rides at a gap of μ|v_t|Δt (checked to 1 % at t = 0.3 s),
/// so the rise per unit slid is ∝ Δt. At launch (gap 0) the first step throws
/// the block up at μv₀ — a hop of about (μv₀)²/(2g) ≈ 10 mm whatever Δt —
/// which is printed, not asserted.
#[test]
fn sliding_block_decelerates_at_mu_g_and_stops_after_v0_squared_over_2_mu_g() {
    let base = Scene::load(Path::new("tests/scenes/dyn_sliding_block.toml")).unwrap();
    let (mu, v0) = friction_and_speed(&base);
    let g = g(&base);
    let a = mu * g;
    let d = v0 * v0 / (2.0 * a);
    let t_stop = v0 / a;
    let mut errs = Vec::new();
    for (k, dt) in [0.01, 0.005, 0.0025, 0.00125].into_iter().enumerate() {
        let full = slide(&base, dt, 0.6, &format!("slide-{k}"));
        let window: Vec<(f64, f64)> = full
            .speed
            .iter()
            .cloned()
            .filter(|&(t, v)| t > 0.2 && v > 0.1 * v0 && v < 0.6 * v0)
            .collect();
        assert!(window.len() >= 10, "too few sliding steps at Δt = {dt}");
        let decel = -slope(&window);
        let stopped = full
            .speed
            .iter()
            .find(|p| p.1 < 1e-6)
            .map(|p| p.0)
            .expect("the block stops");
        let (ed, ea) = ((full.distance - d) / d, (decel - a) / a);

        // Mid-slide: the gap the block rides at.
        let mid = slide(&base, dt, 0.3, &format!("slide-mid-{k}"));
        let v_mid = mid.speed.last().unwrap().1;
        let gap = mu * v_mid * dt;
        // Launch: the hop at t ≈ μv₀/g.
        let hop = slide(&base, dt, mu * v0 / g, &format!("slide-hop-{k}"));
        println!(
            "Δt = {dt}: distance {:.5} m (exact {d:.5}, error {:+.3} %), deceleration {decel:.5} \
             (exact {a:.5}, error {:+.4} %), stopped by {stopped:.4} s (exact {t_stop:.4}); \
             at t = 0.3 s slid {:.4} m, bottom {:.3e} m up (μvΔt = {gap:.3e}), rise per unit \
             slid {:.2e}; hop at t = μv₀/g: {:.2e} m",
            full.distance,
            100.0 * ed,
            100.0 * ea,
            mid.distance,
            mid.rise,
            mid.rise / mid.distance,
            hop.rise
        );
        assert!(
            ((mid.rise - gap) / gap).abs() < 0.01,
            "gap {} against μvΔt = {gap}",
            mid.rise
        );
        errs.push((ed.abs(), ea.abs()));
    }
    let last = errs.last().unwrap();
    assert!(
        last.0 < 0.02,
        "stopping distance error {:.3} %",
        100.0 * last.0
    );
    assert!(last.1 < 0.02, "deceleration error {:.3} %", 100.0 * last.1);
    for w in errs.windows(2) {
        assert!(w[1].0 < w[0].0, "distance error does not shrink: {errs:?}");
        assert!(
            w[1].1 < w[0].1,
            "deceleration error does not shrink: {errs:?}"
        );
    }
}

/// Run to rest (`time.stop_at_rest`): the sliding block's kinetic energy
/// first falls below 10⁻⁴ of its peak (the launch) within a step of the
/// exact stop at v₀/(μg) = 0.5097 s, and the run ends `time.rest_window`
/// steps later — one quiet step is not rest — well before the 140 steps
/// (0.7 s) the scene allows. The block is then at rest,
/// so it lies where the run of all 140 steps leaves it: x to 1e-9 m; in y it
/// may still settle by the last sliding gap μ|v_t|Δt, where the last
/// sliding step's speed is at most its loss μgΔt: below μ²gΔt² = 2.2e-5 m
/// (measured 6e-7 m).
#[test]
fn run_to_rest_ends_the_sliding_block_within_a_step_of_v0_over_mu_g() {
    let mut base = Scene::load(Path::new("tests/scenes/dyn_sliding_block.toml")).unwrap();
    let (mu, v0) = friction_and_speed(&base);
    let g = g(&base);
    let t_stop = v0 / (mu * g);
    let dt = base.time.dt;
    let (full, _) = run_scene(&base, "rest-full");
    assert!(!full.stopped_at_rest);
    base.time.stop_at_rest = Some(1e-4);
    let (rest, out) = run_scene(&base, "rest-stop");
    let _ = std::fs::remove_dir_all(&out);
    let steps = rest.steps;
    // summary "time" is the time at the end of the last step.
    let t_end = rest.time;
    println!("stopped at rest after {steps} steps, t = {t_end:.4} s (v0/(μg) = {t_stop:.4} s)");
    assert!(rest.stopped_at_rest);
    assert!(steps < base.time.steps);
    let window = base.time.rest_window as f64;
    let t_quiet = t_end - (window - 1.0) * dt;
    assert!(
        t_quiet > t_stop && t_quiet < t_stop + 2.0 * dt,
        "run ended at {t_end} s, {window} quiet steps after {t_quiet} s; \
         the block stops at {t_stop} s (Δt = {dt})"
    );
    let (c_full, c_rest) = (full.bodies[0].centroid, rest.bodies[0].centroid);
    let settle = mu * mu * g * dt * dt;
    assert!(
        (c_full[0] - c_rest[0]).abs() < 1e-9 && (c_full[1] - c_rest[1]).abs() < settle,
        "centroid {c_rest:?} against {c_full:?} after all steps"
    );
}
