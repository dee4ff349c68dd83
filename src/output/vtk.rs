//! VTK XML unstructured grids (`.vtu`): linear and quadratic triangle meshes,
//! and rigid-body outlines as polygons.
//!
//! Points are written with 3 components (z = 0 in 2-D), all arrays as
//! `Float64`, connectivity as `UInt64` with end offsets (no leading 0), and
//! binary data inline in base64, optionally zlib-compressed.

use super::pvd::xml_document;
use super::{write_bytes_atomic, OutputError};
use quick_xml::Writer;
use std::path::Path;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArray, DataSet, UnstructuredGridPiece,
    Version, VertexNumbers, Vtk,
};
use vtkio::xml::Compressor;

/// zlib level used when compression is requested (docs/design.md §9: 80k points
/// write in ≈ 0.5 s at a fifth of the raw size).
const ZLIB_LEVEL: u32 = 6;

/// Name of VTK's ghost-point array: a point field of this name is written
/// as `UInt8` (0 = owned, 1 = `DUPLICATEPOINT`, a copy of a point another
/// piece owns), which ParaView uses to count and merge parallel pieces.
pub const GHOST_TYPE: &str = "vtkGhostType";

/// A named point or cell array: `data` holds `components` values per point
/// (or cell), entry-major: `data[i * components + c]`.
///
/// Components are written as given (a 2-D velocity has 2, a 2-D symmetric
/// stress in Voigt order `[σxx, σyy, σxy]` has 3); pad to 3 / 9 yourself if
/// ParaView should treat the array as a vector / tensor.
#[derive(Clone, Copy, Debug)]
pub struct Field<'a> {
    /// Array name as shown in ParaView; unique within its location.
    pub name: &'a str,
    /// Values per point or cell (≥ 1).
    pub components: usize,
    /// `components × count` values.
    pub data: &'a [f64],
}

/// Writes a mesh of linear triangles (VTK_TRIANGLE = 5) to `path` (`.vtu`).
///
/// Shapes: `points` n × 2; `triangles` m × 3 point indices; each point field
/// `components × n` values, each cell field `components × m` values.
/// With `compress` the binary arrays are zlib-compressed.
///
/// # Errors
/// [`OutputError::FieldLength`] for a field of the wrong length,
/// [`OutputError::PointIndex`] for a triangle referring to a missing point,
/// [`OutputError::InvalidData`] for an empty, duplicate or zero-component
/// field, [`OutputError::Vtk`] / [`OutputError::Io`] when writing fails.
/// Nothing is written when validation fails.
pub fn write_mesh_vtu(
    path: &Path,
    points: &[[f64; 2]],
    triangles: &[[u32; 3]],
    point_fields: &[Field],
    cell_fields: &[Field],
    compress: bool,
) -> Result<(), OutputError> {
    let connectivity: Vec<u64> = triangles.iter().flatten().map(|&i| u64::from(i)).collect();
    let grid = Grid::uniform(connectivity, 3, CellType::Triangle);
    write_grid(path, points, grid, point_fields, cell_fields, compress)
}

/// Writes a mesh of quadratic triangles (VTK_QUADRATIC_TRIANGLE = 22) to
/// `path` (`.vtu`).
///
/// Node order per cell: vertices 0, 1, 2, then midside nodes of edges
/// (0,1), (1,2), (2,0) — the same order as VTK's. Shapes and errors as for
/// [`write_mesh_vtu`], with `tri6` m × 6 point indices.
///
/// # Errors
/// As for [`write_mesh_vtu`].
pub fn write_quadratic_vtu(
    path: &Path,
    points: &[[f64; 2]],
    tri6: &[[u32; 6]],
    point_fields: &[Field],
    cell_fields: &[Field],
    compress: bool,
) -> Result<(), OutputError> {
    let connectivity: Vec<u64> = tri6.iter().flatten().map(|&i| u64::from(i)).collect();
    let grid = Grid::uniform(connectivity, 6, CellType::QuadraticTriangle);
    write_grid(path, points, grid, point_fields, cell_fields, compress)
}

/// Writes closed outlines (rigid bodies) as VTK_POLYGON (= 7) cells to
/// `path` (`.vtu`), uncompressed.
///
/// Each outline is one polygon whose closing edge is implicit; if an outline
/// repeats its first vertex at the end, the repeat is dropped. Each cell field
/// has `components × outlines.len()` values.
///
/// # Errors
/// [`OutputError::InvalidData`] for an outline with fewer than 3 vertices;
/// otherwise as for [`write_mesh_vtu`].
pub fn write_polylines_vtu(
    path: &Path,
    outlines: &[Vec<[f64; 2]>],
    cell_fields: &[Field],
) -> Result<(), OutputError> {
    let mut points = Vec::new();
    let mut connectivity = Vec::new();
    let mut offsets = Vec::with_capacity(outlines.len());
    for (k, outline) in outlines.iter().enumerate() {
        let mut n = outline.len();
        if n > 1 && outline[0] == outline[n - 1] {
            n -= 1;
        }
        if n < 3 {
            return Err(OutputError::invalid(
                path,
                format!("outline {k} has {n} distinct vertices, a polygon needs at least 3"),
            ));
        }
        for p in &outline[..n] {
            connectivity.push(points.len() as u64);
            points.push(*p);
        }
        offsets.push(connectivity.len() as u64);
    }
    let grid = Grid {
        types: vec![CellType::Polygon; offsets.len()],
        connectivity,
        offsets,
    };
    write_grid(path, &points, grid, &[], cell_fields, false)
}

/// Writes a parallel unstructured grid (`.pvtu`) naming `pieces` (`.vtu`
/// files relative to `path`'s directory), each written by
/// [`write_mesh_vtu`] with these point and cell fields.
///
/// vtkio reads `.pvtu` files but cannot build one (the fields of its
/// `xml::PUnstructured`, `PAttributeData` and `PieceSource` are private and
/// it has no constructor for them), so the XML is written here with
/// quick-xml, laid out as vtkio and VTK lay out theirs.
///
/// # Errors
/// [`OutputError::InvalidData`] for no pieces, [`OutputError::Io`] when
/// writing fails.
pub fn write_pvtu(
    path: &Path,
    pieces: &[String],
    point_fields: &[Field],
    cell_fields: &[Field],
) -> Result<(), OutputError> {
    if pieces.is_empty() {
        return Err(OutputError::invalid(
            path,
            "a .pvtu needs at least one piece",
        ));
    }
    /// `<PDataArray type=… Name=… NumberOfComponents=…/>` per field.
    fn arrays<W: std::io::Write>(w: &mut Writer<W>, fields: &[Field]) -> quick_xml::Result<()> {
        for f in fields {
            let kind = if f.name == GHOST_TYPE {
                "UInt8"
            } else {
                "Float64"
            };
            w.create_element("PDataArray")
                .with_attributes([
                    ("type", kind),
                    ("Name", f.name),
                    ("NumberOfComponents", f.components.to_string().as_str()),
                ])
                .write_empty()?;
        }
        Ok(())
    }
    let text = xml_document(path, |w| {
        w.create_element("VTKFile")
            .with_attributes([
                ("type", "PUnstructuredGrid"),
                ("version", "1.0"),
                ("byte_order", "LittleEndian"),
            ])
            .write_inner_content(|w| {
                w.create_element("PUnstructuredGrid")
                    .with_attribute(("GhostLevel", "0"))
                    .write_inner_content(|w| {
                        w.create_element("PPointData")
                            .write_inner_content(|w| arrays(w, point_fields))?;
                        w.create_element("PCellData")
                            .write_inner_content(|w| arrays(w, cell_fields))?;
                        w.create_element("PPoints").write_inner_content(|w| {
                            w.create_element("PDataArray")
                                .with_attributes([("type", "Float64"), ("NumberOfComponents", "3")])
                                .write_empty()?;
                            Ok::<_, quick_xml::Error>(())
                        })?;
                        for piece in pieces {
                            w.create_element("Piece")
                                .with_attribute(("Source", piece.as_str()))
                                .write_empty()?;
                        }
                        Ok::<_, quick_xml::Error>(())
                    })?;
                Ok::<_, quick_xml::Error>(())
            })?;
        Ok(())
    })?;
    write_bytes_atomic(path, text.as_bytes())
}

/// Cells in VTK XML form.
struct Grid {
    connectivity: Vec<u64>,
    /// End offsets, one per cell, no leading 0.
    offsets: Vec<u64>,
    types: Vec<CellType>,
}

impl Grid {
    fn uniform(connectivity: Vec<u64>, nodes: usize, kind: CellType) -> Self {
        let cells = connectivity.len() / nodes;
        Grid {
            connectivity,
            offsets: (1..=cells).map(|c| (c * nodes) as u64).collect(),
            types: vec![kind; cells],
        }
    }

    /// The cell owning connectivity entry `k`.
    fn cell_of(&self, k: usize) -> usize {
        self.offsets.partition_point(|&end| end as usize <= k)
    }
}

fn write_grid(
    path: &Path,
    points: &[[f64; 2]],
    grid: Grid,
    point_fields: &[Field],
    cell_fields: &[Field],
    compress: bool,
) -> Result<(), OutputError> {
    let n_points = points.len();
    if let Some(k) = grid.connectivity.iter().position(|&i| i >= n_points as u64) {
        return Err(OutputError::PointIndex {
            path: path.to_path_buf(),
            cell: grid.cell_of(k),
            index: grid.connectivity[k],
            points: n_points,
        });
    }
    let point = attributes(path, point_fields, n_points, "points")?;
    let cell = attributes(path, cell_fields, grid.types.len(), "cells")?;

    let vtk = model(points, grid, point, cell);
    let (compressor, level) = if compress {
        (Compressor::ZLib, ZLIB_LEVEL)
    } else {
        (Compressor::None, 0)
    };
    let vtk_err = |message: String| OutputError::Vtk {
        path: path.to_path_buf(),
        message,
    };
    let text = vtkio_xml(vtk, compressor, level).map_err(vtk_err)?;
    let text = signed_ids(&text)
        .ok_or_else(|| vtk_err("unexpected serialisation of the cell arrays".to_string()))?;
    write_bytes_atomic(path, text.as_bytes())
}

/// vtkio's model of one unstructured-grid piece: `points` (z = 0), the
/// cells of `grid`, and the point and cell arrays.
fn model(points: &[[f64; 2]], grid: Grid, point: Vec<Attribute>, cell: Vec<Attribute>) -> Vtk {
    let coords: Vec<f64> = points.iter().flat_map(|p| [p[0], p[1], 0.0]).collect();
    let piece = UnstructuredGridPiece {
        points: coords.into(),
        cells: Cells {
            cell_verts: VertexNumbers::XML {
                connectivity: grid.connectivity,
                offsets: grid.offsets,
            },
            types: grid.types,
        },
        data: Attributes { point, cell },
    };
    Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::inline(piece),
        file_path: None,
    }
}

/// vtkio's XML text for `vtk`, as vtkio writes it.
fn vtkio_xml(vtk: Vtk, compressor: Compressor, level: u32) -> Result<String, String> {
    let file = vtk
        .try_into_xml_format(compressor, level)
        .map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.write(&mut bytes).map_err(|e| e.to_string())?;
    String::from_utf8(bytes).map_err(|e| e.to_string())
}

/// Retypes the `connectivity` and `offsets` arrays from `UInt64` to `Int64`,
/// VTK's own id type, in vtkio's XML text.
///
/// Why a text patch: vtkio 0.7 always writes these two arrays as `UInt64`.
/// Its model → XML conversion (`xml::Cells::from_model_cells`) turns
/// either form of `model::VertexNumbers` into `Vec<u64>` (`into_xml`), and
/// the XML model it builds cannot be edited before writing (the fields of
/// `xml::Cells` and of `xml::Unstructured` are private, with no accessors),
/// so the type can only be changed in the serialised text.
///
/// Why `Int64`: meshio 5.3 (5.3.5 checked) fails to read `UInt64` offsets
/// of polygon cells ("Cannot cast ufunc 'subtract' output from dtype
/// ('float64') to dtype('<u8')": it mixes them with `int64` and gets
/// `float64`) and reads `UInt64` triangle connectivity as `float64`; VTK's
/// own writer uses `Int64`, so this is the most widely read form.
///
/// Only the two `type` attributes change: the data bytes (inline base64,
/// raw or zlib) are the same for both types, since every value is below
/// 2⁶³ (they come from `u32` indices and counts). `None` when vtkio's text
/// does not hold exactly one `UInt64` array of each name (a vtkio change
/// this function does not know), rather than write something unchecked.
fn signed_ids(text: &str) -> Option<String> {
    let mut out = text.to_string();
    for name in ["connectivity", "offsets"] {
        let from = format!("<DataArray type=\"UInt64\" Name=\"{name}\"");
        if out.matches(&from).count() != 1 {
            return None;
        }
        let to = format!("<DataArray type=\"Int64\" Name=\"{name}\"");
        out = out.replacen(&from, &to, 1);
    }
    Some(out)
}

/// Validates `fields` against `count` entries and converts them.
fn attributes(
    path: &Path,
    fields: &[Field],
    count: usize,
    location: &'static str,
) -> Result<Vec<Attribute>, OutputError> {
    let mut out = Vec::with_capacity(fields.len());
    for (k, f) in fields.iter().enumerate() {
        if f.name.is_empty() {
            return Err(OutputError::invalid(
                path,
                format!("{location} field {k} has an empty name"),
            ));
        }
        if fields[..k].iter().any(|g| g.name == f.name) {
            return Err(OutputError::invalid(
                path,
                format!("{location} field `{}` appears twice", f.name),
            ));
        }
        if f.components == 0 {
            return Err(OutputError::invalid(
                path,
                format!("{location} field `{}` has 0 components", f.name),
            ));
        }
        let expected = f.components * count;
        if f.data.len() != expected {
            return Err(OutputError::FieldLength {
                path: path.to_path_buf(),
                name: f.name.to_string(),
                components: f.components,
                count,
                location,
                expected,
                found: f.data.len(),
            });
        }
        let components = u32::try_from(f.components).map_err(|_| {
            OutputError::invalid(path, format!("field `{}` has too many components", f.name))
        })?;
        let array = DataArray::new(f.name, components);
        out.push(Attribute::DataArray(if f.name == GHOST_TYPE {
            array.with_data(f.data.iter().map(|&v| v as u8).collect::<Vec<u8>>())
        } else {
            array.with_data(f.data.to_vec())
        }));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// vtkio's own text for two triangles, one per-point array.
    fn raw(compress: bool) -> String {
        let grid = Grid::uniform(vec![0, 1, 2, 1, 3, 2], 3, CellType::Triangle);
        let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
        let f = Field {
            name: "v",
            components: 1,
            data: &[0.5, 1.5, 2.5, 3.5],
        };
        let point = attributes(Path::new("t.vtu"), &[f], 4, "points").unwrap();
        let (c, level) = if compress {
            (Compressor::ZLib, ZLIB_LEVEL)
        } else {
            (Compressor::None, 0)
        };
        vtkio_xml(model(&points, grid, point, Vec::new()), c, level).unwrap()
    }

    /// The reason `signed_ids` exists: vtkio writes the cell ids as UInt64.
    /// If this fails after a vtkio upgrade, vtkio may write Int64 itself and
    /// the text patch may be dropped (the .vtu bytes must stay the same).
    #[test]
    fn vtkio_writes_unsigned_cell_ids() {
        for compress in [false, true] {
            let text = raw(compress);
            for name in ["connectivity", "offsets"] {
                let tag = format!("<DataArray type=\"UInt64\" Name=\"{name}\"");
                assert_eq!(text.matches(&tag).count(), 1, "{text}");
            }
            assert!(!text.contains("\"Int64\""), "{text}");
        }
    }

    /// Only the two `type` attributes change; everything else, the data
    /// included, is vtkio's text byte for byte.
    #[test]
    fn signed_ids_retypes_only_the_cell_id_arrays() {
        for compress in [false, true] {
            let text = raw(compress);
            let out = signed_ids(&text).expect("vtkio's layout");
            assert_eq!(out.len(), text.len() - 2);
            assert_eq!(out.matches("type=\"Int64\"").count(), 2, "{out}");
            assert!(!out.contains("<DataArray type=\"UInt64\""), "{out}");
            let back = out
                .replace(
                    "type=\"Int64\" Name=\"connectivity\"",
                    "type=\"UInt64\" Name=\"connectivity\"",
                )
                .replace(
                    "type=\"Int64\" Name=\"offsets\"",
                    "type=\"UInt64\" Name=\"offsets\"",
                );
            assert_eq!(back, text);
        }
    }

    /// Text it does not recognise is refused, not half patched.
    #[test]
    fn signed_ids_refuses_an_unknown_layout() {
        assert_eq!(signed_ids(""), None);
        let text = raw(false);
        let twice = format!("{text}{text}");
        assert_eq!(signed_ids(&twice), None);
        let no_offsets = text.replace("Name=\"offsets\"", "Name=\"ends\"");
        assert_eq!(signed_ids(&no_offsets), None);
    }
}
