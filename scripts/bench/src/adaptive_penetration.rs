//! `pfem-bench adaptive-penetration`.

use crate::common::{create_dir, missing_body, run_timed, runs_dir, write_table};
use crate::records::History;
use crate::table::Markdown;
use pfem::output::{line_chart, Curve};
use pfem::scene::Scene;
use std::path::{Path, PathBuf};

/// Footing penetration: resolution that follows the mechanism against
/// hand-placed zones.
///
/// Runs the smooth footing pushed to 1·B three times — with its
/// hand-placed zones, the same again with everything but the footing
/// shifted sideways by half the finest zone spacing, and from a uniform
/// cloud with `[adapt]` — and compares F/(c·B) step by step: first contact
/// against 2 + π, the largest and the mean difference of the adaptive
/// curve from the zoned one, particles and wall time of each. The shifted
/// zoned run is the zoned curve's own reproducibility: the same resolution
/// placed half a spacing over, which no comparison of two clouds can beat.
/// Prints the tables; writes OUT/adaptive_penetration.md and
/// OUT/adaptive_penetration.png.
#[derive(clap::Args)]
pub struct Args {
    /// The scene with hand-placed zones.
    #[arg(long, default_value = "configs/footing_penetration.toml")]
    zoned: PathBuf,
    /// The same scene from a uniform cloud with `[adapt]`.
    #[arg(long, default_value = "configs/footing_penetration_adaptive.toml")]
    adaptive: PathBuf,
    /// Steps of the runs (default: the scenes').
    #[arg(long)]
    steps: Option<usize>,
    /// Steps in the running mean the curves are also compared by (both
    /// runs change by a few per cent from step to step as the cloud is
    /// remeshed).
    #[arg(long, default_value_t = 5)]
    window: usize,
}

/// One run's curve and costs.
struct Run {
    label: &'static str,
    curve: Vec<(f64, f64)>,
    particles: Vec<usize>,
    wall: f64,
}

pub fn run(args: &Args, out: &Path) -> Result<(), pfem::Error> {
    create_dir(out)?;
    let exact = 2.0 + std::f64::consts::PI;
    let mut runs = Vec::new();
    for (label, path, shifted) in [
        ("zoned", &args.zoned, false),
        ("zoned, shifted", &args.zoned, true),
        ("adaptive", &args.adaptive, false),
    ] {
        let mut scene = Scene::load(path)?;
        scene.output.vtk = false;
        if shifted {
            shift_beside(&mut scene, "footing");
        }
        if let Some(n) = args.steps {
            scene.time.steps = n;
        }
        let (_, wall) = run_timed(out, &scene, path)?;
        let history = History::read(&runs_dir(out))?;
        let curve = history
            .push_curve("footing")
            .ok_or_else(|| missing_body(path, "footing"))?;
        runs.push(Run {
            label,
            curve,
            particles: history.particles(),
            wall,
        });
        eprint!(".");
    }
    eprintln!();
    let (zoned, shifted, adaptive) = (&runs[0], &runs[1], &runs[2]);
    let (largest, mean, smooth) = compare(&zoned.curve, &adaptive.curve, args.window);
    let (own_largest, own_mean, own_smooth) = compare(&zoned.curve, &shifted.curve, args.window);
    let (zs, ads) = (
        running_mean(&zoned.curve, args.window),
        running_mean(&adaptive.curve, args.window),
    );
    let jitter = |c: &[(f64, f64)]| {
        c.windows(2)
            .skip(1)
            .fold(0.0f64, |m, w| m.max(((w[1].1 - w[0].1) / w[0].1).abs()))
    };

    let mut costs = Markdown::new(&[
        "cloud",
        "steps",
        "particles first / most / last",
        "F/(c·B) first contact",
        "error vs 2 + π",
        "wall s",
    ]);
    for r in &runs {
        let first = r.curve.first().map_or(f64::NAN, |c| c.1);
        let most = r.particles.iter().max().copied().unwrap_or(0);
        costs.row(&[
            r.label.to_string(),
            r.curve.len().to_string(),
            format!(
                "{} / {most} / {}",
                r.particles.first().copied().unwrap_or(0),
                r.particles.last().copied().unwrap_or(0)
            ),
            format!("{first:.4}"),
            format!("{:+.2} %", 100.0 * (first - exact) / exact),
            format!("{:.1}", r.wall),
        ]);
    }
    let mut curve = Markdown::new(&[
        "d/B",
        "F zoned",
        "F zoned, shifted",
        "F adaptive",
        "adaptive − zoned",
        "running means' difference",
    ]);
    let every = (zoned.curve.len() / 10).max(1);
    for (k, (z, a)) in zoned.curve.iter().zip(&adaptive.curve).enumerate() {
        if k % every == 0 || k + 1 == zoned.curve.len() {
            let sh = shifted.curve.get(k).map_or(f64::NAN, |c| c.1);
            curve.row(&[
                format!("{:.2}", z.0 + 0.0),
                format!("{:.4}", z.1),
                format!("{sh:.4}"),
                format!("{:.4}", a.1),
                format!("{:+.2} %", 100.0 * (a.1 - z.1) / z.1),
                format!("{:+.2} %", 100.0 * (ads[k] - zs[k]) / zs[k]),
            ]);
        }
    }
    let text = format!(
        "{costs}\n{curve}\nAfter first contact the adaptive curve differs from the zoned one by at most {:.2} % step by step (mean {:+.2} %) and by at most {:.2} % in running means over {} steps. The zoned cloud shifted by half its finest spacing differs from itself by at most {:.2} % step by step (mean {:+.2} %) and {:.2} % in running means. The largest step-to-step change after the first step is {:.2} % (zoned) and {:.2} % (adaptive). Wall time {:.2}× and most particles {:.2}× the zoned run's.\n",
        100.0 * largest,
        100.0 * mean,
        100.0 * smooth,
        args.window,
        100.0 * own_largest,
        100.0 * own_mean,
        100.0 * own_smooth,
        100.0 * jitter(&zoned.curve),
        100.0 * jitter(&adaptive.curve),
        adaptive.wall / zoned.wall,
        adaptive.particles.iter().max().copied().unwrap_or(0) as f64
            / zoned.particles.iter().max().copied().unwrap_or(1).max(1) as f64,
    );
    println!("{text}");
    let md = write_table(out, "adaptive_penetration", &text)?;
    let png = out.join("adaptive_penetration.png");
    let series: Vec<Curve> = runs
        .iter()
        .map(|r| Curve {
            name: format!(
                "{} ({} particles at most)",
                r.label,
                r.particles.iter().max().unwrap_or(&0)
            ),
            points: r.curve.clone(),
        })
        .collect();
    line_chart(
        &png,
        "Smooth footing to 1·B: hand-placed zones against [adapt]",
        "d/B",
        "F/(c·B)",
        &series,
        false,
        false,
    )?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}

/// How far curve `b` lies from curve `a` after the first step: the largest
/// and the mean relative difference step by step, and the largest between
/// their running means over `window` steps.
fn compare(a: &[(f64, f64)], b: &[(f64, f64)], window: usize) -> (f64, f64, f64) {
    let diffs: Vec<f64> = a
        .iter()
        .zip(b)
        .skip(1)
        .map(|(x, y)| (y.1 - x.1) / x.1)
        .collect();
    let largest = diffs.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    let mean = diffs.iter().sum::<f64>() / diffs.len().max(1) as f64;
    let smooth = running_mean(a, window)
        .iter()
        .zip(running_mean(b, window))
        .skip(1)
        .fold(0.0f64, |m, (x, y)| m.max(((y - x) / x).abs()));
    (largest, mean, smooth)
}

/// Moves every body and rigid body but the rigid body `fixed` sideways by
/// half the finest refine-zone spacing (of the body spacing where there
/// are no zones): the same resolution in another place relative to
/// `fixed`, the zones staying where they are.
fn shift_beside(scene: &mut Scene, fixed: &str) {
    let finest = scene
        .bodies
        .iter()
        .flat_map(|b| b.refine.iter().map(|z| z.spacing).chain([b.spacing]))
        .fold(f64::INFINITY, f64::min);
    let d = [0.5 * finest, 0.0];
    for b in &mut scene.bodies {
        b.shape = b.shape.translated(d);
    }
    for r in scene.rigid_bodies.iter_mut().filter(|r| r.name != fixed) {
        r.shape = r.shape.translated(d);
    }
}

/// The mean of the forces of each step and its neighbours, `window` steps
/// centred on it (fewer at the ends).
fn running_mean(curve: &[(f64, f64)], window: usize) -> Vec<f64> {
    let half = window / 2;
    (0..curve.len())
        .map(|k| {
            let (lo, hi) = (k.saturating_sub(half), (k + half + 1).min(curve.len()));
            curve[lo..hi].iter().map(|c| c.1).sum::<f64>() / (hi - lo) as f64
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::{compare, running_mean, shift_beside};
    use pfem::scene::{Scene, Shape};

    #[test]
    fn a_curve_two_per_cent_above_another_compares_at_two_per_cent() {
        let a: Vec<(f64, f64)> = (0..6).map(|k| (k as f64, 1.0 + k as f64)).collect();
        let b: Vec<(f64, f64)> = a.iter().map(|&(d, f)| (d, 1.02 * f)).collect();
        let (largest, mean, smooth) = compare(&a, &b, 3);
        for x in [largest, mean, smooth] {
            assert!((x - 0.02).abs() < 1e-12, "{x}");
        }
        assert_eq!(compare(&a, &a, 3), (0.0, 0.0, 0.0));
    }

    #[test]
    fn the_shift_moves_all_but_the_footing_by_half_the_finest_zone_spacing() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../configs/footing_penetration.toml");
        let before = Scene::load(&path).unwrap();
        let mut after = before.clone();
        shift_beside(&mut after, "footing");
        let min_x = |s: &Shape| match s {
            Shape::Rectangle { min, .. } => min[0],
            _ => panic!("the scene's shapes are rectangles"),
        };
        // The finest zone spacing is 0.02 (the corners').
        assert!(
            (min_x(&after.bodies[0].shape) - min_x(&before.bodies[0].shape) - 0.01).abs() < 1e-15
        );
        assert_eq!(after.bodies[0].refine, before.bodies[0].refine);
        for (a, b) in after.rigid_bodies.iter().zip(&before.rigid_bodies) {
            let moved = min_x(&a.shape) - min_x(&b.shape);
            let want = if a.name == "footing" { 0.0 } else { 0.01 };
            assert!((moved - want).abs() < 1e-15, "{}: {moved}", a.name);
        }
    }

    #[test]
    fn running_mean_is_centred_and_cut_short_at_the_ends() {
        let curve: Vec<(f64, f64)> = (1..=5).map(|k| (0.0, k as f64)).collect();
        assert_eq!(running_mean(&curve, 3), vec![1.5, 2.0, 3.0, 4.0, 4.5]);
        assert_eq!(running_mean(&curve, 1), vec![1.0, 2.0, 3.0, 4.0, 5.0]);
    }
}
