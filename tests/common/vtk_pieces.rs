//! A small mesh written as two VTK pieces and the `.pvtu` naming them, for
//! the structure checks of tests/integration/output_vtk.rs and for VTK's own
//! parallel reader in tests/mpi_ranks.rs (where python's vtk is installed).

use pfem::output::{write_mesh_vtu, write_pvtu, Field, GHOST_TYPE};
use std::path::{Path, PathBuf};

/// A 4 × 3 lattice of points on [0, 3] × [0.1, 1.1] and its 12 triangles
/// (2 per cell).
pub fn grid() -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let (nx, ny) = (4u32, 3u32);
    let points = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| [f64::from(i), 0.5 * f64::from(j) + 0.1]))
        .collect();
    let mut tris = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let a = j * nx + i;
            tris.push([a, a + 1, a + nx + 1]);
            tris.push([a, a + nx + 1, a + nx]);
        }
    }
    (points, tris)
}

/// Writes `grid()` into `dir` as `piece_0.vtu` and `piece_1.vtu` plus
/// `all.pvtu`: piece k holds triangles 6k … 6k + 5 and their points, and
/// owns the points of rows ≤ k (ids < 8 for piece 0); every point carries
/// its global `id` and `vtkGhostType` (1 where the other piece owns it).
/// Returns the `.pvtu` path.
pub fn write_two_pieces(dir: &Path) -> PathBuf {
    let (points, tris) = grid();
    let owner = |i: u32| if i < 8 { 0 } else { 1 };
    let pvtu = dir.join("all.pvtu");
    let mut names: Vec<String> = Vec::new();
    for k in 0..2u32 {
        let mine: Vec<[u32; 3]> = tris[(6 * k as usize)..(6 * k as usize + 6)].to_vec();
        let mut used: Vec<u32> = mine.iter().flatten().copied().collect();
        used.extend((0..points.len() as u32).filter(|&i| owner(i) == k));
        used.sort_unstable();
        used.dedup();
        let local = |g: u32| used.binary_search(&g).unwrap() as u32;
        let pts: Vec<[f64; 2]> = used.iter().map(|&g| points[g as usize]).collect();
        let cells: Vec<[u32; 3]> = mine.iter().map(|t| t.map(local)).collect();
        let ghost: Vec<f64> = used
            .iter()
            .map(|&g| if owner(g) == k { 0.0 } else { 1.0 })
            .collect();
        let id: Vec<f64> = used.iter().map(|&g| f64::from(g)).collect();
        let fields = [
            Field {
                name: "id",
                components: 1,
                data: &id,
            },
            Field {
                name: GHOST_TYPE,
                components: 1,
                data: &ghost,
            },
        ];
        let name = format!("piece_{k}.vtu");
        write_mesh_vtu(&dir.join(&name), &pts, &cells, &fields, &[], false).unwrap();
        names.push(name);
        if k == 1 {
            // The pvtu declares the arrays, not their values.
            write_pvtu(&pvtu, &names, &fields, &[]).unwrap();
        }
    }
    pvtu
}
