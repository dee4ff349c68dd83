//! Integration tests for `pfem::output`: VTK files re-read by vtkio and (when
//! installed) by meshio through `scripts/read_vtk.py`; `.pvd`, CSV, JSON and
//! chart files checked byte for byte or value for value.

use pfem::output::*;
use pfem::record::{BodyRecord, EnergyRecord, StepRecord};
use std::path::{Path, PathBuf};
use std::process::Command;
use vtkio::model::{
    Attribute, CellType, DataSet, Piece, UnstructuredGridPiece, VertexNumbers, Vtk,
};

/// A fresh, empty directory for one test.
fn test_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("output_vtk")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A 4 × 3 lattice of points on [0, 3] × [0, 2] and its 12 triangles
/// (2 per unit square).
fn grid() -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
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

/// Runs `scripts/read_vtk.py` when meshio (or vtk) is importable; returns
/// whether it ran.
fn check_with_python(file: &Path, points: usize, cells: usize, fields: &[&str]) -> bool {
    let has_reader = ["import meshio", "import vtk"].iter().any(|code| {
        Command::new("python3")
            .args(["-c", code])
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if !has_reader {
        eprintln!("NOTE: neither meshio nor vtk importable by python3: skipping the independent read of {}", file.display());
        return false;
    }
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
    true
}

fn no_tmp_left(dir: &Path) {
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

        check_with_python(&path, 12, 12, &["velocity", "stress", "body"]);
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
    for (_, file, _) in series.entries() {
        assert!(dir.join(file).is_file());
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
    check_with_python(&path, 9, 2, &["speed"]);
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
    check_with_python(&path, 7, 2, &["force"]);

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
    assert_eq!(tmp_path(&path), dir.join("mesh.vtu.tmp"));
    let json = dir.join("summary.json");
    write_json_atomic(&json, &serde_json::json!({"a": 1})).unwrap();
    write_json_atomic(&json, &serde_json::json!({"a": 2})).unwrap();
    assert!(std::fs::read_to_string(&json).unwrap().contains('2'));
    // A failed write leaves the old file and no temporary behind.
    let missing = dir.join("no_such_dir").join("x.vtu");
    let err = write_mesh_vtu(&missing, &points, &tris, &[], &[], false).unwrap_err();
    assert!(matches!(err, OutputError::Io { .. }), "{err}");
    no_tmp_left(&dir);
}

#[test]
fn pvd_escapes_names_and_rejects_non_finite_times() {
    let dir = test_dir("pvd");
    let mut s = Series::new();
    s.push(1e-7, "a&b.vtu");
    s.push_part(123456.5, "bodies_\"1\".vtu", 1);
    let text = s.to_xml(&dir.join("s.pvd")).unwrap();
    assert!(
        text.contains("timestep=\"0.0000001\" group=\"\" part=\"0\" file=\"a&amp;b.vtu\""),
        "{text}"
    );
    assert!(
        text.contains(
            "timestep=\"123456.5\" group=\"\" part=\"1\" file=\"bodies_&quot;1&quot;.vtu\""
        ),
        "{text}"
    );
    s.push(f64::NAN, "x.vtu");
    let err = s.write(&dir.join("s.pvd")).unwrap_err();
    assert!(matches!(err, OutputError::InvalidData { .. }), "{err}");
    assert!(!dir.join("s.pvd").exists());
}

#[test]
fn history_csv_round_trips_exactly() {
    let dir = test_dir("history");
    let path = dir.join("history.csv");
    let reals = [
        1.0 / 3.0,
        1e-300,
        f64::MAX,
        0.1 + 0.2,
        f64::MIN_POSITIVE,
        -2.5e-17,
        1e21,
        -0.0,
        6.02214076e23,
    ];
    // Record k carries the extreme values in rotation through every field.
    let record = |k: usize| {
        let v = |i: usize| reals[(k + i) % reals.len()];
        StepRecord {
            step: k + 1,
            time: v(0),
            dt: v(1),
            retries: k as u32,
            particles: 100 + k,
            elements: 200 + k,
            area: v(2),
            kinetic_energy: v(3),
            ipm_iterations: 17,
            pressure_iterations: 1,
            pressure_change: v(4),
            bodies: vec![BodyRecord {
                x: [v(5), v(6)],
                force: [v(7), v(8)],
                centroid: [v(0), v(1)],
                displacement: [v(2), v(3)],
                velocity: [v(4), v(5)],
                omega: v(6),
                angle: v(7),
                moment: v(8),
            }],
            energy: EnergyRecord {
                residual: v(1),
                misfit: v(2),
                ..EnergyRecord::default()
            },
        }
    };
    let names = vec!["footing".to_string()];
    let mut h = History::create(&path, &names).unwrap();
    let written: Vec<StepRecord> = (0..reals.len()).map(record).collect();
    for r in &written {
        h.push(r).unwrap();
    }
    let mut wrong = record(0);
    wrong.bodies.clear();
    let err = h.push(&wrong).unwrap_err();
    assert!(
        matches!(
            err,
            OutputError::ColumnCount {
                expected: 35,
                found: 22,
                ..
            }
        ),
        "{err}"
    );
    assert_eq!(h.rows(), reals.len());
    // Flushed per row: readable while `h` is still open, bit for bit.
    let back = HistoryFile::read(&path).unwrap();
    assert_eq!(back.bodies, names);
    let bits = |r: &StepRecord| -> Vec<u64> {
        let mut v = vec![r.time, r.dt, r.area, r.kinetic_energy, r.pressure_change];
        let b = &r.bodies[0];
        v.extend(
            b.x.iter()
                .chain(&b.force)
                .chain(&b.centroid)
                .chain(&b.displacement),
        );
        v.extend(b.velocity.iter().chain(&[b.omega, b.angle, b.moment]));
        v.extend([r.energy.residual, r.energy.misfit]);
        v.iter().map(|x| x.to_bits()).collect()
    };
    assert_eq!(back.records, written);
    for (got, want) in back.records.iter().zip(&written) {
        assert_eq!(bits(got), bits(want));
    }
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("step,time,dt,retries,particles,elements,area,kinetic_energy,"));
    assert!(text.contains(",footing_x,footing_y,footing_fx,"));
    assert!(
        !text.lines().skip(1).any(|l| l.contains('e')),
        "values must be written without exponents: {text}"
    );
    drop(h);
    for bad in ["a,b", "a\"b", "line\nbreak"] {
        assert!(matches!(
            History::create(&path, &[bad.to_string()]),
            Err(OutputError::InvalidData { .. })
        ));
    }
}

#[test]
fn summary_json_is_pretty_with_trailing_newline() {
    let dir = test_dir("summary");
    let path = dir.join("summary.json");
    let v = serde_json::json!({"limit_load_factor": 5.14, "runout": 0.25, "wall_s": 1.5});
    write_json_atomic(&path, &v).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.ends_with("}\n"));
    assert!(text.contains("\n  \"runout\": 0.25"));
    assert_eq!(serde_json::from_str::<serde_json::Value>(&text).unwrap(), v);
    no_tmp_left(&dir);
}

#[test]
fn charts_have_the_right_format_and_size() {
    let dir = test_dir("chart");
    let series = [
        Series2 {
            name: "T6".into(),
            points: vec![(200.0, 0.05), (800.0, 0.02), (3200.0, 0.008)],
        },
        Series2 {
            name: "T3 crossed".into(),
            points: vec![(200.0, 0.06), (800.0, 0.03), (3200.0, 0.01)],
        },
    ];
    let png = dir.join("convergence.png");
    let text = line_chart(
        &png,
        "Prandtl footing",
        "elements",
        "relative error",
        &series,
        true,
        true,
    )
    .unwrap();
    eprintln!("chart text: {text:?}");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&bytes[12..16], b"IHDR");
    let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((width, height), (1000, 700));
    if Path::new("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf").is_file() {
        assert!(matches!(text, ChartText::Drawn { .. }), "{text:?}");
    }

    let svg = dir.join("history.SVG");
    line_chart(&svg, "energy", "time", "E", &series, false, false).unwrap();
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(
        s.starts_with("<svg") && s.contains("width=\"1000\"") && s.contains("height=\"700\""),
        "{}",
        &s[..200]
    );
    line_chart(&dir.join("empty.png"), "empty", "x", "y", &[], false, true).unwrap();

    let bad = [Series2 {
        name: "drop".into(),
        points: vec![(1.0, 1.0), (2.0, 0.0)],
    }];
    let err = line_chart(&dir.join("bad.png"), "t", "x", "y", &bad, false, true).unwrap_err();
    match &err {
        OutputError::LogAxis { series, axis, .. } => {
            assert_eq!((series.as_str(), *axis), ("drop", "y"))
        }
        other => panic!("expected LogAxis, got {other:?}"),
    }
    assert!(err.to_string().contains("drop"), "{err}");
    let nan = [Series2 {
        name: "n".into(),
        points: vec![(f64::NAN, 1.0)],
    }];
    assert!(matches!(
        line_chart(&dir.join("nan.png"), "t", "x", "y", &nan, false, false),
        Err(OutputError::InvalidData { .. })
    ));
    assert!(matches!(
        line_chart(&dir.join("c.jpg"), "t", "x", "y", &series, false, false),
        Err(OutputError::InvalidData { .. })
    ));
    assert!(!dir.join("bad.png").exists());
    no_tmp_left(&dir);
}

/// A mesh split in two pieces plus the `.pvtu` naming them: each piece holds
/// its triangles and their points, points owned by the other piece marked
/// `vtkGhostType = 1` (written as UInt8); VTK's parallel reader assembles
/// the pieces with every point owned once.
#[test]
fn parallel_pieces_and_pvtu() {
    let dir = test_dir("pvtu");
    let (points, tris) = grid();
    // Piece k owns triangles k·6 .. k·6 + 6 and the points of rows ≤ k.
    let owner = |i: u32| if i < 8 { 0 } else { 1 };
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
        let text = std::fs::read_to_string(dir.join(&name)).unwrap();
        assert!(
            text.contains("<DataArray type=\"UInt8\" Name=\"vtkGhostType\""),
            "ghost array type in {name}"
        );
        if k == 1 {
            write_pvtu(
                &dir.join("all.pvtu"),
                &[names[0].clone(), name.clone()],
                &fields,
                &[],
            )
            .unwrap();
        }
        names.push(name);
    }
    let text = std::fs::read_to_string(dir.join("all.pvtu")).unwrap();
    assert!(text.contains("type=\"PUnstructuredGrid\""));
    assert!(text.contains("<Piece Source=\"piece_0.vtu\"/>"));
    assert!(text.contains("<Piece Source=\"piece_1.vtu\"/>"));
    assert!(text.contains("<PDataArray type=\"UInt8\" Name=\"vtkGhostType\""));
    assert!(write_pvtu(&dir.join("none.pvtu"), &[], &[], &[]).is_err());
    no_tmp_left(&dir);
    let has_vtk = Command::new("python3")
        .args(["-c", "import vtk"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_vtk {
        eprintln!("NOTE: python3 cannot import vtk (PFEM_MPI=1 scripts/setup.sh installs it): skipping VTK's read of all.pvtu");
        return;
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/read_vtk.py");
    let out = Command::new("python3")
        .arg(script)
        .arg(dir.join("all.pvtu"))
        .args(["--owned-points", "12", "--cells", "12", "--field", "id"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
