//! `history.csv`: one typed [`StepRecord`] per step, written and read with
//! the `csv` crate through its serde form (see `crate::record`);
//! `timings.csv`: the wall-clock seconds of each step, kept apart so that
//! history.csv is the same bytes for the same scene.

use super::OutputError;
use crate::record::{StepRecord, TimingRecord};
use serde::Serialize;
use std::fs::File;
use std::path::{Path, PathBuf};

/// An append-only CSV log with a fixed header, flushed after every row.
#[derive(Debug)]
pub struct CsvLog {
    path: PathBuf,
    rows: usize,
    out: csv::Writer<File>,
}

fn csv_error(path: &Path, e: csv::Error) -> OutputError {
    match e.into_kind() {
        csv::ErrorKind::Io(io) => OutputError::io(path, io),
        other => OutputError::invalid(path, format!("{other:?}")),
    }
}

fn check_header(path: &Path, header: &[String]) -> Result<(), OutputError> {
    if header.is_empty() {
        return Err(OutputError::invalid(
            path,
            "a CSV log needs at least one column",
        ));
    }
    for (k, c) in header.iter().enumerate() {
        if c.is_empty() || c.contains([',', '"', '\n', '\r']) {
            return Err(OutputError::invalid(
                path,
                format!("column {k} name {c:?} is empty or contains , \" or a line break"),
            ));
        }
    }
    Ok(())
}

impl CsvLog {
    /// Creates (truncating) `path` and writes `header`.
    ///
    /// # Errors
    /// [`OutputError::InvalidData`] if the header is empty or a name is
    /// empty or contains a comma, quote or line break; [`OutputError::Io`]
    /// on I/O failure.
    pub fn create(path: &Path, header: &[String]) -> Result<Self, OutputError> {
        check_header(path, header)?;
        let file = File::create(path).map_err(|e| OutputError::io(path, e))?;
        let mut log = CsvLog {
            path: path.to_path_buf(),
            rows: 0,
            out: csv::WriterBuilder::new()
                .has_headers(false)
                .from_writer(file),
        };
        log.out
            .write_record(header)
            .map_err(|e| csv_error(path, e))?;
        log.out.flush().map_err(|e| OutputError::io(path, e))?;
        Ok(log)
    }

    /// Re-opens a log for a resumed run: checks that its header is
    /// `header`, keeps the first `keep_rows` rows (dropping any written after
    /// the checkpoint) and appends from there; returns the kept rows too.
    ///
    /// # Errors
    /// If the file cannot be read, its header differs, or it has fewer rows.
    pub fn resume(
        path: &Path,
        header: &[String],
        keep_rows: usize,
    ) -> Result<(Self, Vec<csv::StringRecord>), OutputError> {
        let (found, mut rows) = read_records(path)?;
        if found != header {
            return Err(OutputError::invalid(
                path,
                "its header does not match this scene",
            ));
        }
        if rows.len() < keep_rows {
            return Err(OutputError::invalid(
                path,
                format!(
                    "it has {} rows, the checkpoint needs {keep_rows}",
                    rows.len()
                ),
            ));
        }
        let mut kept = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        for r in
            std::iter::once(&csv::StringRecord::from(header.to_vec())).chain(&rows[..keep_rows])
        {
            kept.write_record(r).map_err(|e| csv_error(path, e))?;
        }
        let bytes = kept
            .into_inner()
            .map_err(|e| OutputError::invalid(path, e.to_string()))?;
        super::write_bytes_atomic(path, &bytes)?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| OutputError::io(path, e))?;
        rows.truncate(keep_rows);
        let log = CsvLog {
            path: path.to_path_buf(),
            rows: keep_rows,
            out: csv::WriterBuilder::new()
                .has_headers(false)
                .from_writer(file),
        };
        Ok((log, rows))
    }

    fn append(&mut self, row: impl Serialize) -> Result<(), OutputError> {
        let path = &self.path;
        self.out.serialize(row).map_err(|e| csv_error(path, e))?;
        self.out.flush().map_err(|e| OutputError::io(path, e))?;
        self.rows += 1;
        Ok(())
    }

    /// Number of data rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }
}

/// The header and raw rows of a CSV file.
fn read_records(path: &Path) -> Result<(Vec<String>, Vec<csv::StringRecord>), OutputError> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(path)
        .map_err(|e| csv_error(path, e))?;
    let header = r
        .headers()
        .map_err(|e| csv_error(path, e))?
        .iter()
        .map(String::from)
        .collect();
    let rows = r
        .records()
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| csv_error(path, e))?;
    Ok((header, rows))
}

/// history.csv of a run: its rigid bodies' names and its rows.
#[derive(Debug)]
pub struct History {
    log: CsvLog,
    bodies: usize,
}

impl History {
    /// Creates `path` for a run with rigid bodies `names`.
    ///
    /// # Errors
    /// As [`CsvLog::create`].
    pub fn create(path: &Path, names: &[String]) -> Result<Self, OutputError> {
        Ok(History {
            log: CsvLog::create(path, &StepRecord::header(names))?,
            bodies: names.len(),
        })
    }

    /// Re-opens `path` keeping its first `keep_rows` rows; returns them as
    /// records too (a resumed run reports the whole run).
    ///
    /// # Errors
    /// As [`CsvLog::resume`], or a kept field that is not a number.
    pub fn resume(
        path: &Path,
        names: &[String],
        keep_rows: usize,
    ) -> Result<(Self, Vec<StepRecord>), OutputError> {
        let header = StepRecord::header(names);
        let (log, rows) = CsvLog::resume(path, &header, keep_rows)?;
        let records = parse_rows(path, &header, &rows)?;
        let history = History {
            log,
            bodies: names.len(),
        };
        Ok((history, records))
    }

    /// Appends one step and flushes it.
    ///
    /// # Errors
    /// [`OutputError::ColumnCount`] if the record has another number of
    /// bodies than the header (nothing is written); [`OutputError::Io`].
    pub fn push(&mut self, record: &StepRecord) -> Result<(), OutputError> {
        if record.bodies.len() != self.bodies {
            return Err(OutputError::ColumnCount {
                path: self.log.path.clone(),
                expected: StepRecord::width(self.bodies),
                found: StepRecord::width(record.bodies.len()),
            });
        }
        self.log.append(record)
    }

    /// Number of rows written so far.
    pub fn rows(&self) -> usize {
        self.log.rows()
    }
}

/// timings.csv of a run.
#[derive(Debug)]
pub struct TimingLog(CsvLog);

impl TimingLog {
    /// Creates `path`.
    ///
    /// # Errors
    /// As [`CsvLog::create`].
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        CsvLog::create(path, &TimingRecord::header()).map(TimingLog)
    }

    /// Re-opens `path` keeping its first `keep_rows` rows.
    ///
    /// # Errors
    /// As [`CsvLog::resume`].
    pub fn resume(path: &Path, keep_rows: usize) -> Result<Self, OutputError> {
        CsvLog::resume(path, &TimingRecord::header(), keep_rows).map(|(log, _)| TimingLog(log))
    }

    /// Appends one step's seconds.
    ///
    /// # Errors
    /// [`OutputError::Io`].
    pub fn push(&mut self, record: &TimingRecord) -> Result<(), OutputError> {
        self.0.append(record)
    }
}

/// A history.csv read back.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HistoryFile {
    /// Rigid-body names, in scene order.
    pub bodies: Vec<String>,
    /// One record per step.
    pub records: Vec<StepRecord>,
}

impl HistoryFile {
    /// Reads `path`.
    ///
    /// # Errors
    /// [`OutputError::Io`] if it cannot be read; [`OutputError::InvalidData`]
    /// if its header is not a history's or a field is not a number.
    pub fn read(path: &Path) -> Result<Self, OutputError> {
        let (header, rows) = read_records(path)?;
        let bodies = StepRecord::bodies_of(&header)
            .filter(|bodies| StepRecord::header(bodies) == header)
            .ok_or_else(|| OutputError::invalid(path, "its header is not a history's"))?;
        let records = parse_rows(path, &header, &rows)?;
        Ok(HistoryFile { bodies, records })
    }

    /// Index of the rigid body `name`.
    pub fn body(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b == name)
    }
}

/// History rows, read by the names of `header`, as records.
fn parse_rows(
    path: &Path,
    header: &[String],
    rows: &[csv::StringRecord],
) -> Result<Vec<StepRecord>, OutputError> {
    let names = csv::StringRecord::from(header.to_vec());
    rows.iter()
        .enumerate()
        .map(|(k, r)| {
            r.deserialize(Some(&names))
                .map_err(|e| OutputError::invalid(path, format!("row {}: {e}", k + 1)))
        })
        .collect()
}
