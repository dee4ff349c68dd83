//! `pfem-bench repose`.

use crate::common::{create_dir, quiet, run_timed, runs_dir, write_table};
use crate::records::History;
use crate::table::Markdown;
use pfem::output::{line_chart, Curve};
use pfem::scene::{Scene, Shape};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The repose angle of the column's material.
///
/// A heap (`configs/heap_repose.toml`) with its faces at β = 15° … 24° on a
/// rough floor, released from rest for 0.08 s; its kinetic energy over
/// M·g·H says whether it stands (round-off), creeps or slides, against φ
/// and Davis's φ* = atan(sin φ). h = 0.02 and 0.01; with --full also 0.005
/// and 0.0025 (β = 16° … 21°). Writes OUT/repose.md and OUT/repose.png.
#[derive(clap::Args)]
pub struct Args {
    /// Also h = 0.005 (β = 15° … 24°) and h = 0.0025 (β = 16° … 21°); 33 min.
    #[arg(long)]
    full: bool,
}

/// Kinetic energy over M·g·H below which a heap stands: round-off (a
/// standing heap reads 1e-21, the slowest creep 1e-9).
const STANDS: f64 = 1e-12;

pub fn run(args: &Args, out: &Path) -> Result<(), pfem::Error> {
    let path = PathBuf::from("configs/heap_repose.toml");
    let base = Scene::load(&path)?;
    create_dir(out)?;
    let m = &base.materials[0];
    let phi = m.friction_angle;
    let phi_star = phi.to_radians().sin().atan().to_degrees();
    let t_end = 0.08;
    let half = 0.2;
    let g = base.gravity[0].hypot(base.gravity[1]);
    // (spacing, Δt, angles)
    let coarse: Vec<f64> = (15..=24).map(f64::from).collect();
    let mut cases = vec![(0.02, 0.004, coarse.clone()), (0.01, 0.002, coarse)];
    if args.full {
        cases.push((0.005, 0.002, (15..=24).map(f64::from).collect()));
        cases.push((0.0025, 0.002, (16..=21).map(f64::from).collect()));
    }
    let mut text = format!(
        "Heap 0.4 m wide on a rough floor, faces at β, φ = {phi}°, ψ = 0 (pressure iteration), \
         released from rest for {t_end} s. KE/MgH: kinetic energy over M·g·H (M its mass, H its height); \
         it stands where KE/MgH < {STANDS:e} (round-off). φ* = atan(sin φ) = {phi_star:.2}°.\n\n"
    );
    let mut table = Markdown::new(&[
        "h",
        "Δt",
        "β °",
        "particles",
        "KE/MgH at t/2",
        "KE/MgH at t",
        "stands",
        "wall s",
    ]);
    let mut series = Vec::new();
    let mut summary = String::new();
    for (h, dt, angles) in cases {
        let mut points = Vec::new();
        let (mut stands_to, mut slides_from) = (f64::NAN, f64::NAN);
        for beta in angles {
            let mut s = quiet(&base, h);
            let top = half * f64::tan(beta.to_radians());
            s.bodies[0].shape = Shape::Polygon {
                points: vec![[-half, 0.0], [half, 0.0], [0.0, top]],
            };
            s.time.dt = dt;
            s.time.steps = (t_end / dt).round() as usize;
            let (sum, wall) = run_timed(out, &s, &path)?;
            let ke = History::read(&runs_dir(out))?.kinetic_energy();
            let mgh = sum.area_initial() * m.density * g * top;
            let (mid, end) = (ke[ke.len() / 2 - 1] / mgh, ke[ke.len() - 1] / mgh);
            let stands = end < STANDS;
            if stands {
                stands_to = beta;
            } else if slides_from.is_nan() {
                slides_from = beta;
            }
            let row = table.row(&[
                format!("{h}"),
                format!("{dt}"),
                format!("{beta}"),
                format!("{}", sum.particles()),
                format!("{mid:.2e}"),
                format!("{end:.2e}"),
                format!("{stands}"),
                format!("{wall:.1}"),
            ]);
            eprintln!("{row}");
            points.push((beta, end.max(1e-24)));
        }
        let _ = writeln!(
            summary,
            "- h = {h}: stands up to {stands_to}°, moves from {slides_from}° (φ* = {phi_star:.2}°, φ = {phi}°)"
        );
        series.push(Curve {
            name: format!("h = {h}"),
            points,
        });
    }
    let _ = write!(text, "{table}\n{summary}");
    println!("{text}");
    let md = write_table(out, "repose", &text)?;
    let png = out.join("repose.png");
    let ys = series.iter().flat_map(|c| c.points.iter().map(|p| p.1));
    let (y0, y1) = ys.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
    for (name, x) in [
        (format!("φ* = {phi_star:.1}°"), phi_star),
        (format!("φ = {phi}°"), phi),
    ] {
        series.push(Curve {
            name,
            points: vec![(x, y0), (x, y1)],
        });
    }
    line_chart(
        &png,
        &format!("Heap on a rough floor: kinetic energy after {t_end} s against slope (φ = {phi}°, ψ = 0)"),
        "slope β (degrees)",
        "KE / (M g H)",
        &series,
        false,
        true,
    )?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}
