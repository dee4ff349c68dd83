//! Indicator, insertion, boundary guard, coarsening and momentum transfer
//! on small clouds.

use super::refine::{guard_boundary, split};
use super::*;
use crate::particles::{ParticleId, Particles};
use std::collections::BTreeMap;

/// The unit square as two triangles, counter-clockwise.
fn square() -> (Vec<[f64; 2]>, Vec<[u64; 3]>) {
    let pos = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    (pos, vec![[0, 1, 2], [0, 2, 3]])
}

#[test]
fn indicator_is_zero_for_uniform_density_and_the_weighted_jump_otherwise() {
    let (pos, tris) = square();
    assert_eq!(indicator(&pos, &tris, &[0.5, 0.5]), vec![0.0, 0.0]);
    // Densities 2 and 0.5 (areas 1/2): jump 1.5 across the diagonal √2,
    // half of it to each side, weighted by √(1/2).
    let eta = indicator(&pos, &tris, &[1.0, 0.25]);
    let want = 0.5 * 1.5 * 2f64.sqrt() * 0.5f64.sqrt();
    for x in eta {
        assert!((x - want).abs() < 1e-15 * want, "{x} vs {want}");
    }
}

/// With the hoop rate a principal rate the measure is Tresca's
/// `Σ|ε̇ᵢ|`, weighed by the ring volume `2π·r̄·A`: a radial squeeze
/// `(ε̇r, ε̇z, ε̇θ) = (−1, 0, 1)` counts 2, where its in-plane rates alone
/// read `γ̇ = 1`; at 30° the rate `(1, 1, 0.5)`, of `Σ|ε̇ᵢ| = 2.5` and
/// `ε̇v = 2.5`, reads `ε̇v/sinφ = 5`.
#[test]
fn axisymmetric_flow_measure_counts_the_hoop_rate_and_the_ring() {
    let pos = vec![[1.0, 0.0], [2.0, 0.0], [1.0, 1.0]];
    let tris = vec![[0, 1, 2]];
    let ring = std::f64::consts::TAU * (4.0 / 3.0) * 0.5;
    let squeeze = flow_measure(
        &pos,
        &tris,
        (&[[-1.0, 0.0, 0.0]], &[[0.0, 1.0, 0.0]]),
        &[0.0],
    );
    assert!((squeeze[0] - 2.0 * ring).abs() < 1e-14, "{squeeze:?}");
    let plane = flow_measure(&pos, &tris, (&[[-1.0, 0.0, 0.0]], &[]), &[0.0]);
    assert_eq!(plane[0], 1.0 * 0.5);
    let s30 = 30f64.to_radians().sin();
    let mc = flow_measure(
        &pos,
        &tris,
        (&[[1.0, 1.0, 0.0]], &[[0.0, 0.5, 0.0]]),
        &[s30],
    );
    assert!((mc[0] - 5.0 * ring).abs() < 1e-13, "{mc:?}");
}

/// The flow measure is the dissipation at unit strength: Tresca's `γ̇`
/// (its rate is isochoric), associated Mohr–Coulomb's `cotφ·ε̇v / cosφ`
/// for any rate its flow admits, and it is as large on cohesionless sand
/// as on cohesive soil of the same φ (the dissipation, `c·cotφ·ε̇v`, is 0
/// there).
#[test]
fn flow_measure_is_the_dissipation_at_unit_strength() {
    let (pos, tris) = square();
    // Simple shear ε̇xy = 1 (γ̇ = 2) in the first triangle, in the second
    // the same with a dilation ε̇v = 2·sin30°·γ̇ = 2 (twice the least the
    // 30° flow admits), one stress point each.
    let rates = [[0.0, 0.0, 1.0], [1.0, 1.0, 1.0]];
    let tresca = flow_measure(&pos, &tris, (&rates, &[]), &[0.0, 0.0]);
    assert_eq!(tresca, vec![2.0 * 0.5, 2.0 * 0.5]);
    let s30 = 30f64.to_radians().sin();
    let mc = flow_measure(&pos, &tris, (&rates, &[]), &[s30, s30]);
    // Isochoric shear is outside the 30° flow; the dilating rate reads
    // ε̇v/sinφ = 4 = D/(c·cosφ) with D = c·cotφ·ε̇v.
    assert_eq!(mc[0], 2.0 * 0.5);
    assert!((mc[1] - 4.0 * 0.5).abs() < 1e-15);
    use crate::scene::Model;
    let m = |c: f64, model: Model| crate::scene::Material {
        name: "m".into(),
        model,
        cohesion: c,
        friction_angle: 30.0,
        dilation_angle: None,
        nonassociated: Default::default(),
        dilatancy_strain: None,
        density: 0.0,
    };
    assert!((mark::flow_sine(&m(0.0, Model::MohrCoulomb)) - s30).abs() < 1e-15);
    assert_eq!(
        mark::flow_sine(&m(0.0, Model::MohrCoulomb)),
        mark::flow_sine(&m(1.0, Model::MohrCoulomb))
    );
    assert_eq!(mark::flow_sine(&m(1.0, Model::Tresca)), 0.0);
}

fn particles(pos: &[[f64; 2]]) -> Particles {
    let mut p = Particles::new();
    for (i, &x) in pos.iter().enumerate() {
        p.push(ParticleId(i as u64), x, [0.0; 2], 0, 1.0);
    }
    p
}

#[test]
fn a_new_particles_yardstick_lies_between_half_its_parents_and_theirs() {
    // Parents of spacing 0.01 at distance `l`: the yardstick of the
    // midpoint in a dynamic scene is l/2 clamped to [0.005, 0.01]; in a
    // quasi-static one it is the parents' 0.01.
    for (l, want) in [(0.01, 0.005), (0.014, 0.007), (0.03, 0.01), (0.004, 0.005)] {
        for (own, want) in [(true, want), (false, 0.01)] {
            let mut p = particles(&[[0.0, 0.0], [l, 0.0]]);
            p.spacing = vec![0.01, 0.01];
            let id = split(&mut p, 0, 1, 1e-4, 0.0, own);
            let got = p.spacing[id as usize];
            assert!(
                (got - want).abs() < 1e-15,
                "l = {l}, own = {own}: {got} vs {want}"
            );
            // No adapted step's final solve has looked at any of them.
            assert_eq!(p.quiet, [true, true, true]);
        }
    }
}

#[test]
fn a_new_particle_near_the_boundary_splits_the_edge_it_encroaches_on() {
    let (mut pos, tris) = square();
    // Inside the circle on the bottom edge as diameter, outside those
    // on its halves.
    pos.push([0.5, 0.1]);
    let mut p = particles(&pos);
    let mut mids = BTreeMap::new();
    assert_eq!(
        guard_boundary(&mut p, &tris, &mut mids, 4, 1e-3, 0.0, false),
        1
    );
    assert_eq!(p.pos[5], [0.5, 0.0]);
    assert_eq!(mids.get(&(0, 1)), Some(&5));
    // Far from every boundary edge: nothing to split.
    let (mut pos, tris) = square();
    pos.push([0.5, 0.5]);
    let mut p = particles(&pos);
    assert_eq!(
        guard_boundary(&mut p, &tris, &mut BTreeMap::new(), 4, 1e-3, 0.0, false),
        0
    );
    assert_eq!(p.len(), 5);
}

#[test]
fn splitting_repeats_on_the_halves_until_none_is_encroached() {
    let (mut pos, tris) = square();
    // 0.05 above the bottom edge at x = 0.3: inside the circles on
    // [0, 1], [0, 0.5], [0.25, 0.5] and [0.25, 0.375] (centre 0.3125,
    // radius 0.0625, distance 0.052), outside those on the halves of
    // the last (radius 0.031, distances 0.053 and 0.066).
    pos.push([0.3, 0.05]);
    let mut p = particles(&pos);
    let mut mids = BTreeMap::new();
    let added = guard_boundary(&mut p, &tris, &mut mids, 4, 1e-3, 0.0, false);
    assert_eq!(added, 4, "{:?}", &p.pos[5..]);
    let want = [[0.5, 0.0], [0.25, 0.0], [0.375, 0.0], [0.3125, 0.0]];
    assert_eq!(&p.pos[5..], &want);
}

/// A 9 × 9 lattice of spacing 0.25 on [0, 2]², two triangles a cell,
/// every particle's nominal spacing `h`.
fn lattice(h: f64) -> (Particles, Vec<[u64; 3]>) {
    let mut pos = Vec::new();
    for j in 0..9 {
        for i in 0..9 {
            pos.push([0.25 * i as f64, 0.25 * j as f64]);
        }
    }
    let mut p = particles(&pos);
    p.spacing.iter_mut().for_each(|s| *s = h);
    let mut tris = Vec::new();
    for j in 0..8u64 {
        for i in 0..8u64 {
            let a = 9 * j + i;
            tris.push([a, a + 1, a + 10]);
            tris.push([a, a + 10, a + 9]);
        }
    }
    (p, tris)
}

/// An indicator on `tris` under which the elements left of x = 0.5 are
/// active and the rest quiet.
fn left_active(p: &Particles, tris: &[[u64; 3]]) -> Vec<f64> {
    tris.iter()
        .map(|t| {
            if p.pos[t[0] as usize][0] < 0.5 {
                1.0
            } else {
                0.0
            }
        })
        .collect()
}

#[test]
fn coarsening_thins_quiet_over_resolved_interior_particles_only() {
    let (mut p, tris) = lattice(1.0);
    let before = p.pos.clone();
    let eta = left_active(&p, &tris);
    let removed = coarsen(&mut p, &tris, &eta, 0)
        .iter()
        .filter(|&&k| !k)
        .count();
    assert!(removed > 0);
    assert_eq!(p.len(), 81 - removed);
    assert!(p.id.iter().enumerate().all(|(k, id)| id.0 == k as u64));
    let gone: Vec<[f64; 2]> = before
        .iter()
        .filter(|x| !p.pos.contains(x))
        .copied()
        .collect();
    assert_eq!(gone.len(), removed);
    for g in &gone {
        // Interior, and no element round it active (x ≥ 0.75).
        assert!(
            g[0] >= 0.75 && g[0] < 2.0 && g[1] > 0.0 && g[1] < 2.0,
            "{g:?}"
        );
    }
    // No two removed particles were neighbours (edges of the lattice
    // and its diagonals).
    for a in &gone {
        for b in &gone {
            let (dx, dy) = ((a[0] - b[0]).abs(), (a[1] - b[1]).abs());
            assert!(a == b || dx > 0.3 || dy > 0.3, "{a:?} and {b:?}");
        }
    }
}

#[test]
fn coarsening_keeps_what_the_last_adapted_step_found_active() {
    // This solve: everything quiet but one corner element. The last
    // adapted step found the right half active (its particles not quiet).
    let (mut p, tris) = lattice(1.0);
    let before = p.pos.clone();
    let eta: Vec<f64> = (0..tris.len())
        .map(|e| if e == 0 { 1.0 } else { 0.0 })
        .collect();
    let quiet_now = coarsen::quiet(p.len(), &tris, &eta);
    assert_eq!(quiet_now.iter().filter(|&&q| !q).count(), 3);
    for (q, x) in p.quiet.iter_mut().zip(&before) {
        *q = x[0] < 1.0;
    }
    let keep = coarsen(&mut p, &tris, &eta, 0);
    let gone: Vec<[f64; 2]> = before
        .iter()
        .zip(&keep)
        .filter(|(_, &k)| !k)
        .map(|(x, _)| *x)
        .collect();
    assert!(!gone.is_empty());
    // Only where both looks found the mechanism gone.
    assert!(gone.iter().all(|g| g[0] < 1.0), "{gone:?}");
    // With both looks quiet the right half thins as well.
    let (mut q, tris) = lattice(1.0);
    let keep = coarsen(&mut q, &tris, &eta, 0);
    assert!(before.iter().zip(&keep).any(|(x, &k)| !k && x[0] > 1.0));
}

#[test]
fn coarsening_leaves_the_particles_already_judged() {
    let (p, tris) = lattice(1.0);
    let eta = left_active(&p, &tris);
    let unjudged = coarsen(&mut p.clone(), &tris, &eta, 0);
    let judged = 45;
    // Without the guard some of the first 45 would go.
    assert!(unjudged[..judged].iter().any(|&k| !k));
    let mut q = p.clone();
    let keep = coarsen(&mut q, &tris, &eta, judged);
    assert!(keep[..judged].iter().all(|&k| k));
    // Removal runs newest first, so beyond them it decides as before.
    assert_eq!(keep[judged..], unjudged[judged..]);
    assert!(keep[judged..].iter().any(|&k| !k));
    assert_eq!(q.len(), keep.iter().filter(|&&k| k).count());
    // All judged: nothing goes.
    let mut r = p.clone();
    assert!(coarsen(&mut r, &tris, &eta, p.len()).iter().all(|&k| k));
}

#[test]
fn coarsening_keeps_a_cloud_at_its_nominal_spacing() {
    let (mut p, tris) = lattice(0.25);
    let eta = vec![0.0; tris.len() - 1]
        .into_iter()
        .chain([1.0])
        .collect::<Vec<_>>();
    assert!(coarsen(&mut p, &tris, &eta, 0).iter().all(|&k| k));
    assert_eq!(p.len(), 81);
}

#[test]
fn lumped_masses_share_each_triangle_in_thirds() {
    let (p, tris) = lattice(1.0);
    let mass = lumped_masses(&p, &tris, &[2.0]);
    let total: f64 = mass.iter().sum();
    assert!((total - 2.0 * 4.0).abs() < 1e-14, "{total}");
    // An interior vertex of this lattice is in six triangles of area 1/32.
    assert!((mass[40] - 2.0 * 6.0 / 32.0 / 3.0).abs() < 1e-15);
    // A corner with one triangle, one with two.
    assert!((mass[0] - 2.0 * 2.0 / 32.0 / 3.0).abs() < 1e-15);
    assert!((mass[8] - 2.0 / 32.0 / 3.0).abs() < 1e-15);
}

#[test]
fn removal_keeps_the_momentum_and_moves_only_the_neighbours() {
    let (mut p, tris) = lattice(1.0);
    for (v, x) in p.vel.iter_mut().zip(&p.pos) {
        *v = [(3.0 * x[0]).sin() + x[1].powi(3), x[0] * (2.0 * x[1]).cos()];
    }
    let mass = lumped_masses(&p, &tris, &[2.0]);
    let target = momentum(&p, &mass, 1);
    // Remove the particle at (1, 1) and fill its hexagon with a fan
    // from its right neighbour.
    let gone = 40u64;
    let mut new_tris: Vec<[u64; 3]> = tris
        .iter()
        .filter(|t| !t.contains(&gone))
        .copied()
        .collect();
    new_tris.extend([[41, 50, 49], [41, 49, 39], [41, 39, 30], [41, 30, 31]]);
    let renumber = |i: u64| if i > gone { i - 1 } else { i };
    let new_tris: Vec<[u64; 3]> = new_tris.iter().map(|t| t.map(renumber)).collect();
    let keep: Vec<bool> = (0..81).map(|i| i != gone).collect();
    p.retain_renumbered(&keep);
    let before: Vec<f64> = mass
        .iter()
        .zip(&keep)
        .filter_map(|(&m, &k)| k.then_some(m))
        .collect();
    let after = lumped_masses(&p, &new_tris, &[2.0]);
    let lost = momentum(&p, &after, 1)[0];
    let deficit = [lost[0] - target[0][0], lost[1] - target[0][1]];
    assert!(
        deficit[0].hypot(deficit[1]) > 1e-4,
        "nothing to restore: {deficit:?}"
    );
    let vel = p.vel.clone();
    restore_momentum(&mut p, &before, &after, &target);
    let now = momentum(&p, &after, 1)[0];
    for c in 0..2 {
        assert!(
            (now[c] - target[0][c]).abs() < 1e-14,
            "{now:?} vs {target:?}"
        );
    }
    // Only the six neighbours of the removed particle moved.
    let neighbours = [39, 41, 30, 31, 49, 50].map(|i| renumber(i) as usize);
    for (i, (a, b)) in vel.iter().zip(&p.vel).enumerate() {
        assert_eq!(a != b, neighbours.contains(&i), "particle {i}");
    }
}
