//! `pfem::output`'s VTK files read back by vtkio and by meshio, an
//! independent reader, through `scripts/read_vtk.py`: linear and quadratic
//! meshes, rigid outlines, parallel pieces; errors that write nothing; the
//! atomic replacement of a file.

use crate::common::fresh_dir;
use crate::common::vtk_pieces::{grid, write_two_pieces};
use pfem::output::*;
use std::path::{Path, PathBuf};
use std::process::Command;
use vtkio::model::{
    Attribute, CellType, DataSet, Piece, UnstructuredGridPiece, VertexNumbers, Vtk,
};

/// A fresh, empty directory for one test.
pub fn test_dir(name: &str) -> PathBuf {
    let dir = fresh_dir("output", name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn only_piece(vtk: Vtk) -> UnstructuredGridPiece {
    match vtk.data {
        DataSet::UnstructuredGrid { mut pieces, .. } => {
            assert_eq!(pieces.len(), 1);
            match pieces.remove(0) {
                Piece::Inline(p) => *p,
                other => panic!("expected an inline piece, got {other:?}"),
            }
        }
        other => panic!("expected an unstructured grid, got {other:?}"),
    }
}

fn array(attrs: &[Attribute], name: &str) -> (usize, Vec<f64>) {
    let a = attrs
        .iter()
        .find_map(|a| match a {
            Attribute::DataArray(d) if d.name == name => Some(d.clone()),
            _ => None,
        })
        .unwrap_or_else(|| panic!("array `{name}` missing"));
    (
        a.elem.num_comp() as usize,
        a.data.into_vec::<f64>().unwrap(),
    )
}

/// Reads `file` with meshio, an independent VTK reader, through
/// `scripts/read_vtk.py`: it must find `points` points, `cells` cells and
/// every one of `fields`. meshio is required (scripts/setup.sh installs it):
/// without it the test fails rather than skip the independent read.
fn check_with_meshio(file: &Path, points: usize, cells: usize, fields: &[&str]) {
    let meshio = Command::new("python3")
        .args(["-c", "import meshio"])
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        meshio,
        "python3 cannot import meshio, the independent reader of {}: run scripts/setup.sh",
        file.display()
    );
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/read_vtk.py");
    let mut cmd = Command::new("python3");
    cmd.arg(script).arg(file).args([
        "--points",
        &points.to_string(),
        "--cells",
        &cells.to_string(),
    ]);
    for f in fields {
        cmd.args(["--field", f]);
    }
    let out = cmd.output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    eprintln!("{stdout}{stderr}");
    assert!(
        out.status.success(),
        "read_vtk.py failed on {}:\n{stdout}{stderr}",
        file.display()
    );
    assert!(
        stdout.contains("read with meshio"),
        "read_vtk.py did not use meshio:\n{stdout}"
    );
}

/// No `*.tmp` file is left in `dir`.
pub fn no_tmp_left(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(
            !name.contains(".tmp"),
            "temporary file {name} left in {}",
            dir.display()
        );
    }
}

#[test]
fn linear_mesh_round_trips_through_vtkio_and_meshio() {
    let dir = test_dir("linear");
    let (points, tris) = grid();
    let velocity: Vec<f64> = points.iter().flat_map(|p| [p[1], -p[0] / 3.0]).collect();
    let stress: Vec<f64> = (0..tris.len())
        .flat_map(|c| [c as f64, -(c as f64) * 0.1, 1.0 / (c as f64 + 3.0)])
        .collect();
    let body: Vec<f64> = (0..tris.len()).map(|c| (c % 2) as f64).collect();
    let pf = [Field {
        name: "velocity",
        components: 2,
        data: &velocity,
    }];
    let cf = [
        Field {
            name: "stress",
            components: 3,
            data: &stress,
        },
        Field {
            name: "body",
            components: 1,
            data: &body,
        },
    ];
    let mut series = Series::new();
    for (k, compress) in [false, true].into_iter().enumerate() {
        let name = format!("particles_{k:05}.vtu");
        let path = dir.join(&name);
        write_mesh_vtu(&path, &points, &tris, &pf, &cf, compress).unwrap();
        series.push(0.25 * k as f64, name);

        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("UnstructuredGrid"));
        assert_eq!(text.contains("vtkZLibDataCompressor"), compress);

        let piece = only_piece(Vtk::import(&path).unwrap());
        assert_eq!(piece.num_points(), 12);
        assert_eq!(piece.cells.num_cells(), 12);
        assert!(piece.cells.types.iter().all(|&t| t == CellType::Triangle));
        match &piece.cells.cell_verts {
            VertexNumbers::XML {
                connectivity,
                offsets,
            } => {
                let expect: Vec<u64> = tris.iter().flatten().map(|&i| u64::from(i)).collect();
                assert_eq!(connectivity, &expect);
                assert_eq!(offsets, &(1..=12).map(|c| 3 * c).collect::<Vec<u64>>());
            }
            other => panic!("expected XML vertex numbers, got {other:?}"),
        }
        let coords = piece.points.clone().into_vec::<f64>().unwrap();
        let expect: Vec<f64> = points.iter().flat_map(|p| [p[0], p[1], 0.0]).collect();
        assert_eq!(coords, expect);
        assert_eq!(array(&piece.data.point, "velocity"), (2, velocity.clone()));
        assert_eq!(array(&piece.data.cell, "stress"), (3, stress.clone()));
        assert_eq!(array(&piece.data.cell, "body"), (1, body.clone()));

        check_with_meshio(&path, 12, 12, &["velocity", "stress", "body"]);
    }
    let pvd = dir.join("series.pvd");
    series.write(&pvd).unwrap();
    let text = std::fs::read_to_string(&pvd).unwrap();
    assert_eq!(
        text,
        "<?xml version=\"1.0\"?>\n\
         <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  \
         <Collection>\n    \
         <DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"particles_00000.vtu\"/>\n    \
         <DataSet timestep=\"0.25\" group=\"\" part=\"0\" file=\"particles_00001.vtu\"/>\n  \
         </Collection>\n</VTKFile>\n"
    );
    for e in series.entries() {
        assert!(dir.join(&e.file).is_file());
    }
    no_tmp_left(&dir);
}

#[test]
fn quadratic_mesh_round_trips() {
    let dir = test_dir("quadratic");
    // Two T6 on the unit square: vertices 0..4, midsides after.
    let points = [
        [0.0, 0.0],
        [1.0, 0.0],
        [1.0, 1.0],
        [0.0, 1.0], // vertices
        [0.5, 0.0],
        [1.0, 0.5],
        [0.5, 0.5],
        [0.5, 1.0],
        [0.0, 0.5], // midsides
    ];
    let tri6 = [[0, 1, 2, 4, 5, 6], [0, 2, 3, 6, 7, 8]];
    let speed: Vec<f64> = points.iter().map(|p| p[0] + 2.0 * p[1]).collect();
    let path = dir.join("t6.vtu");
    write_quadratic_vtu(
        &path,
        &points,
        &tri6,
        &[Field {
            name: "speed",
            components: 1,
            data: &speed,
        }],
        &[],
        true,
    )
    .unwrap();
    let piece = only_piece(Vtk::import(&path).unwrap());
    assert_eq!(piece.num_points(), 9);
    assert_eq!(piece.cells.types, vec![CellType::QuadraticTriangle; 2]);
    assert_eq!(array(&piece.data.point, "speed"), (1, speed));
    check_with_meshio(&path, 9, 2, &["speed"]);
    no_tmp_left(&dir);
}

#[test]
fn rigid_outlines_are_polygons() {
    let dir = test_dir("polygons");
    let outlines = vec![
        vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.2], [0.0, 0.2]],
        vec![[2.0, 0.0], [3.0, 0.0], [2.5, 1.0], [2.0, 0.0]], // explicit closing vertex
    ];
    let force = [0.0, -1.0, 0.5, -2.0];
    let path = dir.join("bodies.vtu");
    write_polylines_vtu(
        &path,
        &outlines,
        &[Field {
            name: "force",
            components: 2,
            data: &force,
        }],
    )
    .unwrap();
    let piece = only_piece(Vtk::import(&path).unwrap());
    assert_eq!(piece.num_points(), 7);
    assert_eq!(piece.cells.types, vec![CellType::Polygon; 2]);
    match &piece.cells.cell_verts {
        VertexNumbers::XML { offsets, .. } => assert_eq!(offsets, &[4, 7]),
        other => panic!("{other:?}"),
    }
    assert_eq!(array(&piece.data.cell, "force"), (2, force.to_vec()));
    // Cell ids are VTK's signed Int64 (vtkio writes UInt64; meshio 5.3 fails
    // on UInt64 polygon offsets): see `signed_ids` in src/output/vtk.rs.
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("<DataArray type=\"Int64\" Name=\"connectivity\""));
    assert!(text.contains("<DataArray type=\"Int64\" Name=\"offsets\""));
    assert!(!text.contains("<DataArray type=\"UInt64\""), "{text}");
    check_with_meshio(&path, 7, 2, &["force"]);

    let bad = vec![vec![[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]];
    let err = write_polylines_vtu(&dir.join("bad.vtu"), &bad, &[]).unwrap_err();
    assert!(matches!(err, OutputError::InvalidData { .. }), "{err}");
    no_tmp_left(&dir);
}

#[test]
fn mismatched_field_length_is_an_error_and_writes_nothing() {
    let dir = test_dir("mismatch");
    let (points, tris) = grid();
    let short = vec![0.0; 2 * points.len() - 1];
    let path = dir.join("bad.vtu");
    let err = write_mesh_vtu(
        &path,
        &points,
        &tris,
        &[Field {
            name: "velocity",
            components: 2,
            data: &short,
        }],
        &[],
        false,
    )
    .unwrap_err();
    match &err {
        OutputError::FieldLength {
            path: p,
            name,
            expected,
            found,
            location,
            ..
        } => {
            assert_eq!(p, &path);
            assert_eq!(name, "velocity");
            assert_eq!((*expected, *found, *location), (24, 23, "points"));
        }
        other => panic!("expected FieldLength, got {other:?}"),
    }
    assert!(err.to_string().contains("bad.vtu"), "{err}");
    let cell_data = vec![0.0; tris.len() + 1];
    let err = write_mesh_vtu(
        &path,
        &points,
        &tris,
        &[],
        &[Field {
            name: "body",
            components: 1,
            data: &cell_data,
        }],
        false,
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            OutputError::FieldLength {
                location: "cells",
                ..
            }
        ),
        "{err}"
    );
    let err = write_mesh_vtu(&path, &points, &[[0, 1, 12]], &[], &[], false).unwrap_err();
    assert!(
        matches!(
            err,
            OutputError::PointIndex {
                cell: 0,
                index: 12,
                points: 12,
                ..
            }
        ),
        "{err}"
    );
    let v = vec![0.0; points.len()];
    let twice = [
        Field {
            name: "a",
            components: 1,
            data: &v,
        },
        Field {
            name: "a",
            components: 1,
            data: &v,
        },
    ];
    let err = write_mesh_vtu(&path, &points, &tris, &twice, &[], false).unwrap_err();
    assert!(matches!(err, OutputError::InvalidData { .. }), "{err}");
    assert!(!path.exists());
    no_tmp_left(&dir);
}

/// Files are replaced atomically through a temporary sibling: the new content
/// replaces the old, and a write that fails — before the temporary file
/// (invalid data), or after it, when the rename onto the target fails —
/// leaves what was there and no temporary behind.
#[test]
fn atomic_write_replaces_and_leaves_no_tmp() {
    let dir = test_dir("atomic");
    let (points, tris) = grid();
    let path = dir.join("mesh.vtu");
    std::fs::write(&path, "old").unwrap();
    write_mesh_vtu(&path, &points, &tris, &[], &[], false).unwrap();
    assert!(std::fs::read_to_string(&path)
        .unwrap()
        .contains("UnstructuredGrid"));
    let json = dir.join("summary.json");
    write_json_atomic(&json, &serde_json::json!({"a": 1})).unwrap();
    write_json_atomic(&json, &serde_json::json!({"a": 2})).unwrap();
    assert!(std::fs::read_to_string(&json).unwrap().contains('2'));
    // Invalid data over an existing file: the old file is untouched.
    let before = std::fs::read(&path).unwrap();
    let err = write_mesh_vtu(&path, &points, &[[0, 1, 12]], &[], &[], false).unwrap_err();
    assert!(matches!(err, OutputError::PointIndex { .. }), "{err}");
    assert_eq!(
        std::fs::read(&path).unwrap(),
        before,
        "the old file changed"
    );
    // The temporary is written, but the rename fails: a directory is in the
    // way. The temporary is removed and the directory left as it was.
    let blocked = dir.join("blocked.vtu");
    std::fs::create_dir_all(blocked.join("in_the_way")).unwrap();
    let err = write_mesh_vtu(&blocked, &points, &tris, &[], &[], false).unwrap_err();
    assert!(matches!(err, OutputError::Io { .. }), "{err}");
    assert!(blocked.join("in_the_way").is_dir());
    no_tmp_left(&dir);
    // The temporary cannot be created: an I/O error, nothing written.
    let missing = dir.join("no_such_dir").join("x.vtu");
    let err = write_mesh_vtu(&missing, &points, &tris, &[], &[], false).unwrap_err();
    assert!(matches!(err, OutputError::Io { .. }), "{err}");
    assert!(!dir.join("no_such_dir").exists());
    no_tmp_left(&dir);
}

/// A mesh split in two pieces plus the `.pvtu` naming them
/// (tests/common/vtk_pieces.rs): each piece holds its triangles and their
/// points, points owned by the other piece marked `vtkGhostType = 1`,
/// written as UInt8, and the `.pvtu` names both pieces and declares the
/// arrays. VTK's own parallel reader assembles the same pieces with every
/// point owned once in tests/mpi_ranks.rs, where python's vtk is installed.
#[test]
fn parallel_pieces_and_pvtu() {
    let dir = test_dir("pvtu");
    let pvtu = write_two_pieces(&dir);
    for name in ["piece_0.vtu", "piece_1.vtu"] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(
            text.contains("<DataArray type=\"UInt8\" Name=\"vtkGhostType\""),
            "ghost array type in {name}"
        );
        let piece = only_piece(Vtk::import(dir.join(name)).unwrap());
        let ghost: Vec<u8> = piece
            .data
            .point
            .iter()
            .find_map(|a| match a {
                Attribute::DataArray(d) if d.name == GHOST_TYPE => d.data.clone().into_vec(),
                _ => None,
            })
            .expect("a UInt8 vtkGhostType array");
        let (_, id) = array(&piece.data.point, "id");
        // Piece 0 owns the points of ids below 8, piece 1 the others.
        let first = name == "piece_0.vtu";
        for (g, i) in ghost.iter().zip(&id) {
            let owned_here = (*i < 8.0) == first;
            assert_eq!(*g, u8::from(!owned_here), "{name}: point {i}");
        }
    }
    let text = std::fs::read_to_string(&pvtu).unwrap();
    assert!(text.contains("type=\"PUnstructuredGrid\""));
    assert!(text.contains("<Piece Source=\"piece_0.vtu\"/>"));
    assert!(text.contains("<Piece Source=\"piece_1.vtu\"/>"));
    assert!(text.contains("<PDataArray type=\"UInt8\" Name=\"vtkGhostType\""));
    // Byte for byte the layout of the hand-written XML it replaced.
    assert_eq!(
        text,
        "<?xml version=\"1.0\"?>\n\
         <VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n  \
         <PUnstructuredGrid GhostLevel=\"0\">\n    \
         <PPointData>\n      \
         <PDataArray type=\"Float64\" Name=\"id\" NumberOfComponents=\"1\"/>\n      \
         <PDataArray type=\"UInt8\" Name=\"vtkGhostType\" NumberOfComponents=\"1\"/>\n    \
         </PPointData>\n    \
         <PCellData>\n    \
         </PCellData>\n    \
         <PPoints>\n      \
         <PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n    \
         </PPoints>\n    \
         <Piece Source=\"piece_0.vtu\"/>\n    \
         <Piece Source=\"piece_1.vtu\"/>\n  \
         </PUnstructuredGrid>\n\
         </VTKFile>\n"
    );
    // Piece and field names are escaped as XML attribute values.
    let odd = Field {
        name: "a<b>",
        components: 1,
        data: &[],
    };
    write_pvtu(&dir.join("odd.pvtu"), &["x&y\".vtu".into()], &[odd], &[]).unwrap();
    let odd = std::fs::read_to_string(dir.join("odd.pvtu")).unwrap();
    assert!(
        odd.contains("<Piece Source=\"x&amp;y&quot;.vtu\"/>"),
        "{odd}"
    );
    assert!(odd.contains("Name=\"a&lt;b&gt;\""), "{odd}");
    assert!(write_pvtu(&dir.join("none.pvtu"), &[], &[], &[]).is_err());
    no_tmp_left(&dir);
}
