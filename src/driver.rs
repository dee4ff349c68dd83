//! The time loop: `partition → remesh → assemble → solve → update → output`.

use crate::assembly::{assemble_elements, ColKey, MaterialForm, PartAssembly, RowKey, StepParams};
use crate::config::{ElementKind, Mode, Scene};
use crate::error::Error;
use crate::mesh::{self, Element, NodeKey, ParticleLookup};
use crate::output::{Field, History, Series};
use crate::particles::{fill_bodies, Particles};
use crate::partition::build_parts;
use crate::program::ConicProgram;
use crate::remesh::{boundary_edges, local_spacing, mesh_part};
use crate::rigid::{assemble_contacts, body_forces, detect, BoundaryNode, Contact, Rigid};
use crate::solve::{solve, Solution};
use pfem_kernels::{stress_from_multipliers, D2};
use rayon::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of a run that are not part of the scene.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Number of in-process parts.
    pub parts: usize,
    /// Draw a progress bar.
    pub progress: bool,
}

/// The evolving state: particles and rigid bodies.
#[derive(Debug, Clone)]
pub struct State {
    /// Particles.
    pub particles: Particles,
    /// Rigid bodies.
    pub rigid: Vec<Rigid>,
    /// Time.
    pub time: f64,
    /// Steps done.
    pub step: usize,
}

impl State {
    /// The initial state of a scene.
    pub fn new(scene: &Scene) -> Self {
        State {
            particles: fill_bodies(scene),
            rigid: scene.rigid_bodies.iter().map(Rigid::new).collect(),
            time: 0.0,
            step: 0,
        }
    }
}

impl ParticleLookup for Particles {
    fn pos(&self, id: u64) -> [f64; 2] {
        self.pos[id as usize]
    }
    fn vel(&self, id: u64) -> [f64; 2] {
        self.vel[id as usize]
    }
    fn body(&self, id: u64) -> u32 {
        self.body[id as usize]
    }
}

/// Wall seconds per phase of a step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    /// Partition, spacing, Delaunay and alpha-shape.
    pub mesh: f64,
    /// Element and contact assembly, gather.
    pub assemble: f64,
    /// Clarabel.
    pub solve: f64,
    /// VTK and CSV.
    pub output: f64,
}

/// A step's mesh and program, before the solve.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// Elements (all parts, canonical order).
    pub elements: Vec<Element>,
    /// Triangles as id triples (canonical order).
    pub triangles: Vec<[u64; 3]>,
    /// Contact candidates.
    pub contacts: Vec<Contact>,
    /// The gathered program.
    pub program: ConicProgram,
    /// Total mesh area.
    pub area: f64,
    /// Phase timings so far.
    pub timings: Timings,
}

/// The material of a body (names are checked by validation).
pub fn material_of<'a>(
    scene: &'a Scene,
    body: &crate::config::Body,
) -> &'a crate::config::Material {
    scene
        .materials
        .iter()
        .find(|m| m.name == body.material)
        .expect("validated material name")
}

/// Per-body materials, in body order.
pub fn material_forms(scene: &Scene) -> Vec<MaterialForm> {
    scene
        .bodies
        .iter()
        .map(|b| MaterialForm::new(material_of(scene, b)))
        .collect()
}

/// Partition, remesh, assemble and gather the program of the current state.
pub fn prepare(scene: &Scene, state: &State, parts: usize) -> Prepared {
    let t0 = Instant::now();
    let p = &state.particles;
    let ids: Vec<u64> = p.id.iter().map(|i| i.0).collect();
    let h = local_spacing(&p.pos);
    let h_max = h.iter().cloned().fold(0.0, f64::max);
    let alpha = scene.mesh.alpha;
    let clouds = build_parts(&ids, &p.pos, &h, parts.max(1), 2.0 * alpha * h_max);
    let rigid = &state.rigid;
    let exclude = |c: [f64; 2]| rigid.iter().any(|r| r.shape.contains(c));
    let part_tris: Vec<Vec<[u64; 3]>> = clouds
        .par_iter()
        .map(|c| mesh_part(c, alpha, &exclude))
        .collect();
    let t_mesh = t0.elapsed().as_secs_f64();

    let t1 = Instant::now();
    let forms = material_forms(scene);
    let params = StepParams {
        dt: scene.time.dt,
        gravity: scene.gravity,
        inertia: scene.mode == Mode::Dynamic,
        element: scene.mesh.element,
    };
    let part_elems: Vec<Vec<Element>> = part_tris
        .par_iter()
        .map(|t| mesh::elements(t, scene.mesh.element, p))
        .collect();
    let mut assemblies: Vec<PartAssembly> = part_elems
        .par_iter()
        .map(|e| assemble_elements(e, &forms, &params))
        .collect();

    let mut triangles: Vec<[u64; 3]> = part_tris.into_iter().flatten().collect();
    triangles.sort_unstable();
    let mut elements: Vec<Element> = part_elems.into_iter().flatten().collect();
    elements.sort_unstable_by(|a, b| a.key.cmp(&b.key));
    let area: f64 = elements.iter().map(element_area).sum();

    let cohesion: Vec<f64> = scene
        .bodies
        .iter()
        .map(|b| material_of(scene, b).cohesion)
        .collect();
    let nodes = boundary_nodes(&triangles, p, &h, scene.mesh.element, &cohesion);
    let contacts = detect(&nodes, rigid, scene.time.dt);
    assemblies.push(assemble_contacts(&contacts, rigid, scene.time.dt));
    let program = ConicProgram::gather(&assemblies);
    Prepared {
        elements,
        triangles,
        contacts,
        program,
        area,
        timings: Timings {
            mesh: t_mesh,
            assemble: t1.elapsed().as_secs_f64(),
            ..Default::default()
        },
    }
}

fn element_area(e: &Element) -> f64 {
    let v = &e.vertices;
    0.5 * ((v[2] - v[0]) * (v[5] - v[1]) - (v[4] - v[0]) * (v[3] - v[1]))
}

/// Soil boundary nodes with outward normals and attributed lengths: vertices
/// of boundary edges (normal = normalised sum of the adjacent edges'
/// normals) and, for T6, their midside nodes. Lengths follow the element's
/// consistent edge load: T6 ⅙ – ⅔ – ⅙ of each edge, T3 ½ – ½.
pub fn boundary_nodes(
    triangles: &[[u64; 3]],
    p: &Particles,
    h: &[f64],
    kind: ElementKind,
    cohesion: &[f64],
) -> Vec<BoundaryNode> {
    let edges = boundary_edges(triangles);
    let end_share = if kind == ElementKind::T6 {
        1.0 / 6.0
    } else {
        0.5
    };
    let mut acc: HashMap<u64, ([f64; 2], f64)> = HashMap::new();
    let mut out = Vec::new();
    for e in &edges {
        let (a, b) = (p.pos[e[0] as usize], p.pos[e[1] as usize]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = dx.hypot(dy);
        let n = [dy / len, -dx / len];
        for id in e {
            let s = acc.entry(*id).or_insert(([0.0; 2], 0.0));
            s.0[0] += n[0];
            s.0[1] += n[1];
            s.1 += end_share * len;
        }
        if kind == ElementKind::T6 {
            out.push(BoundaryNode {
                key: NodeKey::midside(e[0], e[1]),
                pos: mesh::mid(a, b),
                normal: n,
                h: 0.5 * (h[e[0] as usize] + h[e[1] as usize]),
                length: 4.0 / 6.0 * len,
                cohesion: cohesion[p.body[e[0] as usize] as usize],
            });
        }
    }
    for (&id, &(s, length)) in &acc {
        let l = s[0].hypot(s[1]).max(1e-300);
        out.push(BoundaryNode {
            key: NodeKey::vertex(id),
            pos: p.pos[id as usize],
            normal: [s[0] / l, s[1] / l],
            h: h[id as usize],
            length,
            cohesion: cohesion[p.body[id as usize] as usize],
        });
    }
    out.sort_by(|a, b| a.key.cmp(&b.key));
    out
}

/// What a solved step yields.
#[derive(Debug, Clone)]
pub struct StepResult {
    /// Velocity of every particle at the end of the step.
    pub velocity: Vec<[f64; 2]>,
    /// Stress `(σx, σy, τxy)` per element stress point (3 per T6, 1 per T3).
    pub stress: Vec<[f64; 3]>,
    /// Plastic dissipation per element (power).
    pub dissipation: Vec<f64>,
    /// Force of the soil on each rigid body.
    pub forces: Vec<[f64; 2]>,
    /// Solver figures.
    pub iterations: u32,
    /// Objective value.
    pub objective: f64,
}

/// Reads velocities, stresses, dissipation and body forces from a solution.
pub fn extract(scene: &Scene, state: &State, prep: &Prepared, sol: &Solution) -> StepResult {
    let prog = &prep.program;
    let col = |k: ColKey| prog.cols.binary_search(&k).ok();
    let mut velocity = state.particles.vel.clone();
    for (i, v) in velocity.iter_mut().enumerate() {
        let key = NodeKey::vertex(state.particles.id[i].0);
        if let (Some(jx), Some(jy)) = (col(ColKey::Vel(key, 0)), col(ColKey::Vel(key, 1))) {
            *v = [sol.x[jx], sol.x[jy]];
        }
    }
    let rows: HashMap<RowKey, (usize, usize)> = prog
        .groups
        .iter()
        .map(|g| (g.key, (g.row, g.cone.dim())))
        .collect();
    let z_of = |k: RowKey| rows.get(&k).map(|&(r, d)| sol.z[r..r + d].to_vec());
    let forms = material_forms(scene);
    let points = if scene.mesh.element == ElementKind::T6 {
        3
    } else {
        1
    };
    let mut stress = Vec::with_capacity(prep.elements.len() * points);
    let mut dissipation = Vec::with_capacity(prep.elements.len());
    for e in &prep.elements {
        let form = &forms[e.body as usize].dissipation;
        let mut d = 0.0;
        for k in 0..points as u8 {
            let mut z = Vec::with_capacity(form.rows());
            for sub in 0..form.cones.len() as u8 {
                z.extend(z_of(RowKey::Stress(e.key, k, sub)).unwrap_or_default());
            }
            let mut s = [0.0; 3];
            stress_from_multipliers::<D2>(form, &z, &mut s);
            stress.push([s[0], s[1], s[2] * std::f64::consts::FRAC_1_SQRT_2]);
            for a in 0..form.n_aux {
                if let Some(j) = col(ColKey::Aux(e.key, k, a as u8)) {
                    d += form.objective[a] * sol.x[j];
                }
            }
        }
        dissipation.push(d);
    }
    let forces = body_forces(&prep.contacts, &state.rigid, scene.time.dt, &z_of);
    StepResult {
        velocity,
        stress,
        dissipation,
        forces,
        iterations: sol.iterations,
        objective: sol.objective,
    }
}

/// Advances particles and rigid bodies by one step with the solved velocities.
///
/// Particles in no element move ballistically (`v += Δt g` in dynamic mode).
pub fn update(scene: &Scene, state: &mut State, prep: &Prepared, res: &StepResult) {
    let dt = scene.time.dt;
    let mut meshed = vec![false; state.particles.len()];
    for t in &prep.triangles {
        for &id in t {
            meshed[id as usize] = true;
        }
    }
    let p = &mut state.particles;
    for i in 0..p.len() {
        let mut v = res.velocity[i];
        if !meshed[i] && scene.mode == Mode::Dynamic {
            v = [v[0] + dt * scene.gravity[0], v[1] + dt * scene.gravity[1]];
        }
        p.vel[i] = v;
        p.pos[i] = [p.pos[i][0] + dt * v[0], p.pos[i][1] + dt * v[1]];
    }
    for r in &mut state.rigid {
        r.advance(dt);
    }
    state.time += dt;
    state.step += 1;
}

/// Runs a scene to its end, writing VTK series, history.csv and summary.json.
///
/// # Errors
/// A solver failure names the step; nothing is written for a failed step.
pub fn run(
    scene: &Scene,
    scene_path: &Path,
    opts: &RunOptions,
) -> Result<serde_json::Value, Error> {
    let wall = Instant::now();
    let mut state = State::new(scene);
    std::fs::create_dir_all(&opts.out).map_err(|e| Error::Io {
        path: opts.out.clone(),
        source: e,
    })?;
    let mut columns: Vec<String> = [
        "step",
        "time",
        "dt",
        "particles",
        "elements",
        "area",
        "kinetic_energy",
        "ipm_iterations",
        "t_mesh",
        "t_assemble",
        "t_solve",
        "t_output",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for r in &state.rigid {
        for c in ["x", "y", "fx", "fy"] {
            columns.push(format!("{}_{c}", r.name));
        }
    }
    let cols: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut history = History::create(&opts.out.join("history.csv"), &cols)?;
    let mut series = Series::default();
    let bar = progress_bar(scene.time.steps as u64, opts.progress);
    let mut last: Option<(Prepared, StepResult)> = None;
    let mut first_force: Vec<[f64; 2]> = Vec::new();
    let area0 = std::cell::Cell::new(None::<f64>);
    for _ in 0..scene.time.steps {
        let mut prep = prepare(scene, &state, opts.parts);
        if prep.elements.is_empty() {
            return Err(Error::Mesh {
                step: state.step + 1,
                message: "the mesh has no elements".into(),
            });
        }
        let t2 = Instant::now();
        let sol = solve(&prep.program, &scene.solver).map_err(|e| Error::Solve {
            step: state.step + 1,
            time: state.time,
            source: e,
        })?;
        prep.timings.solve = t2.elapsed().as_secs_f64();
        let res = extract(scene, &state, &prep, &sol);
        if first_force.is_empty() {
            first_force = res.forces.clone();
        }
        if area0.get().is_none() {
            area0.set(Some(prep.area));
        }
        let t3 = Instant::now();
        let step = state.step + 1;
        let write_vtk =
            scene.output.vtk && (step % scene.output.every == 0 || step == scene.time.steps);
        if write_vtk {
            let file = format!("particles_{step:05}.vtu");
            write_step_vtu(&opts.out.join(&file), scene, &state, &prep, &res)?;
            series.push(state.time, &file);
            if !state.rigid.is_empty() {
                let rfile = format!("rigid_{step:05}.vtu");
                write_rigid_vtu(&opts.out.join(&rfile), &state.rigid, &res.forces)?;
                series.push_part(state.time, &rfile, 1);
            }
            series.write(&opts.out.join("series.pvd"))?;
        }
        prep.timings.output = t3.elapsed().as_secs_f64();
        let ke = kinetic_energy(scene, &prep, &res);
        let mut row = vec![
            step as f64,
            state.time,
            scene.time.dt,
            state.particles.len() as f64,
            prep.elements.len() as f64,
            prep.area,
            ke,
            res.iterations as f64,
            prep.timings.mesh,
            prep.timings.assemble,
            prep.timings.solve,
            prep.timings.output,
        ];
        for (r, f) in state.rigid.iter().zip(&res.forces) {
            let (lo, _) = r.shape.bbox();
            row.extend([lo[0], lo[1], f[0], f[1]]);
        }
        history.row(&row)?;
        update(scene, &mut state, &prep, &res);
        bar.inc(1);
        last = Some((prep, res));
    }
    bar.finish_and_clear();
    let (prep, res) = last.expect("at least one step");
    let mut summary = serde_json::json!({
        "scene": scene.name,
        "scene_file": scene_path.display().to_string(),
        "mode": scene.mode,
        "element": scene.mesh.element,
        "steps": state.step,
        "time": state.time,
        "particles": state.particles.len(),
        "elements": prep.elements.len(),
        "unknowns": prep.program.n(),
        "rows": prep.program.m(),
        "nonzeros": prep.program.nnz(),
        "cones": prep.program.cones.len(),
        "ipm_iterations": res.iterations,
        "objective": res.objective,
        "area_initial": area0.get(),
        "area_final": prep.area,
        "parts": opts.parts,
    });
    if let Some(name) = &scene.report.bearing_capacity {
        if let Some(bc) = bearing_capacity(scene, &state, &prep, name, &first_force) {
            summary["bearing_capacity_factor"] = bc.into();
        }
    }
    let bodies: Vec<_> = state
        .rigid
        .iter()
        .zip(&res.forces)
        .map(|(r, f)| serde_json::json!({"name": r.name, "displacement": r.displacement, "force": f}))
        .collect();
    summary["rigid_bodies"] = bodies.into();
    summary["wall_seconds"] = wall.elapsed().as_secs_f64().into();
    crate::output::write_json_atomic(&opts.out.join("summary.json"), &summary)?;
    Ok(summary)
}

/// `F/(c·B)` at first contact: F the body's force against its motion, B its
/// width across the motion, c the cohesion of the soil it touches.
fn bearing_capacity(
    scene: &Scene,
    state: &State,
    prep: &Prepared,
    name: &str,
    forces: &[[f64; 2]],
) -> Option<f64> {
    let bi = state.rigid.iter().position(|r| r.name == name)?;
    let r = &state.rigid[bi];
    let v = r.velocity;
    let s = v[0].hypot(v[1]);
    let f = forces[bi];
    let force = -(f[0] * v[0] + f[1] * v[1]) / s;
    let soil = prep.contacts.iter().find(|c| c.body as usize == bi)?.node.0;
    let c = material_of(
        scene,
        &scene.bodies[state.particles.body[soil as usize] as usize],
    )
    .cohesion;
    Some(force / (c * r.width_across_motion()))
}

fn kinetic_energy(scene: &Scene, prep: &Prepared, res: &StepResult) -> f64 {
    let forms = material_forms(scene);
    prep.elements
        .iter()
        .map(|e| {
            let rho = forms[e.body as usize].density;
            let v: Vec<[f64; 2]> = e.key.iter().map(|&i| res.velocity[i as usize]).collect();
            let v2: f64 = v.iter().map(|v| v[0] * v[0] + v[1] * v[1]).sum::<f64>() / 3.0;
            0.5 * rho * element_area(e) * v2
        })
        .sum()
}

fn write_step_vtu(
    path: &Path,
    scene: &Scene,
    state: &State,
    prep: &Prepared,
    res: &StepResult,
) -> Result<(), Error> {
    let p = &state.particles;
    let tris: Vec<[u32; 3]> = prep
        .triangles
        .iter()
        .map(|t| [t[0] as u32, t[1] as u32, t[2] as u32])
        .collect();
    let vel: Vec<f64> = res
        .velocity
        .iter()
        .flat_map(|v| [v[0], v[1], 0.0])
        .collect();
    // Vertex stress: mean over the stress points at each particle.
    let points = if scene.mesh.element == ElementKind::T6 {
        3
    } else {
        1
    };
    let mut sum = vec![[0.0; 3]; p.len()];
    let mut cnt = vec![0.0; p.len()];
    for (ei, e) in prep.elements.iter().enumerate() {
        for (k, &id) in e.key.iter().enumerate() {
            let s = res.stress[ei * points + if points == 3 { k } else { 0 }];
            for c in 0..3 {
                sum[id as usize][c] += s[c];
            }
            cnt[id as usize] += 1.0;
        }
    }
    let stress: Vec<f64> = sum
        .iter()
        .zip(&cnt)
        .flat_map(|(s, &n)| {
            if n > 0.0 {
                [s[0] / n, s[1] / n, s[2] / n]
            } else {
                [0.0; 3]
            }
        })
        .collect();
    let pressure: Vec<f64> = stress.chunks(3).map(|s| -0.5 * (s[0] + s[1])).collect();
    let body: Vec<f64> = p.body.iter().map(|&b| b as f64).collect();
    let diss: Vec<f64> = prep
        .elements
        .iter()
        .zip(&res.dissipation)
        .map(|(e, d)| d / element_area(e))
        .collect();
    let fields = [
        Field {
            name: "velocity",
            components: 3,
            data: &vel,
        },
        Field {
            name: "stress_xx_yy_xy",
            components: 3,
            data: &stress,
        },
        Field {
            name: "pressure",
            components: 1,
            data: &pressure,
        },
        Field {
            name: "body",
            components: 1,
            data: &body,
        },
    ];
    let cells = [Field {
        name: "dissipation_density",
        components: 1,
        data: &diss,
    }];
    crate::output::write_mesh_vtu(path, &p.pos, &tris, &fields, &cells, scene.output.compress)?;
    Ok(())
}

/// Rigid bodies as polygons (circles as 64-gons) with their velocity and
/// the force of the soil on them.
fn write_rigid_vtu(path: &Path, rigid: &[Rigid], forces: &[[f64; 2]]) -> Result<(), Error> {
    let outlines: Vec<Vec<[f64; 2]>> = rigid.iter().map(|r| r.shape.outline(64)).collect();
    let vel: Vec<f64> = rigid
        .iter()
        .flat_map(|r| [r.velocity[0], r.velocity[1], 0.0])
        .collect();
    let force: Vec<f64> = forces.iter().flat_map(|f| [f[0], f[1], 0.0]).collect();
    let id: Vec<f64> = (0..rigid.len()).map(|i| i as f64).collect();
    let cells = [
        Field {
            name: "velocity",
            components: 3,
            data: &vel,
        },
        Field {
            name: "force",
            components: 3,
            data: &force,
        },
        Field {
            name: "rigid_body",
            components: 1,
            data: &id,
        },
    ];
    crate::output::write_polylines_vtu(path, &outlines, &cells)?;
    Ok(())
}

fn progress_bar(n: u64, show: bool) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} steps, ETA {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}
