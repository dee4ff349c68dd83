//! The assembly phase: every part's element blocks, the contact cones of
//! this rank's boundary nodes, the free bodies' terms and (T6, dynamic) the
//! boundary flux, gathered on rank 0 into one canonical conic program.

use super::remesh::Mesh;
use super::Context;
use crate::assembly::{assemble_elements, PartAssembly, StepParams};
use crate::config::{ElementKind, Mode};
use crate::parallel;
use crate::program::ConicProgram;
use crate::rigid::{assemble_contacts, detect, Contact};
use crate::state::State;
use crate::with_element;
use rayon::prelude::*;

/// The gathered program of one attempt (a Δt and a lagged pressure).
///
/// With several ranks both fields are on rank 0 only (empty elsewhere).
#[derive(Debug, Clone)]
pub struct Assembled {
    /// Contact candidates (canonical order).
    pub contacts: Vec<Contact>,
    /// The gathered program.
    pub program: ConicProgram,
}

/// Assembles the step's program for a step of length `dt` with the lagged
/// mean stress `pressure` (read by pressure-dependent materials).
pub fn assemble(ctx: &Context, state: &State, mesh: &Mesh, dt: f64, pressure: &[f64]) -> Assembled {
    let scene = ctx.scene;
    let params = StepParams {
        dt,
        gravity: scene.gravity,
        inertia: scene.mode == Mode::Dynamic,
    };
    let forms = &ctx.forms;
    let mut assemblies: Vec<PartAssembly> = mesh
        .part_elements
        .par_iter()
        .map(|e| {
            let pressure = |id: u64| pressure[id as usize];
            let plastic = |id: u64| state.particles.plastic_strain[id as usize];
            with_element!(
                scene.mesh.element,
                assemble_elements(e, forms, &params, &pressure, &plastic)
            )
        })
        .collect();
    let rigid = &state.rigid;
    let contacts = detect(&mesh.boundary, rigid, dt);
    assemblies.push(assemble_contacts(&contacts, rigid, dt));
    if ctx.comm.is_root() {
        // Free bodies' own inertia and load terms: once, not once per rank.
        assemblies.push(crate::rigid::assemble_free_bodies(rigid, dt));
    }
    let flux = scene
        .mesh
        .boundary_flux
        .unwrap_or(scene.mode == Mode::Dynamic);
    if scene.mesh.element == ElementKind::T6 && flux {
        let edges: Vec<([u64; 2], [f64; 2])> = mesh
            .boundary
            .iter()
            .filter(|n| !n.key.is_vertex())
            .map(|n| ([n.key.0, n.key.1], n.normal))
            .collect();
        assemblies.push(crate::assembly::assemble_boundary_flux(&edges));
    }
    match parallel::gather(ctx.comm, (contacts, assemblies)) {
        Some(all) => {
            let (mut contacts, mut assemblies) = (Vec::new(), Vec::new());
            for (c, a) in all {
                contacts.extend(c);
                assemblies.extend(a);
            }
            // The program is canonical whatever the order of the blocks;
            // contacts are put in canonical order here.
            contacts.sort_by_key(|c| (c.node, c.body));
            Assembled {
                contacts,
                program: ConicProgram::gather(&assemblies),
            }
        }
        None => Assembled {
            contacts: Vec::new(),
            program: ConicProgram::gather(&[]),
        },
    }
}
