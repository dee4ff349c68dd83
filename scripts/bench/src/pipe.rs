//! `pfem-bench pipe`.

use crate::common::{create_dir, missing_body, run_timed, runs_dir, write_table};
use crate::records::History;
use crate::table::Markdown;
use pfem::output::{line_chart, Curve};
use pfem::scene::{Interface, Scene, Shape};
use std::path::{Path, PathBuf};

/// The rough pipe: wished in place with soil all round it (the full-flow
/// value), at the bottom of an open trench, and pushed from the surface.
///
/// Runs `--full-flow` rough and smooth against the exact 2π + 4√2 = 11.94
/// (Randolph & Houlsby 1984) and 9.20117 (docs/references.md); `--trench` with its pipe and the
/// bottom of its slot moved to each of `--depths` (depth of the pipe's
/// centre below the surface, in D); and `--pushed`, whose resistance at
/// each of those depths is the mean over the steps that start within
/// ±0.25·D of it. A pipe pushed into weightless soil leaves an open trench
/// behind it, so the trench, not the full-flow value, is what it is
/// compared with. Prints the tables; writes OUT/pipe.md and OUT/pipe.png.
#[derive(clap::Args)]
pub struct Args {
    /// The pipe wholly surrounded by soil (rough; run smooth too).
    #[arg(long, default_value = "configs/pipe_full_flow.toml")]
    full_flow: PathBuf,
    /// The pipe at the bottom of an open trench.
    #[arg(long, default_value = "configs/pipe_trench.toml")]
    trench: PathBuf,
    /// The pipe pushed from the surface (its body named `pipe`).
    #[arg(long, default_value = "configs/pipe_penetration_deep.toml")]
    pushed: PathBuf,
    /// Depths of the pipe's centre below the surface, in D, for the trench.
    #[arg(long, value_delimiter = ',', default_values_t = vec![0.5, 1.0, 2.0, 3.0, 3.9])]
    depths: Vec<f64>,
    /// The pushed pipe's Δt, as fractions of its scene's (steps scaled to
    /// the same depth); none leaves the pushed runs out.
    #[arg(long, value_delimiter = ',', num_args = 0.., default_values_t = vec![1.0, 0.5])]
    dt_fractions: Vec<f64>,
}

/// One pushed run: its Δt fraction, `(z/D, V/(D·c))` at each step's start,
/// and wall seconds.
struct Pushed {
    fraction: f64,
    curve: Vec<(f64, f64)>,
    wall: f64,
}

/// The mean of the resistances of `curve` at the steps that start within
/// ±0.25·D of depth `z`, and how many there are.
fn mean_near(curve: &[(f64, f64)], z: f64) -> (f64, usize) {
    let near: Vec<f64> = curve
        .iter()
        .filter(|p| (p.0 - z).abs() <= 0.25 + 1e-9)
        .map(|p| p.1)
        .collect();
    if near.is_empty() {
        return (f64::NAN, 0);
    }
    (near.iter().sum::<f64>() / near.len() as f64, near.len())
}

/// Index of the rigid body named `pipe` in `scene` (an error naming `path`
/// without one).
fn pipe_index(scene: &Scene, path: &Path) -> Result<usize, pfem::Error> {
    scene
        .rigid_bodies
        .iter()
        .position(|r| r.name == "pipe")
        .ok_or_else(|| missing_body(path, "pipe"))
}

/// The pipe's diameter and the depth of its centre below the top of the
/// first soil body, in diameters.
fn depth_of(scene: &Scene, pipe: usize) -> (f64, f64) {
    let (lo, hi) = scene.rigid_bodies[pipe].shape.bbox();
    let d = hi[0] - lo[0];
    let surface = scene.bodies[0].shape.bbox().1[1];
    let centre = scene.rigid_bodies[pipe].shape.centroid()[1];
    (d, (surface - centre) / d)
}

/// `trench` with its pipe, the bottom of its slot (the soil vertices below
/// the surface within the pipe's width) and its refinement zones moved so
/// that the pipe's centre lies `z` diameters below the surface.
fn trench_at(trench: &Scene, pipe: usize, z: f64) -> Scene {
    let mut s = trench.clone();
    let (d, z0) = depth_of(&s, pipe);
    let dy = (z0 - z) * d;
    let surface = s.bodies[0].shape.bbox().1[1];
    s.rigid_bodies[pipe].shape = s.rigid_bodies[pipe].shape.translated([0.0, dy]);
    let half = 0.5 * d * (1.0 + 1e-9);
    if let Shape::Polygon { points } = &mut s.bodies[0].shape {
        for p in points.iter_mut() {
            if p[0].abs() <= half && p[1] < surface - 1e-9 * d {
                p[1] += dy;
            }
        }
    }
    for zone in &mut s.bodies[0].refine {
        zone.center[1] += dy;
    }
    s
}

/// One wished-in-place run: its factor, particles and wall seconds.
fn one_step(out: &Path, scene: &Scene, path: &Path) -> Result<(f64, usize, f64), pfem::Error> {
    let mut scene = scene.clone();
    scene.output.vtk = false;
    let (summary, wall) = run_timed(out, &scene, path)?;
    Ok((summary.bearing_capacity_factor(), summary.particles(), wall))
}

pub fn run(args: &Args, out: &Path) -> Result<(), pfem::Error> {
    create_dir(out)?;
    let pi = std::f64::consts::PI;
    // Rough: Randolph & Houlsby (1984); smooth: the exact slip-line
    // solution of 2026 (their 6 + π = 9.142 is below it).
    let (rough, smooth) = (2.0 * pi + 4.0 * 2f64.sqrt(), 9.20117);

    let mut full = Markdown::new(&[
        "interface",
        "particles",
        "V/(D·c)",
        "exact",
        "error",
        "wall s",
    ]);
    let base = Scene::load(&args.full_flow)?;
    let fp = pipe_index(&base, &args.full_flow)?;
    for (interface, exact) in [(Interface::Rough, rough), (Interface::Smooth, smooth)] {
        let mut scene = base.clone();
        scene.rigid_bodies[fp].interface = interface;
        let (n, particles, wall) = one_step(out, &scene, &args.full_flow)?;
        full.row(&[
            format!("{interface:?}").to_lowercase(),
            particles.to_string(),
            format!("{n:.4}"),
            format!("{exact:.4}"),
            format!("{:+.2} %", 100.0 * (n - exact) / exact),
            format!("{wall:.1}"),
        ]);
        eprint!(".");
    }

    let trench = Scene::load(&args.trench)?;
    let tp = pipe_index(&trench, &args.trench)?;
    let mut wished = Vec::new();
    for &z in &args.depths {
        let (n, particles, wall) = one_step(out, &trench_at(&trench, tp, z), &args.trench)?;
        wished.push((z, n, particles, wall));
        eprint!(".");
    }

    let mut pushed = Vec::new();
    let mut pushed_scene = Scene::load(&args.pushed)?;
    pushed_scene.output.vtk = false;
    let pp = pipe_index(&pushed_scene, &args.pushed)?;
    let (d, z0) = depth_of(&pushed_scene, pp);
    let c = pushed_scene.materials[0].cohesion;
    for &fraction in &args.dt_fractions {
        let mut scene = pushed_scene.clone();
        scene.time.steps = (scene.time.steps as f64 / fraction).round() as usize;
        scene.time.dt *= fraction;
        let (_, wall) = run_timed(out, &scene, &args.pushed)?;
        let history = History::read(&runs_dir(out))?;
        let curve = history
            .push_curve("pipe")
            .ok_or_else(|| missing_body(&args.pushed, "pipe"))?
            .iter()
            .map(|&(disp, f)| (z0 + disp / d, f / (c * d)))
            .collect();
        pushed.push(Pushed {
            fraction,
            curve,
            wall,
        });
        eprint!(".");
    }
    eprintln!();

    let mut header: Vec<String> = ["z/D", "trench, wished in place", "particles", "wall s"]
        .iter()
        .map(|h| h.to_string())
        .collect();
    for p in &pushed {
        header.push(format!("pushed, {}·Δt", p.fraction));
        header.push("pushed / trench".to_string());
    }
    let mut depth = Markdown::new(&header);
    for &(z, n, particles, wall) in &wished {
        let mut row = vec![
            format!("{z:.2}"),
            format!("{n:.4}"),
            particles.to_string(),
            format!("{wall:.1}"),
        ];
        for p in &pushed {
            let (mean, steps) = mean_near(&p.curve, z);
            row.push(format!("{mean:.3} ({steps} steps)"));
            row.push(format!("{:.3}", mean / n));
        }
        depth.row(&row);
    }
    let walls: Vec<String> = pushed
        .iter()
        .map(|p| format!("{}·Δt: {:.0} s", p.fraction, p.wall))
        .collect();
    let text = format!(
        "Wholly surrounded by soil (`{}`):\n\n{full}\nAt the bottom of an open trench (`{}`, moved to each depth z of its centre below the surface) and pushed from the surface (`{}`, the mean of the steps that start within ±0.25·D of z; {}):\n\n{depth}",
        args.full_flow.display(),
        args.trench.display(),
        args.pushed.display(),
        walls.join(", "),
    );
    println!("{text}");
    let md = write_table(out, "pipe", &text)?;
    let png = out.join("pipe.png");
    let zs: Vec<f64> = wished
        .iter()
        .map(|w| w.0)
        .chain(pushed.iter().flat_map(|p| p.curve.iter().map(|c| c.0)))
        .collect();
    let (z_lo, z_hi) = zs
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &z| (a.min(z), b.max(z)));
    let level = |name: &str, v: f64| Curve {
        name: name.to_string(),
        points: vec![(z_lo, v), (z_hi, v)],
    };
    let mut series = vec![
        level("full flow, rough: 11.94 (exact)", rough),
        level("full flow, smooth: 9.20 (exact)", smooth),
        Curve {
            name: "open trench, wished in place".to_string(),
            points: wished.iter().map(|w| (w.0, w.1)).collect(),
        },
    ];
    for p in &pushed {
        series.push(Curve {
            name: format!("pushed from the surface, {}·Δt", p.fraction),
            points: p.curve.clone(),
        });
    }
    line_chart(
        &png,
        "Rough pipe in weightless Tresca soil",
        "depth of the centre z/D",
        "V/(D·c)",
        &series,
        false,
        false,
    )?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{depth_of, mean_near, pipe_index, trench_at};
    use pfem::scene::{Scene, Shape};
    use std::path::Path;

    /// Moving the trench keeps the slot's walls on the surface, the box's
    /// corners in place, and the soil's hole on the pipe.
    #[test]
    fn the_trench_moves_its_pipe_and_the_bottom_of_its_slot_only() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/pipe_trench.toml");
        let base = Scene::load(&path).unwrap();
        let p = pipe_index(&base, &path).unwrap();
        let moved = trench_at(&base, p, 3.5);
        let (d, z) = depth_of(&moved, p);
        assert!(
            (d - 1.0).abs() < 1e-12 && (z - 3.5).abs() < 1e-12,
            "{d} {z}"
        );
        let (Shape::Polygon { points: a }, Shape::Polygon { points: b }) =
            (&base.bodies[0].shape, &moved.bodies[0].shape)
        else {
            panic!("the trench's soil is a polygon");
        };
        let Shape::Polygon { points: pipe } = &moved.rigid_bodies[p].shape else {
            panic!("the trench's pipe is a polygon");
        };
        let mut on_pipe = 0;
        for (u, v) in a.iter().zip(b) {
            if u[1] == 0.0 || u[0].abs() > 0.5 {
                assert_eq!(u, v, "a vertex off the slot's bottom moved");
            } else {
                assert!(pipe.iter().any(|q| q == v), "{v:?} is not on the pipe");
                on_pipe += 1;
            }
        }
        assert_eq!(on_pipe, 33, "the lower half of the 64-gon");
    }

    #[test]
    fn the_pushed_resistance_at_a_depth_is_the_mean_of_the_steps_near_it() {
        let curve = [(0.7, 1.0), (0.8, 2.0), (1.0, 3.0), (1.25, 5.0), (1.3, 7.0)];
        assert_eq!(mean_near(&curve, 1.0), (10.0 / 3.0, 3));
        let (none, n) = mean_near(&curve, 3.0);
        assert!(none.is_nan() && n == 0);
    }
}
