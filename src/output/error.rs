//! The output layer's error type.

use std::path::PathBuf;

/// An error while writing (or validating data for) an output file.
///
/// Every variant names the file it concerns.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The operating system refused a read, write, create or rename.
    #[error("{path}: I/O error: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// vtkio failed to convert or serialise the data set.
    #[error("{path}: VTK error: {message}")]
    Vtk {
        /// The file concerned.
        path: PathBuf,
        /// vtkio's message.
        message: String,
    },
    /// A field's data length does not equal `components × count`.
    #[error(
        "{path}: field `{name}` has {found} values, expected {expected} \
         ({components} components × {count} {location})"
    )]
    FieldLength {
        /// The file concerned.
        path: PathBuf,
        /// The field's name.
        name: String,
        /// Components per entry.
        components: usize,
        /// Number of points or cells the field must cover.
        count: usize,
        /// `"points"` or `"cells"`.
        location: &'static str,
        /// `components × count`.
        expected: usize,
        /// The length of the data given.
        found: usize,
    },
    /// A cell refers to a point that does not exist.
    #[error("{path}: cell {cell} refers to point {index}, but there are only {points} points")]
    PointIndex {
        /// The file concerned.
        path: PathBuf,
        /// The cell's index.
        cell: usize,
        /// The offending point index.
        index: u64,
        /// The number of points.
        points: usize,
    },
    /// A CSV row has the wrong number of values.
    #[error("{path}: row has {found} values, the header has {expected} columns")]
    ColumnCount {
        /// The file concerned.
        path: PathBuf,
        /// Number of columns in the header.
        expected: usize,
        /// Number of values given.
        found: usize,
    },
    /// serde_json failed to serialise a value.
    #[error("{path}: JSON error: {source}")]
    Json {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: serde_json::Error,
    },
    /// A chart series has a non-positive value on a logarithmic axis.
    #[error(
        "{path}: series `{series}` has the non-positive {axis} value {value} on a log {axis} axis"
    )]
    LogAxis {
        /// The file concerned.
        path: PathBuf,
        /// The series' name.
        series: String,
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// The offending value.
        value: f64,
    },
    /// plotters failed to draw or encode the chart.
    #[error("{path}: chart error: {message}")]
    Chart {
        /// The file concerned.
        path: PathBuf,
        /// plotters' message.
        message: String,
    },
    /// The data is not acceptable for this file (bad name, too few vertices,
    /// non-finite value, unknown extension, …).
    #[error("{path}: invalid data: {message}")]
    InvalidData {
        /// The file concerned.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

impl OutputError {
    /// Shorthand for [`OutputError::InvalidData`].
    pub(crate) fn invalid(path: &std::path::Path, message: impl Into<String>) -> Self {
        OutputError::InvalidData {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }

    /// Shorthand for [`OutputError::Io`].
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        OutputError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
