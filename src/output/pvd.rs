//! ParaView `.pvd` collections: a time series of data files.

use super::{write_bytes_atomic, OutputError};
use crate::record::SeriesEntry;
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use std::path::Path;

/// A ParaView collection (`series.pvd`): one [`SeriesEntry`] per written
/// data file, kept in push order.
///
/// File names are written as given; make them relative to the `.pvd` file's
/// directory so the output folder can be moved.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    entries: Vec<SeriesEntry>,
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
        self.entries.push(SeriesEntry {
            time,
            file: file.into(),
            part,
        });
    }

    /// The entries in push order.
    pub fn entries(&self) -> &[SeriesEntry] {
        &self.entries
    }

    /// The collection as XML text. Times are formatted with Rust's `{}` for
    /// `f64`: shortest representation that round-trips, never exponent
    /// notation, so the text is deterministic. File names are escaped by
    /// quick-xml (`&`, `<`, `>`, `"`, `'`).
    ///
    /// # Errors
    /// [`OutputError::InvalidData`] (naming `path`) for a non-finite time.
    pub fn to_xml(&self, path: &Path) -> Result<String, OutputError> {
        if let Some(SeriesEntry { time, file, .. }) =
            self.entries.iter().find(|e| !e.time.is_finite())
        {
            return Err(OutputError::invalid(
                path,
                format!("entry `{file}` has the non-finite time {time}"),
            ));
        }
        xml_document(path, |w| {
            w.create_element("VTKFile")
                .with_attributes([
                    ("type", "Collection"),
                    ("version", "0.1"),
                    ("byte_order", "LittleEndian"),
                ])
                .write_inner_content(|w| {
                    w.create_element("Collection").write_inner_content(|w| {
                        for SeriesEntry { time, file, part } in &self.entries {
                            w.create_element("DataSet")
                                .with_attributes([
                                    ("timestep", time.to_string().as_str()),
                                    ("group", ""),
                                    ("part", part.to_string().as_str()),
                                    ("file", file.as_str()),
                                ])
                                .write_empty()?;
                        }
                        Ok::<_, quick_xml::Error>(())
                    })?;
                    Ok::<_, quick_xml::Error>(())
                })?;
            Ok(())
        })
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

/// An XML document laid out as VTK writes its own: the declaration
/// `<?xml version="1.0"?>`, elements indented by two spaces, one per line,
/// empty ones self-closed (`<a b="c"/>`), and a final newline. `body`
/// writes the root element through quick-xml's [`Writer`], which escapes
/// attribute values.
///
/// # Errors
/// [`OutputError::InvalidData`] naming `path` if quick-xml fails (writing
/// into memory, it has no I/O to fail on).
pub(super) fn xml_document<F>(path: &Path, body: F) -> Result<String, OutputError>
where
    F: FnOnce(&mut Writer<Vec<u8>>) -> quick_xml::Result<()>,
{
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let result = w
        .write_event(Event::Decl(BytesDecl::new("1.0", None, None)))
        .and_then(|()| body(&mut w));
    result.map_err(|e| OutputError::invalid(path, format!("XML writer: {e}")))?;
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    String::from_utf8(bytes).map_err(|e| OutputError::invalid(path, format!("XML writer: {e}")))
}
