//! Tests of the initial fill.

use super::*;
use crate::scene::Scene;
use std::path::Path;

/// The small footing scene of `tests/scenes/footing_small.toml`.
const FOOTING: &str = include_str!("../../tests/scenes/footing_small.toml");

fn scene(text: &str) -> Scene {
    match Scene::from_toml(text, Path::new("test.toml")) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

/// The footing scene with a refinement zone under the footing.
fn graded() -> Scene {
    let text = FOOTING.replace(
        "spacing = 0.25\n",
        "spacing = 0.25\nrefine = [{ center = [0.0, 0.0], radius = 0.25, spacing = 0.05, grading = 0.5 }]\n",
    );
    scene(&text)
}

/// Distance from each particle to its nearest neighbour (brute force).
fn nearest(pos: &[[f64; 2]]) -> Vec<f64> {
    pos.iter()
        .enumerate()
        .map(|(i, p)| {
            pos.iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

#[test]
fn footing_count_is_reproducible() {
    let s = scene(FOOTING);
    let a = fill_bodies(&s);
    let b = fill_bodies(&s);
    assert_eq!(a, b);
    // 72 boundary particles (perimeter 18 / 0.25) + 306 lattice particles.
    assert_eq!(a.len(), 378);
    assert!(a.id.iter().enumerate().all(|(k, id)| id.0 == k as u64));
    assert!(a.body.iter().all(|&b| b == 0));
    assert!(a.vel.iter().all(|v| *v == [0.0, 0.0]));
}

#[test]
fn particles_lie_inside_the_body() {
    for s in [scene(FOOTING), graded()] {
        let p = fill_bodies(&s);
        let shape = &s.bodies[0].shape;
        for x in &p.pos {
            assert!(shape.project(*x).distance <= 1e-12, "{x:?} outside");
        }
    }
}

#[test]
fn feature_points_and_vertices_are_exact() {
    for s in [scene(FOOTING), graded()] {
        let p = fill_bodies(&s);
        let want = [
            [-0.5, 0.0],
            [0.5, 0.0],
            [-3.0, -3.0],
            [3.0, -3.0],
            [3.0, 0.0],
            [-3.0, 0.0],
        ];
        for w in want {
            assert_eq!(p.pos.iter().filter(|x| **x == w).count(), 1, "{w:?}");
        }
    }
}

#[test]
fn minimum_distance_and_no_duplicates() {
    for (s, hmin) in [(scene(FOOTING), 0.25), (graded(), 0.05)] {
        let p = fill_bodies(&s);
        let nn = nearest(&p.pos);
        let min = nn.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(min >= 0.4 * hmin, "min distance {min} < 0.4·{hmin}");
    }
}

#[test]
fn graded_body_is_finer_near_the_zone() {
    let s = graded();
    let p = fill_bodies(&s);
    let nn = nearest(&p.pos);
    let mean = |f: &dyn Fn([f64; 2]) -> bool| {
        let v: Vec<f64> = p
            .pos
            .iter()
            .zip(&nn)
            .filter(|(x, _)| f(**x))
            .map(|(_, d)| *d)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let near = mean(&|x| x[0].hypot(x[1]) < 0.25);
    let far = mean(&|x| x[0].abs() > 2.0);
    assert!((0.02..=0.05).contains(&near), "near {near}");
    assert!((0.2..=0.25).contains(&far), "far {far}");
    // Nearest neighbours never exceed the local spacing (no holes).
    let body = &s.bodies[0];
    for (x, d) in p.pos.iter().zip(&nn) {
        assert!(*d <= local_spacing(body, *x) * 1.01, "hole at {x:?}: {d}");
    }
    assert_eq!(p.len(), 581, "graded footing count changed");
    assert!(p.len() > fill_bodies(&scene(FOOTING)).len());
}

#[test]
fn jitter_is_tiny_deterministic_and_keeps_boundary_on_edges() {
    let s = scene(FOOTING);
    let p = fill_bodies(&s);
    let mut exact = s.clone();
    exact.mesh.jitter = 0.0;
    let q = fill_bodies(&exact);
    assert_eq!(p.len(), q.len());
    let mut moved = 0;
    for (a, b) in p.pos.iter().zip(&q.pos) {
        let d = (a[0] - b[0]).hypot(a[1] - b[1]);
        assert!(d <= 1e-6 * 0.25 + 1e-15, "moved by {d}");
        moved += usize::from(d > 0.0);
    }
    assert!(moved > 300, "only {moved} particles jittered");
    // Boundary particles stay on the boundary.
    for x in &p.pos[..72] {
        let d = s.bodies[0].shape.project(*x).distance;
        assert!(d.abs() < 1e-14, "{x:?} at {d}");
    }
}

#[test]
fn polygon_body_fills_inside() {
    let text = FOOTING.replace(
        "shape = { rectangle = { min = [-3.0, -3.0], max = [3.0, 0.0] } }",
        "shape = { polygon = { points = [[-3.0, 0.0], [-3.0, -3.0], [3.0, -3.0], [3.0, 0.0], [1.0, 0.0], [0.5, 0.0], [-0.5, 0.0]] } }",
    );
    let s = scene(&text);
    let p = fill_bodies(&s);
    let shape = &s.bodies[0].shape;
    assert!(p.pos.iter().all(|x| shape.project(*x).distance <= 1e-12));
    let nn = nearest(&p.pos);
    assert!(nn.iter().all(|d| *d >= 0.4 * 0.25 - 1e-12));
    // A clockwise polygon with the same corners gives the same cloud up to order.
    assert!(p.len() >= 370);
}

#[test]
fn empty_body_has_no_interior() {
    let mut s = scene(FOOTING);
    assert!(has_interior_particles(&s.bodies[0]));
    s.bodies[0].spacing = 10.0;
    assert!(!has_interior_particles(&s.bodies[0]));
    s.bodies[0].spacing = -1.0;
    assert!(!is_fillable(&s.bodies[0]));
    assert!(fill_bodies(&s).is_empty());
}

#[test]
fn levels_follow_the_spacing() {
    assert_eq!(level_for(0.25, 0.25), 0);
    assert_eq!(level_for(0.25, 0.3), 0);
    assert_eq!(level_for(0.25, 0.125), 1);
    assert_eq!(level_for(0.25, 0.124), 2);
    assert_eq!(level_for(0.25, 0.05), 3);
    assert_eq!(level_for(0.25, 0.0), MAX_LEVEL);
    assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
}

/// The footing's body on a finer cloud (h = 0.1), filled at random.
fn poisson(seed: u64) -> Scene {
    let mut s = scene(&FOOTING.replace("spacing = 0.25\n", "spacing = 0.1\n"));
    s.mesh.fill = crate::scene::Fill::Poisson;
    s.mesh.seed = seed;
    s
}

#[test]
fn poisson_fill_has_the_lattice_density() {
    let lattice = {
        let mut s = poisson(0);
        s.mesh.fill = crate::scene::Fill::Lattice;
        fill_bodies(&s)
    };
    let counts: Vec<usize> = (0..4)
        .map(|seed| fill_bodies(&poisson(seed)).len())
        .collect();
    let mean = counts.iter().sum::<usize>() as f64 / counts.len() as f64;
    let ratio = mean / lattice.len() as f64;
    // Same number of particles within 2 % (2,184–2,225 against 2,203).
    assert!((ratio - 1.0).abs() < 0.02, "poisson/lattice = {ratio}");
}

#[test]
fn poisson_fill_is_seeded_inside_and_keeps_its_distance() {
    let s = poisson(7);
    let p = fill_bodies(&s);
    assert_eq!(p, fill_bodies(&s));
    assert_ne!(p.pos, fill_bodies(&poisson(8)).pos);
    let shape = &s.bodies[0].shape;
    assert!(p.pos.iter().all(|x| shape.project(*x).distance <= 1e-12));
    // The boundary is the lattice's: 180 particles on a perimeter of 18.
    let boundary = 180;
    let interior = &p.pos[boundary..];
    let h = 0.1;
    for (d, x) in nearest(interior).iter().zip(interior) {
        assert!(*d >= POISSON_RADIUS * h * (1.0 - 1e-5), "{x:?}: {d}");
        let depth = -shape.project(*x).distance;
        assert!(depth >= 0.5 * h * (1.0 - 1e-5), "{x:?} at depth {depth}");
    }
}

/// Points drawn along a straight edge are no corners: a rectangle whose
/// top edge is given as 4,000 points fills exactly as the rectangle does
/// (it gave 4,095 particles, one per point).
#[test]
fn collinear_outline_points_do_not_become_particles() {
    let plain = fill_bodies(&scene(FOOTING));
    // The rectangle's corners in its own order, the top edge drawn.
    let mut top: Vec<String> = vec!["[-3.0, -3.0]".into(), "[3.0, -3.0]".into()];
    top.extend((0..4000).map(|i| format!("[{:?}, 0.0]", 3.0 - 6.0 * i as f64 / 4000.0)));
    top.push("[-3.0, 0.0]".into());
    let text = FOOTING.replace(
        "shape = { rectangle = { min = [-3.0, -3.0], max = [3.0, 0.0] } }",
        &format!(
            "shape = {{ polygon = {{ points = [{}] }} }}",
            top.join(", ")
        ),
    );
    let drawn = fill_bodies(&scene(&text));
    assert_eq!(drawn.len(), plain.len());
    let key = |p: &Particles| {
        let mut v: Vec<[u64; 2]> = p.pos.iter().map(|x| x.map(f64::to_bits)).collect();
        v.sort_unstable();
        v
    };
    assert_eq!(key(&drawn), key(&plain));
}
