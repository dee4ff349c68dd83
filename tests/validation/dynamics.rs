//! Validation of the dynamic mode against rigid-body mechanics with contact
//! and conservation (docs/references.md):
//!
//! - free fall of an unsupported Tresca block, `y(t) = y₀ − ½gt²`
//!   (tests/scenes/dyn_free_fall.toml);
//! - a block sliding on a Coulomb floor decelerates at `μg` and stops after
//!   `v₀²/(2μg)` (tests/scenes/dyn_sliding_block.toml);
//! - a collapsing Tresca block keeps its area (tests/scenes/dyn_tresca_collapse.toml);
//! - a granular column with a dilatant onset fails on Rankine's plane
//!   45° + φ/2 (configs/column_collapse_dilatant.toml), and its ψ = 0
//!   pressure iteration converges without tension;
//! - a cohesionless heap stands below the repose angle and slides above it
//!   (configs/heap_repose.toml), and the column at rest lies within the
//!   static bounds that follow (configs/column_collapse.toml).
//!
//! Time integration is backward Euler (`x⁺ = x + Δt·v⁺`), so after `N`
//! steps of free fall a body has fallen exactly `g·Δt²·N(N+1)/2 = ½gt²(1 + 1/N)`.

use pfem::config::Scene;
use pfem::driver::{run, RunOptions};
use pfem::output::HistoryFile;
use pfem::record::StepRecord;
use pfem::report::Summary;
use pfem::state::State;
use std::path::{Path, PathBuf};

const G: f64 = 9.81;

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("pfem-dyn-{}-{}", name, std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs a scene into a fresh temp dir; returns the summary and the output dir.
fn run_scene(scene: &Scene, name: &str) -> (Summary, PathBuf) {
    let out = out_dir(name);
    let opts = RunOptions {
        out: out.clone(),
        parts: 1,
        progress: false,
        resume: false,
    };
    let s = run(scene, Path::new(name), &opts, &pfem::parallel::Serial)
        .expect("dynamic run succeeds")
        .expect("one process reports");
    (s, out)
}

/// The step records of a run's history.csv.
fn history(out: &Path) -> Vec<StepRecord> {
    HistoryFile::read(&out.join("history.csv"))
        .expect("history.csv")
        .records
}

/// One field of every step record.
fn column(rows: &[StepRecord], f: impl Fn(&StepRecord) -> f64) -> Vec<f64> {
    rows.iter().map(f).collect()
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

    let exact = 0.5 * G * t * t;
    let discrete = G * dt * dt * n * (n + 1.0) / 2.0;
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
    assert!(c[0] - c0[0] < 1e-9, "the block drifts sideways");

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
    let rows = history(&out);
    let time = column(&rows, |r| r.time);
    let steps = column(&rows, |r| r.dt);
    let area = column(&rows, |r| r.area);
    let ke = column(&rows, |r| r.kinetic_energy);
    let speed = (0..rows.len())
        .map(|i| {
            (
                time[i] + steps[i],
                (2.0 * ke[i] / (rho * area[i])).max(0.0).sqrt(),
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
    let mu = match base.rigid_bodies[0].interface {
        pfem::config::Interface::Friction(mu) => mu,
        other => panic!("floor interface {other:?}"),
    };
    let v0 = base.bodies[0].velocity[0];
    let a = mu * G;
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
        let hop = slide(&base, dt, mu * v0 / G, &format!("slide-hop-{k}"));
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

/// Run to rest (`time.stop_at_rest`): the sliding block's run ends at the
/// first step whose kinetic energy is below 10⁻⁴ of its peak (the launch),
/// that is within a step of the exact stop at v₀/(μg) = 0.5097 s, well
/// before the 140 steps (0.7 s) the scene allows. The block is then at rest,
/// so it lies where the run of all 140 steps leaves it: x to 1e-9 m; in y it
/// may still settle by the last sliding gap μ|v_t|Δt, where the last
/// sliding step's speed is at most its loss μgΔt: below μ²gΔt² = 2.2e-5 m
/// (measured 6e-7 m).
#[test]
fn run_to_rest_ends_the_sliding_block_within_a_step_of_v0_over_mu_g() {
    let mut base = Scene::load(Path::new("tests/scenes/dyn_sliding_block.toml")).unwrap();
    let mu = match base.rigid_bodies[0].interface {
        pfem::config::Interface::Friction(mu) => mu,
        other => panic!("floor interface {other:?}"),
    };
    let t_stop = base.bodies[0].velocity[0] / (mu * G);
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
    assert!(
        t_end > t_stop && t_end < t_stop + 2.0 * dt,
        "run ended at {t_end} s, the block stops at {t_stop} s (Δt = {dt})"
    );
    let (c_full, c_rest) = (full.bodies[0].centroid, rest.bodies[0].centroid);
    let settle = mu * mu * G * dt * dt;
    assert!(
        (c_full[0] - c_rest[0]).abs() < 1e-9 && (c_full[1] - c_rest[1]).abs() < settle,
        "centroid {c_rest:?} against {c_full:?} after all steps"
    );
}

/// Area of every step of the collapse scene run to `t_end` at its own Δt.
fn collapse_areas(t_end: f64, tag: &str) -> Vec<f64> {
    collapse_areas_with(t_end, tag, |_| {})
}

fn collapse_areas_with(t_end: f64, tag: &str, change: impl Fn(&mut Scene)) -> Vec<f64> {
    let mut scene = Scene::load(Path::new("tests/scenes/dyn_tresca_collapse.toml")).unwrap();
    scene.time.steps = (t_end / scene.time.dt).round() as usize;
    change(&mut scene);
    let (_, out) = run_scene(&scene, tag);
    let rows = history(&out);
    let _ = std::fs::remove_dir_all(&out);
    column(&rows, |r| r.area)
}

fn area_extremes(areas: &[f64]) -> (f64, f64) {
    let a0 = areas[0];
    let lo = areas.iter().cloned().fold(f64::MAX, f64::min);
    let hi = areas.iter().cloned().fold(f64::MIN, f64::max);
    println!(
        "area over {} steps: initial {a0:.6}, final {:.6} ({:+.3} %), min {lo:.6} ({:+.3} %), \
         max {hi:.6} ({:+.3} %)",
        areas.len(),
        areas.last().unwrap(),
        100.0 * (areas.last().unwrap() / a0 - 1.0),
        100.0 * (lo / a0 - 1.0),
        100.0 * (hi / a0 - 1.0)
    );
    ((lo - a0) / a0, (hi - a0) / a0)
}

/// Tresca material is incompressible, so the total mesh area of a collapsing
/// Tresca block is conserved (docs/references.md, "Conservation"): 1 m × 1 m,
/// c = 2 kPa, ρ = 2000, rough floor, h = 0.1 m, Δt = 5 ms.
///
/// Tolerance: area within 1 % of the initial one over the early collapse,
/// t ≤ 0.2 s (measured: −0.87 % before boundary-flux rows, −0.006 % with
/// them, the dynamic-mode default). The full run is the test below.
#[test]
fn tresca_collapse_conserves_area_early_stage() {
    let (lo, hi) = area_extremes(&collapse_areas(0.2, "collapse-early"));
    assert!(lo > -0.01 && hi < 0.01, "area change {lo:+e} / {hi:+e}");
}

/// As above, over the whole collapse (t ≤ 0.5 s; the kinetic energy peaks
/// near 0.33 s). Tolerance 1 %. Measured with the scene's mesh memory
/// (`alpha_keep = 2.0`): −0.36 % (228 → 226 elements).
///
/// With the boundary-flux rows (dynamic default) the area is conserved to
/// 0.01 % while the connectivity is unchanged, and every loss comes from the
/// alpha shape dropping boundary triangles. Without mesh memory: 228 → 226
/// elements at step 52 (−0.47 %), → 224 at step 88 (−1.69 % in all at
/// t = 0.5 s; α = 1.6 would give −0.82 %, as does alpha_keep = 1.6; the
/// test below checks that memory is what closes the gap). Before those rows:
/// measured (h = 0.1 m, Δt = 5 ms): −1.2 % by t = 0.25 s
/// with the element count unchanged, −4.9 % by t = 0.5 s (228 → 222
/// elements: the alpha shape drops ≈ 2.6 % in a few steps); with Δt = 2.5 ms
/// −4.3 % by t = 0.5 s. At t = 0.25 s
/// halving Δt gives −0.96 %, halving h −0.87 %: the loss with fixed
/// connectivity does not converge away at first order in Δt or h. See the
/// report for the suspected cause.
#[test]
fn tresca_collapse_conserves_area_whole_run() {
    let (lo, hi) = area_extremes(&collapse_areas(0.5, "collapse-full"));
    assert!(lo > -0.01 && hi < 0.01, "area change {lo:+e} / {hi:+e}");
}

/// The same whole run without mesh memory loses more than the 1 % limit
/// (measured −1.69 %): the memory, not a lucky scene, keeps the area.
#[test]
fn tresca_collapse_without_mesh_memory_loses_area() {
    let areas = collapse_areas_with(0.5, "collapse-no-memory", |s| s.mesh.alpha_keep = None);
    let (lo, _) = area_extremes(&areas);
    assert!(lo < -0.01, "area change {lo:+e}");
}

/// The boundary-flux rows make the particle boundary carry exactly the flux
/// of the incompressible T6 field: while no triangle is added or dropped,
/// the mesh area of the collapsing Tresca block is constant. Tolerance
/// 0.1 % (measured ≤ 0.01 % over the first 50 steps, 0.25 s). Without the
/// rows the same window loses 1.2 %.
#[test]
fn tresca_collapse_area_is_constant_while_connectivity_is() {
    let mut scene = Scene::load(Path::new("tests/scenes/dyn_tresca_collapse.toml")).unwrap();
    scene.time.steps = 50;
    let (_, out) = run_scene(&scene, "collapse-flux");
    let rows = history(&out);
    let _ = std::fs::remove_dir_all(&out);
    let areas = column(&rows, |r| r.area);
    let elements = column(&rows, |r| r.elements as f64);
    let same: Vec<f64> = areas
        .iter()
        .zip(&elements)
        .take_while(|(_, e)| **e == elements[0])
        .map(|(a, _)| *a)
        .collect();
    assert!(
        same.len() >= 40,
        "connectivity changed after {} steps",
        same.len()
    );
    let (lo, hi) = area_extremes(&same);
    assert!(lo > -1e-3 && hi < 1e-3, "area change {lo:+e} / {hi:+e}");
}

/// Non-associated (ψ = 0) column by pressure iteration, on a coarse cloud:
/// every step's iteration converges within its cap (the lagged pressure
/// moves by at most `PRESSURE_TOLERANCE` of its largest magnitude on the
/// last pass), and the lagged mean stress is nowhere tensile — the
/// cut-off at a cohesionless material's apex is `p ≤ 0`. Before the
/// cut-off and the element-mean pressure, 23 of these 40 steps ended on
/// the cap and the toe held +164 Pa of tension at step 20.
#[test]
fn column_pressure_iteration_converges_without_tension() {
    let mut scene = Scene::load(Path::new("configs/column_collapse.toml")).unwrap();
    scene.bodies[0].spacing = 0.02;
    scene.time.dt = 0.004;
    scene.time.steps = 40;
    scene.output.vtk = false;
    scene.output.checkpoint_every = 20;
    let (summary, out) = run_scene(&scene, "column_psi0");
    assert_eq!(summary.pressure_unconverged_steps, 0);
    let rows = history(&out);
    let change = column(&rows, |r| r.pressure_change);
    let solves = column(&rows, |r| r.pressure_iterations.into());
    assert_eq!(change.len(), 40);
    for (step, (c, n)) in change.iter().zip(&solves).enumerate() {
        assert!(
            *c <= pfem::step::PRESSURE_TOLERANCE,
            "step {}: the lagged pressure still moved by {c:.3} after {n} solves",
            step + 1
        );
    }
    println!(
        "pressure iteration: {} solves in 40 steps, at most {}",
        solves.iter().sum::<f64>(),
        solves.iter().fold(0.0f64, |m, &n| m.max(n))
    );
    let text = std::fs::read_to_string(out.join("checkpoint.json")).expect("checkpoint at step 20");
    let ck: pfem::driver::Checkpoint = serde_json::from_str(&text).unwrap();
    assert_eq!(ck.state.step, 20);
    let p = &ck.state.pressure;
    let (lo, hi) = p
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    println!("lagged pressure at step 20: {lo:.1} … {hi:.1} Pa");
    assert!(
        lo < 0.0 && hi <= 1e-6 * lo.abs(),
        "lagged pressure {lo} … {hi}"
    );
}

/// The critical-state column (`configs/column_collapse_dilatant.toml`:
/// ψ starts at φ = 19.8°, h = 0.005) fails on its first step on Rankine's
/// plane, 45° + φ/2 = 54.9°, within the 5° the issue allows (50.9°; the
/// fit reads the resting edge of the band and climbs to 54.5° at
/// h = 0.0025, see BENCHMARKS.md). The same column with ψ = 0 fails on
/// Roscoe's flatter plane (45° + ψ/2 = 45°; 39.9° read the same way).
#[test]
fn dilatant_column_fails_on_rankines_plane() {
    let mut scene = Scene::load(Path::new("configs/column_collapse_dilatant.toml")).unwrap();
    scene.time.steps = 1;
    scene.output.vtk = false;
    scene.output.checkpoint_every = 0;
    let phi = scene.materials[0].friction_angle;
    assert_eq!(scene.materials[0].dilation_angle, Some(phi));
    let angle = |s: &Summary| {
        let column = s.granular_column.as_ref().expect("granular_column");
        column.failure_angle_deg.expect("a failure plane")
    };
    let (s, _) = run_scene(&scene, "column_dilatant_onset");
    let rankine = 45.0 + 0.5 * phi;
    let dilatant = angle(&s);
    scene.materials[0].dilation_angle = Some(0.0);
    scene.materials[0].dilatancy_strain = None;
    let (s, _) = run_scene(&scene, "column_psi0_onset");
    let isochoric = angle(&s);
    println!("first-step failure plane: ψ0 = φ {dilatant:.2}°, ψ = 0 {isochoric:.2}° (Rankine {rankine:.2}°)");
    assert!(
        (dilatant - rankine).abs() <= 5.0,
        "{dilatant}° against {rankine}°"
    );
    assert!(
        isochoric <= 45.0 && isochoric < dilatant - 5.0,
        "ψ = 0: {isochoric}°"
    );
}

/// A cohesionless heap stands iff its faces are below the repose angle
/// (docs/references.md: φ ≈ 19.8° for the aluminium bars), the premise of the
/// static bounds on the column's deposit (report::static_deposit_bounds).
/// configs/heap_repose.toml (h = 0.02, Δt = 0.004, 20 steps, t = 0.08 s)
/// with its faces at β:
///
/// - β = 16°, below φ* = atan(sin φ) = 18.7° and φ: the heap stands. Its
///   kinetic energy stays at round-off, under 1e-12 of M·g·H (measured
///   2.3e-21);
/// - β = 23°, above φ: the faces slide, the kinetic energy grows from step
///   10 to step 20 and ends above 1e-5 of M·g·H (measured 6.4e-5; a face
///   creeping at 19° reaches 7e-7).
#[test]
fn heap_stands_below_the_repose_angle_and_slides_above() {
    let base = Scene::load(Path::new("configs/heap_repose.toml")).unwrap();
    let half = 0.2;
    let energy = |beta: f64| {
        let mut s = base.clone();
        let h = half * beta.to_radians().tan();
        s.bodies[0].shape = pfem::config::Shape::Polygon {
            points: vec![[-half, 0.0], [half, 0.0], [0.0, h]],
        };
        s.output.vtk = false;
        let (sum, out) = run_scene(&s, &format!("heap{beta}"));
        let rows = history(&out);
        let ke = column(&rows, |r| r.kinetic_energy);
        let mgh = sum.area_initial.unwrap() * s.materials[0].density * G * h;
        let _ = std::fs::remove_dir_all(&out);
        (ke[ke.len() / 2 - 1] / mgh, ke[ke.len() - 1] / mgh)
    };
    let (_, stand) = energy(16.0);
    let (mid, slide) = energy(23.0);
    println!("KE/MgH: 16° {stand:.2e}; 23° {mid:.2e} at step 10, {slide:.2e} at step 20");
    assert!(stand < 1e-12, "the 16° heap moves: KE/MgH = {stand:e}");
    assert!(
        slide > 1e-5 && slide > mid,
        "the 23° heap: {mid:e} → {slide:e}"
    );
}

/// configs/column_collapse.toml run to rest (255 particles, h = 0.01,
/// Δt = 0.002; 345 steps, about 100 s in release): the a = 0.5
/// column against what holds of any deposit at rest of its area:
///
/// - it stops (kinetic energy below 1e-6 of its peak) before its cap;
/// - its top is left untouched: H∞ = H0 within the 3 % (Lube et
///   al.: a < 1.15; measured 1.0000);
/// - its face slopes no steeper than φ (measured 16.4°, where a heap of
///   this model stands up to 18–19°);
/// - so its runout is at least the static least runout a/(2·tan φ) =
///   0.694 (measured 0.794), which is itself 16 % above Lube's 1.2·a:
///   the 15 % band lies wholly below what φ = 19.8° allows;
/// - its area changes by under 1 % (measured +0.17 %).
#[test]
fn column_at_rest_keeps_its_top_and_lies_within_the_static_bounds() {
    let mut scene = Scene::load(Path::new("configs/column_collapse.toml")).unwrap();
    scene.output.vtk = false;
    scene.output.checkpoint_every = 0;
    let (s, out) = run_scene(&scene, "column_at_rest");
    let _ = std::fs::remove_dir_all(&out);
    let g = s.granular_column.as_ref().expect("granular_column");
    let phi = scene.materials[0].friction_angle;
    let (runout, bound) = (
        g.normalised_runout,
        g.static_bound_normalised_runout.expect("a static bound"),
    );
    let height = g.final_height_over_initial;
    let slope = g.deposit_slope_deg.expect("a deposit slope");
    let area = s.area_final / s.area_initial.unwrap() - 1.0;
    println!(
        "steps {}, H∞/H0 {height:.4}, slope {slope:.2}°, runout {runout:.3} (bound {bound:.3}, Lube {:.3}), area {:+.3} %",
        s.steps, g.lube_normalised_runout,
        100.0 * area
    );
    assert!(s.stopped_at_rest);
    assert!((height - 1.0).abs() <= 0.03, "H∞/H0 = {height}");
    assert!(slope > 0.0 && slope <= phi, "deposit slope {slope}°");
    let a = g.aspect_ratio;
    assert!((bound - a / (2.0 * phi.to_radians().tan())).abs() < 1e-12);
    assert!(
        runout >= bound,
        "runout {runout} below the static bound {bound}"
    );
    assert!(bound > 1.15 * g.lube_normalised_runout);
    assert!(area.abs() <= 0.01, "area change {area}");
}
