//! `pfem-bench failure-plane`.

use crate::common::{create_dir, quiet, run_timed, write_table};
use crate::table::Markdown;
use pfem::output::{line_chart, Curve};
use pfem::scene::Scene;
use std::path::{Path, PathBuf};

/// The column's early failure plane against particle spacing.
///
/// The failure plane of `configs/column_collapse.toml` on its first step,
/// for ψ = 0 and ψ = φ, at spacings 0.02 … 0.0025, against Roscoe's
/// 45° + ψ/2 and Rankine's 45° + φ/2. Writes OUT/failure_plane.md and
/// OUT/failure_plane.png.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_: &Args, out: &Path) -> Result<(), pfem::Error> {
    let path = PathBuf::from("configs/column_collapse.toml");
    let base = Scene::load(&path)?;
    create_dir(out)?;
    let phi = base.materials[0].friction_angle;
    let spacings = [0.02, 0.015, 0.01, 0.0075, 0.005, 0.0035, 0.0025];
    let mut table = Markdown::new(&[
        "spacing".to_string(),
        "particles".into(),
        "ψ = 0: angle °".into(),
        format!("ψ = φ = {phi}°: angle °"),
        "wall s (both)".into(),
    ]);
    let mut curves = [
        Curve {
            name: "ψ = 0".into(),
            points: vec![],
        },
        Curve {
            name: format!("ψ = φ = {phi}°"),
            points: vec![],
        },
    ];
    for h in spacings {
        let mut angles = [f64::NAN; 2];
        let mut particles = 0;
        let t = std::time::Instant::now();
        for (k, psi) in [0.0, phi].into_iter().enumerate() {
            let mut s = quiet(&base, h);
            s.time.steps = 1;
            s.materials[0].dilation_angle = Some(psi);
            let (sum, _) = run_timed(out, &s, &path)?;
            angles[k] = sum.column().failure_angle_deg();
            particles = sum.particles();
            curves[k].points.push((h, angles[k]));
            eprint!(".");
        }
        table.row(&[
            format!("{h}"),
            format!("{particles}"),
            format!("{:.1}", angles[0]),
            format!("{:.1}", angles[1]),
            format!("{:.1}", t.elapsed().as_secs_f64()),
        ]);
    }
    eprintln!();
    let (lo, hi) = (spacings[spacings.len() - 1], spacings[0]);
    let mut series = curves.to_vec();
    series.push(Curve {
        name: format!("Rankine 45° + φ/2 = {:.1}°", 45.0 + 0.5 * phi),
        points: vec![(lo, 45.0 + 0.5 * phi), (hi, 45.0 + 0.5 * phi)],
    });
    series.push(Curve {
        name: "Roscoe 45° + ψ/2, ψ = 0".into(),
        points: vec![(lo, 45.0), (hi, 45.0)],
    });
    let table = table.to_string();
    println!("{table}");
    let md = write_table(out, "failure_plane", &table)?;
    let png = out.join("failure_plane.png");
    line_chart(
        &png,
        "Column a = 0.5: early failure plane (first step) against spacing",
        "particle spacing h [m]",
        "failure-plane angle [°]",
        &series,
        true,
        false,
    )?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}
