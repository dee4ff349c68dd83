//! Decomposition invariance: the global conic program gathered from P
//! in-process parts is the same bytes as the one from a single part, and so
//! is the solution (docs/design.md §6).

use pfem::config::Scene;
use pfem::solve::solve;
use pfem::state::State;
use pfem::step::{prepare, Assembled, Context, Mesh};
use std::path::Path;

fn scene() -> Scene {
    Scene::load(Path::new("configs/footing_tresca.toml")).unwrap()
}

/// The first step's mesh and program with `parts` in-process parts.
fn prepared(s: &Scene, state: &State, parts: usize) -> (Mesh, Assembled) {
    let ctx = Context::new(s, parts, &pfem::parallel::Serial);
    prepare(&ctx, state, s.time.dt, &state.particles.mean_stress)
}

#[test]
fn program_from_three_parts_is_byte_identical_to_one_part() {
    let s = scene();
    let state = State::new(&s);
    let one = prepared(&s, &state, 1);
    assert!(
        one.1.program.n() > 1000,
        "a real problem: {} unknowns",
        one.1.program.n()
    );
    for parts in [2, 3, 7] {
        let many = prepared(&s, &state, parts);
        assert_eq!(
            one.0.triangles, many.0.triangles,
            "mesh differs for P = {parts}"
        );
        assert!(
            one.1.program.same_bits(&many.1.program),
            "program differs for P = {parts}"
        );
    }
}

#[test]
fn solution_from_three_parts_is_byte_identical_to_one_part() {
    let s = scene();
    let state = State::new(&s);
    let a = solve(
        &prepared(&s, &state, 1).1.program,
        &s.solver,
        &pfem::solve::Units::of(&s),
    )
    .unwrap();
    let b = solve(
        &prepared(&s, &state, 3).1.program,
        &s.solver,
        &pfem::solve::Units::of(&s),
    )
    .unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.x), bits(&b.x));
    assert_eq!(bits(&a.z), bits(&b.z));
    assert_eq!(a.iterations, b.iterations);
}
