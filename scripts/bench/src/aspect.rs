//! `pfem-bench aspect`.

use crate::common::{create_dir, power_law, quiet, run_timed, write_table};
use crate::table::Markdown;
use pfem::output::{line_chart, Curve};
use pfem::report::{lube_height, repose_friction, static_deposit_bounds};
use pfem::scene::{Scene, Shape};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The column's runout and final height against its aspect ratio.
///
/// Columns of aspect ratio a = H0/L0 from `configs/column_collapse.toml`,
/// against Lube et al.'s scaling laws: (L∞ − L0)/L0 = λ·a below a = 1.8 and
/// λ'·a^(2/3) above 2.8 (exponents robust, prefactors material-dependent:
/// 1.2 and 1.9 for Lube's materials, up to about 1.8 for the first in other
/// experiments), H∞/L0 = a below 1.15 and a^0.4 beyond. Every column has
/// the same L0/h, so the resolution is the same in L0 units; each is run to
/// rest. Fits the prefactors and the exponents. a = 0.5 … 4 at L0/h = 10;
/// with --full, a = 0.25 … 1.5 at L0/h = 20. Writes OUT/aspect.md and
/// OUT/aspect.png.
#[derive(clap::Args)]
pub struct Args {
    /// L0/h = 20 and a = 0.25 … 1.5 (the first regime only; 30 min) instead
    /// of L0/h = 10 and a = 0.5 … 4.
    #[arg(long)]
    full: bool,
}

/// Kinetic-energy fraction of its peak below which a column is at rest.
const REST: f64 = 1e-6;

pub fn run(args: &Args, out: &Path) -> Result<(), pfem::Error> {
    let path = PathBuf::from("configs/column_collapse.toml");
    let base = Scene::load(&path)?;
    create_dir(out)?;
    // L0/h = 10 (coarse; --full: 20) for every column.
    let per_width = if args.full { 20.0 } else { 10.0 };
    let l0 = 0.1;
    let h = l0 / per_width;
    // At least five rows of particles in the shortest column. At L0/h = 20
    // the columns of a ≥ 3 (1,260 particles and more, run to rest) take
    // hours on two cores: --full covers the first regime only.
    let ratios: &[f64] = if args.full {
        &[0.25, 0.5, 0.75, 1.0, 1.5]
    } else {
        &[0.5, 0.75, 1.0, 1.5, 3.0, 4.0]
    };
    let mut text = format!(
        "L0 = {l0} m, h = L0/{per_width} = {h} m, Δt = {} s, φ = {}°, ψ = 0, run to rest (kinetic energy < {:e} of its peak)\n\n\
         Static bounds (report::static_deposit_bounds): no deposit at rest of the column's area, no higher than H0 and nowhere steeper than φ, \
         runs out less or stands higher than these.\n\n\
         Deposit slope: the free surface's between 20 % and 80 % of its height (report::deposit_slope).\n\n",
        base.time.dt, base.materials[0].friction_angle, REST
    );
    let mut table = Markdown::new(&[
        "a",
        "particles",
        "steps",
        "end time s",
        "at rest",
        "(L∞−L0)/L0",
        "Lube",
        "static least",
        "H∞/L0",
        "Lube",
        "static most",
        "deposit slope °",
        "area change %",
        "wall s",
    ]);
    let (mut low, mut high, mut heights) = (vec![], vec![], vec![]);
    for &a in ratios {
        let h0 = a * l0;
        let mut s = quiet(&base, h);
        s.bodies[0].shape = Shape::Rectangle {
            min: [0.0, 0.0],
            max: [l0, h0],
        };
        // Wall above the column, floor past any runout of the laws × 2.
        s.rigid_bodies[0].shape = Shape::Rectangle {
            min: [-0.05, -0.05],
            max: [0.0, 1.5 * h0 + 0.1],
        };
        s.rigid_bodies[1].shape = Shape::Rectangle {
            min: [-0.05, -0.05],
            max: [l0 * (2.0 + 8.0 * a), 0.0],
        };
        // Free fall of the column's height twice over, and the spreading:
        // at most 1.5 s × √(H0 / 0.1 m), ended at rest.
        s.time.steps = (1.5 * (h0 / 0.1).sqrt() / s.time.dt).ceil() as usize;
        s.time.stop_at_rest = Some(REST);
        let (sum, wall) = run_timed(out, &s, &path)?;
        let g = sum.column();
        let r = g.normalised_runout();
        let lube = g.lube_normalised_runout();
        let height = g.final_height() / l0;
        let lube_h = lube_height(a);
        let bound_r = g.static_bound_normalised_runout();
        let bound_h = g.static_bound_final_height() / l0;
        let slope = g.deposit_slope_deg();
        let row = table.row(&[
            format!("{a}"),
            format!("{}", sum.particles()),
            format!("{}", sum.steps()),
            format!("{:.3}", sum.time()),
            format!("{}", sum.stopped_at_rest()),
            format!("{r:.3}"),
            format!("{lube:.3}"),
            format!("{bound_r:.3}"),
            format!("{height:.3}"),
            format!("{lube_h:.3}"),
            format!("{bound_h:.3}"),
            format!("{slope:.1}"),
            format!("{:+.2}", 100.0 * sum.area_change()),
            format!("{wall:.1}"),
        ]);
        eprintln!("{row}");
        if a < 1.8 {
            low.push((a, r));
        } else if a > 2.8 {
            high.push((a, r));
        }
        heights.push((a, height));
    }
    let (lam1, n1) = (prefactor(&low, 1.0), exponent(&low));
    let (lam2, n2) = if high.len() >= 2 {
        (prefactor(&high, 2.0 / 3.0), exponent(&high))
    } else {
        (f64::NAN, f64::NAN)
    };
    let spread = |pts: &[(f64, f64)], lam: f64, n: f64| {
        pts.iter()
            .map(|&(a, r)| (r / (lam * a.powf(n)) - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let _ = write!(
        text,
        "{table}\nFits (least squares): a < 1.8: (L∞−L0)/L0 = {lam1:.3}·a (Lube 1.2, up to ~1.8 in other experiments), \
         largest deviation from the fit {:.1} %, free exponent {n1:.3} (Lube 1)",
        100.0 * spread(&low, lam1, 1.0),
    );
    if high.len() >= 2 {
        let _ = write!(
            text,
            "; a > 2.8: {lam2:.3}·a^(2/3) (Lube 1.9), largest deviation {:.1} %, free exponent {n2:.3} (Lube 2/3)",
            100.0 * spread(&high, lam2, 2.0 / 3.0),
        );
    }
    let _ = writeln!(text, ".");
    println!("{text}");
    let md = write_table(out, "aspect", &text)?;
    let png = out.join("aspect.png");
    let (lo, hi) = (ratios[0], ratios[ratios.len() - 1]);
    let phi_deg = base.materials[0].friction_angle;
    let tan_phi = repose_friction(&base.materials[0])
        .expect("the column is cohesionless")
        .tan();
    let curve = |name: String, f: &dyn Fn(f64) -> f64, from: f64, to: f64| Curve {
        name,
        points: (0..=20)
            .map(|k| from * (to / from).powf(k as f64 / 20.0))
            .map(|a| (a, f(a)))
            .collect(),
    };
    let mut series = vec![
        Curve {
            name: "pfem runout (L∞−L0)/L0".into(),
            points: low.iter().chain(&high).cloned().collect(),
        },
        curve("Lube 1.2·a".into(), &|a| 1.2 * a, lo, 1.8),
        curve(
            format!("static least runout, φ = {phi_deg}°"),
            &|a| static_deposit_bounds(a, tan_phi).0,
            lo,
            hi,
        ),
        curve(format!("fit {lam1:.2}·a"), &|a| lam1 * a, lo, 1.8),
    ];
    if hi > 2.8 {
        series.push(curve(
            "Lube 1.9·a^(2/3)".into(),
            &|a| 1.9 * a.powf(2.0 / 3.0),
            2.8,
            hi,
        ));
    }
    series.extend([
        Curve {
            name: "pfem H∞/L0".into(),
            points: heights.clone(),
        },
        curve("Lube H∞/L0 = a, a^0.4".into(), &lube_height, lo, hi),
        curve(
            "static greatest H∞/L0".into(),
            &|a| static_deposit_bounds(a, tan_phi).1,
            lo,
            hi,
        ),
    ]);
    line_chart(
        &png,
        &format!("Column collapse against aspect ratio (L0/h = {per_width}, ψ = 0)"),
        "aspect ratio a = H0/L0",
        "(L∞ − L0)/L0, H∞/L0",
        &series,
        true,
        true,
    )?;
    println!("wrote {} and {}", md.display(), png.display());
    Ok(())
}

/// Least-squares `y = λ·x^n` through the origin for fixed `n`: `λ`.
fn prefactor(points: &[(f64, f64)], n: f64) -> f64 {
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + x.powf(n) * y, b + x.powf(2.0 * n))
    });
    sxy / sxx
}

/// Least-squares slope of `ln y` against `ln x`: the exponent of a power law
/// ([`power_law`]; NaN where it has none).
fn exponent(points: &[(f64, f64)]) -> f64 {
    power_law(points).map_or(f64::NAN, |(_, b)| b)
}

#[cfg(test)]
mod tests {
    use super::{exponent, prefactor};

    #[test]
    fn fits_recover_a_power_law() {
        let pts: Vec<(f64, f64)> = [0.5, 1.0, 1.5].iter().map(|&a| (a, 1.7 * a)).collect();
        assert!((prefactor(&pts, 1.0) - 1.7).abs() < 1e-12);
        assert!((exponent(&pts) - 1.0).abs() < 1e-12);
        let pts: Vec<(f64, f64)> = [3.0, 4.0]
            .iter()
            .map(|&a: &f64| (a, 2.3 * a.powf(2.0 / 3.0)))
            .collect();
        assert!((prefactor(&pts, 2.0 / 3.0) - 2.3).abs() < 1e-12);
        assert!((exponent(&pts) - 2.0 / 3.0).abs() < 1e-12);
    }
}
