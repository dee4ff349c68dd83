//! The atlas's sweeps: which scenes, which values, which answer and reference.

use super::{Answer, Case, Reference};
use pfem::scene::{ElementKind, Fill, Interface, Model, NonAssociated, Scene, Shape};
use std::path::{Path, PathBuf};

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

pub(super) fn cases(full: bool, only: &[String]) -> Result<Vec<Case>, pfem::Error> {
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
