//! ParaView `.pvd` collections: a time series of data files.

use super::{write_bytes_atomic, OutputError};
use std::fmt::Write as _;
use std::path::Path;

/// A ParaView collection (`series.pvd`): one `(time, file, part)` entry per
/// written data file, kept in push order.
///
/// File names are written as given; make them relative to the `.pvd` file's
/// directory so the output folder can be moved.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    entries: Vec<(f64, String, u32)>,
}

impl Series {
    /// An empty collection.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds `file` at time `time` as part 0.
    pub fn push(&mut self, time: f64, file: impl Into<String>) {
        self.push_part(time, file, 0);
    }

    /// Adds `file` at time `time` as part `part` (several parts at one time
    /// are shown together, e.g. the soil and the rigid bodies).
    pub fn push_part(&mut self, time: f64, file: impl Into<String>, part: u32) {
        self.entries.push((time, file.into(), part));
    }

    /// The entries `(time, file, part)` in push order.
    pub fn entries(&self) -> &[(f64, String, u32)] {
        &self.entries
    }

    /// The collection as XML text. Times are formatted with Rust's `{}` for
    /// `f64`: shortest representation that round-trips, never exponent
    /// notation, so the text is deterministic.
    ///
    /// # Errors
    /// [`OutputError::InvalidData`] (naming `path`) for a non-finite time.
    pub fn to_xml(&self, path: &Path) -> Result<String, OutputError> {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n\
             <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  \
             <Collection>\n",
        );
        for (time, file, part) in &self.entries {
            if !time.is_finite() {
                return Err(OutputError::invalid(
                    path,
                    format!("entry `{file}` has the non-finite time {time}"),
                ));
            }
            let _ = writeln!(
                s,
                "    <DataSet timestep=\"{time}\" group=\"\" part=\"{part}\" file=\"{}\"/>",
                xml_escape(file)
            );
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        Ok(s)
    }

    /// Writes the collection to `path`, atomically.
    ///
    /// # Errors
    /// As for [`Series::to_xml`], and [`OutputError::Io`] on I/O failure.
    pub fn write(&self, path: &Path) -> Result<(), OutputError> {
        let text = self.to_xml(path)?;
        write_bytes_atomic(path, text.as_bytes())
    }
}

/// Escapes the five XML special characters for use in an attribute value.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}
