//! `pfem-bench atlas`.

use crate::common::{create_dir, run_scene, runs_dir, write_file, write_table};
use crate::records::{History, Summary};
use crate::table::Markdown;
use pfem::config::{ElementKind, Fill, Interface, Model, NonAssociated, Scene, Shape};
use pfem::output::{line_chart, Curve};
use std::path::{Path, PathBuf};

/// Where the method fails: a stability atlas.
///
/// Sweeps, each a small grid of runs of small scenes, and for every run
/// whether it finished or failed (and with which error), its Δt retries,
/// area drift, worst energy residual, its answer against a reference, and
/// its wall time:
///
/// * `dt` — the time step from the accuracy-limited value to 100× it at a
///   fixed end time: column a = 0.5 to rest (runout; also with mesh
///   memory, `alpha_keep = 2`), a footing pushed
///   0.3·B (force at the end), a cylinder dropped on clay (embedment at
///   rest); the reference is the smallest Δt's answer;
/// * `alpha` — the alpha-shape parameter from 1.05 to 2.5 (footing N_c,
///   column runout);
/// * `disorder` — lattice jitter 0 … 0.3·h (footing, column);
/// * `random` — random clouds of the lattice's density (Poisson-disk fill,
///   five seeds) against the lattice, on a uniform footing and the column;
/// * `element` — T3 against T6 on Tresca, Mohr–Coulomb ψ = φ and ψ = 0;
/// * `material` — the column with ψ = 0, with ψ = φ falling to 0 over a
///   plastic shear strain of 0.2 (critical state), and with ψ = φ;
/// * `interface` — a footing smooth, rough and Coulomb μ = 0.1 … 1 (on
///   weightless soil all give the same N_c);
/// * `deformation` — tall columns, a = 2 and 4 (6 with `--full`); a smooth
///   footing pushed to 1·B and 2·B; a rough pipe pushed to 6·D into soil
///   with weight;
/// * `blade` — a smooth blade 1, 2 and 4 spacings wide cutting a layer in
///   two (F/(c·B) at the end, and the area it keeps), without and with the
///   boundary-flux rows;
/// * `slope` — a vertical cut of height H at γH/c = 3.5 … 4.5, across its
///   critical height (the classical upper bound is 3.83).
///
/// Prints the table; writes OUT/atlas.md, OUT/atlas.csv and per sweep
/// OUT/atlas_SWEEP.png (answer against the swept value, one curve per
/// scene) and OUT/atlas_SWEEP_drift.png (area drift).
#[derive(clap::Args)]
pub struct Args {
    /// Sweeps to run (comma-separated; default all): dt, alpha, disorder,
    /// random, element, material, interface, deformation, blade, slope.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Add the largest cases (a = 6 column).
    #[arg(long)]
    full: bool,
}

/// What a run's answer is read from.
#[derive(Clone, Copy)]
enum Answer {
    /// The footing's bearing-capacity factor (first step).
    BearingFactor,
    /// The column's (L∞ − L0)/L0.
    Runout,
    /// F/(c·B) of the penetrating body at the last step.
    FinalFactor,
    /// How deep the penetrating body ends.
    FinalDepth,
}

impl Answer {
    fn name(self) -> &'static str {
        match self {
            Answer::BearingFactor => "N_c",
            Answer::Runout => "(L∞−L0)/L0",
            Answer::FinalFactor => "F/(c·B) at the end",
            Answer::FinalDepth => "final depth",
        }
    }

    fn read(self, s: &Summary) -> f64 {
        match self {
            Answer::BearingFactor => s.bearing_capacity_factor(),
            Answer::Runout => s.column().normalised_runout(),
            Answer::FinalFactor => s.final_factor(),
            Answer::FinalDepth => s.final_depth(),
        }
    }
}

/// Where a case's reference value comes from.
#[derive(Clone, Copy)]
enum Reference {
    /// A published or exact value.
    Value(f64),
    /// Lube et al.'s runout for the column's aspect ratio (from the run).
    Lube,
    /// The answer of the sweep's first case of the same scene.
    First,
    /// None (no exact value).
    None,
}

struct Case {
    sweep: &'static str,
    scene_label: String,
    /// The swept value, as printed and as plotted.
    value: String,
    x: f64,
    scene: Scene,
    path: PathBuf,
    answer: Answer,
    reference: Reference,
}

/// One run's outcome.
struct Outcome {
    error: Option<String>,
    steps: usize,
    retries: u64,
    at_rest: bool,
    area_drift: f64,
    energy_residual: f64,
    answer: f64,
    reference: f64,
    wall: f64,
}

const FOOTING: &str = "configs/footing_tresca.toml";
const FOOTING_MC: &str = "configs/footing_mc30.toml";
const COLUMN: &str = "tests/scenes/column_tiny_psi0.toml";
const PUSHED: &str = "tests/scenes/footing_penetration_small.toml";
const DROPPED: &str = "tests/scenes/dropped_small.toml";
const CUT: &str = "tests/scenes/vertical_cut_small.toml";
const BLADE: &str = "tests/scenes/blade_cut_small.toml";
const DEEP_FOOTING: &str = "tests/scenes/footing_deep_small.toml";
const UNIFORM_FOOTING: &str = "tests/scenes/footing_tresca_uniform.toml";
const DEEP_PIPE: &str = "tests/scenes/pipe_deep_small.toml";

fn load(path: &str) -> Result<(Scene, PathBuf), pfem::Error> {
    let p = PathBuf::from(path);
    let mut s = Scene::load(&p)?;
    s.output.vtk = false;
    s.output.checkpoint_every = 0;
    Ok((s, p))
}

/// `base` run to `end` seconds at `dt`.
fn at_dt(base: &Scene, dt: f64, end: f64) -> Scene {
    let mut s = base.clone();
    s.time.dt = dt;
    s.time.steps = (end / dt).round().max(1.0) as usize;
    s
}

/// The column run to rest (1e-6 of the kinetic-energy scale, as the
/// validated column) within `end` seconds at `dt`.
fn column_at(base: &Scene, dt: f64, end: f64) -> Scene {
    let mut s = at_dt(base, dt, end);
    s.time.stop_at_rest = Some(1e-6);
    s.output.every = s.time.steps;
    s
}

/// The column of `base` made `a` times as tall as it is wide, on a floor
/// long enough for its runout.
fn tall_column(base: &Scene, a: f64) -> Scene {
    let mut s = column_at(base, base.time.dt, 3.0);
    if let Shape::Rectangle { min, max } = &mut s.bodies[0].shape {
        max[1] = min[1] + a * (max[0] - min[0]);
    }
    for r in &mut s.rigid_bodies {
        if let Shape::Rectangle { max, .. } = &mut r.shape {
            if r.name == "wall" {
                max[1] = 1.2 * (a * 0.2 + 0.1);
            } else {
                max[0] = 0.2 * (2.0 + 2.5 * a);
            }
        }
    }
    s
}

/// The blade of `base` made `width` wide about its axis.
fn blade_of(base: &Scene, width: f64) -> Scene {
    let mut s = base.clone();
    for r in &mut s.rigid_bodies {
        if let (true, Shape::Rectangle { min, max }) = (r.name == "blade", &mut r.shape) {
            let axis = 0.5 * (min[0] + max[0]);
            min[0] = axis - 0.5 * width;
            max[0] = axis + 0.5 * width;
        }
    }
    s
}

/// The vertical cut of `base` with the density that makes γH/c = `n`.
fn cut_at(base: &Scene, n: f64) -> Scene {
    let mut s = base.clone();
    let (lo, hi) = s.bodies[0].shape.bbox();
    let g = s.gravity[0].hypot(s.gravity[1]);
    let m = &mut s.materials[0];
    m.density = n * m.cohesion / (g * (hi[1] - lo[1]));
    s
}

/// A sweep of one mesh setting: its name, values, how it is set and how a
/// value is printed.
type MeshSweep = (
    &'static str,
    &'static [f64],
    fn(&mut Scene, f64),
    fn(f64) -> String,
);

fn cases(full: bool, only: &[String]) -> Result<Vec<Case>, pfem::Error> {
    let wanted = |s: &str| only.is_empty() || only.iter().any(|o| o == s);
    let (footing, footing_path) = load(FOOTING)?;
    let (mc, mc_path) = load(FOOTING_MC)?;
    let (column, column_path) = load(COLUMN)?;
    let (pushed, pushed_path) = load(PUSHED)?;
    let (dropped, dropped_path) = load(DROPPED)?;
    let (cut, cut_path) = load(CUT)?;
    let (blade, blade_path) = load(BLADE)?;
    let (deep_footing, deep_footing_path) = load(DEEP_FOOTING)?;
    let (uniform, uniform_path) = load(UNIFORM_FOOTING)?;
    let (deep_pipe, deep_pipe_path) = load(DEEP_PIPE)?;
    let exact_tresca = 2.0 + std::f64::consts::PI;
    let exact_mc30 = 30.139628;
    let mut out = Vec::new();
    let mut add = |sweep: &'static str,
                   scene_label: &str,
                   value: String,
                   x: f64,
                   scene: Scene,
                   path: &Path,
                   answer: Answer,
                   reference: Reference| {
        out.push(Case {
            sweep,
            scene_label: scene_label.to_string(),
            value,
            x,
            scene,
            path: path.to_path_buf(),
            answer,
            reference,
        });
    };
    if wanted("dt") {
        // The column's accuracy-limited Δt: 1 ms (a particle crosses a
        // tenth of its spacing per step at the front's speed, 2 m/s).
        for k in [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0] {
            let dt = 1e-3 * k;
            add(
                "dt",
                "column a = 0.5",
                format!("{k}× ({dt} s)"),
                k,
                column_at(&column, dt, 1.0),
                &column_path,
                Answer::Runout,
                Reference::First,
            );
            // The same with mesh memory: the last step's triangles stay
            // while R ≤ 2·h̄, so a small Δt's many remeshes do not each
            // drop stretched boundary triangles.
            let mut s = column_at(&column, dt, 1.0);
            s.mesh.alpha_keep = Some(2.0);
            add(
                "dt",
                "column a = 0.5, alpha_keep = 2",
                format!("{k}× ({dt} s)"),
                k,
                s,
                &column_path,
                Answer::Runout,
                Reference::First,
            );
        }
        // The footing pushed 0.3·B: Δt·V = 0.01·B is the validated step.
        for k in [1.0, 2.0, 3.0, 5.0, 10.0, 30.0] {
            let s = at_dt(&pushed, 0.01 * k, 0.3);
            add(
                "dt",
                "footing pushed 0.3·B",
                format!("{k}× ({} s)", s.time.dt),
                k,
                s,
                &pushed_path,
                Answer::FinalFactor,
                Reference::First,
            );
        }
        // The dropped cylinder, 0.8 s: its scene's Δt is 10 ms.
        for k in [0.25, 0.5, 1.0, 2.0, 5.0, 10.0] {
            let s = at_dt(&dropped, 0.01 * k, 0.8);
            add(
                "dt",
                "dropped cylinder",
                format!("{k}× ({} s)", s.time.dt),
                k / 0.25,
                s,
                &dropped_path,
                Answer::FinalDepth,
                Reference::First,
            );
        }
    }
    // Mesh settings, each on the footing and the column.
    let mesh_sweeps: [MeshSweep; 2] = [
        (
            "alpha",
            &[1.05, 1.2, 1.3, 1.6, 2.0, 2.5],
            |s, x| s.mesh.alpha = x,
            |x| x.to_string(),
        ),
        (
            "disorder",
            &[0.0, 0.1, 0.2, 0.3],
            |s, x| s.mesh.jitter = x,
            |x| format!("{x}·h"),
        ),
    ];
    for (sweep, values, set, label) in mesh_sweeps {
        if !wanted(sweep) {
            continue;
        }
        for &x in values {
            let mut s = footing.clone();
            set(&mut s, x);
            add(
                sweep,
                "Tresca footing",
                label(x),
                x,
                s,
                &footing_path,
                Answer::BearingFactor,
                Reference::Value(exact_tresca),
            );
            let mut s = column_at(&column, column.time.dt, 1.0);
            set(&mut s, x);
            add(
                sweep,
                "column a = 0.5",
                label(x),
                x,
                s,
                &column_path,
                Answer::Runout,
                Reference::Lube,
            );
        }
    }
    if wanted("random") {
        // x = 0: the lattice (with the default tiny jitter); x = k: the
        // random cloud of seed k.
        for k in 0..=5u64 {
            let value = if k == 0 {
                "lattice".to_string()
            } else {
                format!("random, seed {k}")
            };
            let random = |base: &Scene| {
                let mut s = base.clone();
                if k > 0 {
                    s.mesh.fill = Fill::Poisson;
                    s.mesh.seed = k;
                }
                s
            };
            add(
                "random",
                "uniform Tresca footing, h = B/4",
                value.clone(),
                k as f64,
                random(&uniform),
                &uniform_path,
                Answer::BearingFactor,
                Reference::Value(exact_tresca),
            );
            add(
                "random",
                "column a = 0.5",
                value,
                k as f64,
                random(&column_at(&column, column.time.dt, 1.0)),
                &column_path,
                Answer::Runout,
                Reference::Lube,
            );
        }
    }
    if wanted("element") {
        // The MC footing with ψ = 0 by the pressure iteration.
        let mut mc_psi0 = mc.clone();
        let m = &mut mc_psi0.materials[0];
        m.model = Model::MohrCoulomb;
        m.dilation_angle = Some(0.0);
        m.nonassociated = NonAssociated::PressureIteration;
        let scenes = [
            (
                &footing,
                &footing_path,
                "Tresca footing",
                Reference::Value(exact_tresca),
            ),
            (
                &mc,
                &mc_path,
                "MC 30° footing, ψ = φ",
                Reference::Value(exact_mc30),
            ),
            (&mc_psi0, &mc_path, "MC 30° footing, ψ = 0", Reference::None),
        ];
        for (k, element) in [ElementKind::T3, ElementKind::T6].into_iter().enumerate() {
            for &(scene, path, label, reference) in &scenes {
                let mut s = scene.clone();
                s.mesh.element = element;
                add(
                    "element",
                    label,
                    format!("{element:?}"),
                    k as f64,
                    s,
                    path,
                    Answer::BearingFactor,
                    reference,
                );
            }
        }
    }
    if wanted("material") {
        // The column's dilatancy: none, φ falling to 0 (critical state), φ.
        let phi = column.materials[0].friction_angle;
        let variants = [
            ("ψ = 0", None, None),
            ("ψ = φ → 0 over γp = 0.2", Some(phi), Some(0.2)),
            ("ψ = φ", Some(phi), None),
        ];
        for (k, (label, psi, strain)) in variants.into_iter().enumerate() {
            let mut s = column_at(&column, column.time.dt, 1.0);
            let m = &mut s.materials[0];
            if psi.is_some() {
                m.dilation_angle = psi;
            }
            m.dilatancy_strain = strain;
            add(
                "material",
                "column a = 0.5",
                label.to_string(),
                k as f64,
                s,
                &column_path,
                Answer::Runout,
                Reference::Lube,
            );
        }
    }
    if wanted("interface") {
        let interfaces = [
            ("smooth", 0.0, Interface::Smooth),
            ("μ = 0.1", 0.1, Interface::Friction(0.1)),
            ("μ = 0.3", 0.3, Interface::Friction(0.3)),
            ("μ = 0.5", 0.5, Interface::Friction(0.5)),
            ("μ = 1", 1.0, Interface::Friction(1.0)),
            ("rough", 2.0, Interface::Rough),
        ];
        for (label, x, interface) in interfaces {
            for (scene, path, name, exact) in [
                (&footing, &footing_path, "Tresca footing", exact_tresca),
                (&mc, &mc_path, "MC 30° footing, ψ = φ", exact_mc30),
            ] {
                let mut s = scene.clone();
                s.rigid_bodies[0].interface = interface;
                add(
                    "interface",
                    name,
                    label.to_string(),
                    x,
                    s,
                    path,
                    Answer::BearingFactor,
                    Reference::Value(exact),
                );
            }
        }
    }
    if wanted("deformation") {
        let aspects: &[f64] = if full { &[2.0, 4.0, 6.0] } else { &[2.0, 4.0] };
        for &a in aspects {
            add(
                "deformation",
                "tall column",
                format!("a = {a}"),
                a,
                tall_column(&column, a),
                &column_path,
                Answer::Runout,
                Reference::Lube,
            );
        }
        // The smooth footing pushed to 1·B and 2·B (x: depth in B).
        for depth in [1.0, 2.0] {
            let s = at_dt(&deep_footing, deep_footing.time.dt, depth);
            add(
                "deformation",
                "footing pushed",
                format!("to {depth}·B"),
                depth,
                s,
                &deep_footing_path,
                Answer::FinalFactor,
                Reference::None,
            );
        }
        // The rough pipe pushed into soil with weight (x: depth in D).
        add(
            "deformation",
            "pipe pushed, soil with weight",
            "to 6·D".to_string(),
            6.0,
            deep_pipe.clone(),
            &deep_pipe_path,
            Answer::FinalFactor,
            Reference::None,
        );
    }
    if wanted("blade") {
        let h = blade.bodies[0].spacing;
        // Also with the boundary-flux rows (off by default in quasi-static
        // mode): without them the straight-edged particle boundary does not
        // move with the T6 field and loses area of its own.
        for (label, flux) in [
            ("blade cutting a layer", None),
            ("blade cutting a layer, boundary_flux", Some(true)),
        ] {
            for k in [1.0, 2.0, 4.0] {
                let mut s = blade_of(&blade, k * h);
                s.mesh.boundary_flux = flux;
                add(
                    "blade",
                    label,
                    format!("width {k}·h"),
                    k,
                    s,
                    &blade_path,
                    Answer::FinalFactor,
                    Reference::None,
                );
            }
        }
    }
    if wanted("slope") {
        for n in [3.5, 3.7, 3.8, 3.9, 4.0, 4.5] {
            add(
                "slope",
                "vertical cut",
                format!("γH/c = {n}"),
                n,
                cut_at(&cut, n),
                &cut_path,
                Answer::Runout,
                Reference::None,
            );
        }
    }
    Ok(out)
}

fn run_case(out: &Path, c: &Case, first: Option<f64>) -> Outcome {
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

pub fn run(args: &Args, out: &Path) -> Result<(), pfem::Error> {
    create_dir(out)?;
    let cases = cases(args.full, &args.only)?;
    let header = [
        "sweep",
        "scene",
        "value",
        "outcome",
        "steps",
        "retries",
        "at rest",
        "area drift %",
        "energy residual",
        "answer",
        "reference",
        "vs reference %",
        "wall s",
    ];
    let mut table = Markdown::new(&header);
    let mut csv = csv::Writer::from_writer(Vec::new());
    csv.write_record(header).expect(IN_MEMORY);
    let mut outcomes: Vec<Outcome> = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        // The first finished run of the same sweep and scene.
        let first = cases[..k]
            .iter()
            .zip(&outcomes)
            .find(|(d, o)| {
                d.sweep == c.sweep && d.scene_label == c.scene_label && o.error.is_none()
            })
            .map(|(_, o)| o.answer);
        let o = run_case(out, c, first);
        let outcome = match &o.error {
            None => "finished".to_string(),
            Some(e) => format!("failed: {}", e.chars().take(160).collect::<String>()),
        };
        let rel = 100.0 * (o.answer - o.reference) / o.reference;
        let row = [
            c.sweep.to_string(),
            c.scene_label.clone(),
            c.value.clone(),
            outcome,
            o.steps.to_string(),
            o.retries.to_string(),
            o.at_rest.to_string(),
            format!("{:+.3}", 100.0 * o.area_drift),
            format!("{:.1e}", o.energy_residual),
            format!("{:.4} ({})", o.answer, c.answer.name()),
            format!("{:.4}", o.reference),
            format!("{rel:+.2}"),
            format!("{:.2}", o.wall),
        ];
        table.row(&row);
        csv.write_record(&row).expect(IN_MEMORY);
        outcomes.push(o);
        eprint!(".");
    }
    eprintln!();
    let failed = outcomes.iter().filter(|o| o.error.is_some()).count();
    let text = format!(
        "{table}\n{} runs, {} finished, {failed} failed.\n",
        outcomes.len(),
        outcomes.len() - failed
    );
    println!("{text}");
    let md = write_table(out, "atlas", &text)?;
    write_file(&out.join("atlas.csv"), csv.into_inner().expect(IN_MEMORY))?;
    let mut sweeps: Vec<&str> = cases.iter().map(|c| c.sweep).collect();
    sweeps.dedup();
    for sweep in sweeps {
        let mut answers: Vec<Curve> = Vec::new();
        let mut drifts: Vec<Curve> = Vec::new();
        // A sweep with no reference at all charts its answers as they are.
        let raw = cases
            .iter()
            .zip(&outcomes)
            .filter(|(c, _)| c.sweep == sweep)
            .all(|(_, o)| !o.reference.is_finite());
        for (c, o) in cases
            .iter()
            .zip(&outcomes)
            .filter(|(c, _)| c.sweep == sweep)
        {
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
    println!("wrote {} and the charts beside it", md.display());
    Ok(())
}

/// The CSV is built in memory and written once all runs are done.
const IN_MEMORY: &str = "a CSV record writes to memory";
