//! The typed records of a run: one [`StepRecord`] per step (history.csv),
//! one [`TimingRecord`] per step (timings.csv), one [`AdaptRecord`] per
//! solve of an adapted step (adapt.csv) and one [`SeriesEntry`] per VTK
//! file of the series. The driver makes them, `crate::output` writes and
//! reads them, `crate::report` and the tests read their fields, never
//! column names or positions.
//!
//! Each CSV record is written and read through serde by the csv crate:
//! the serde field names of its type are its columns (see [`columns`]),
//! and a row is read back by column name. The reals of history.csv are
//! written with Rust's `{}` for `f64` (the shortest text that parses back
//! to the same bits, never an exponent; `NaN`, `inf`, `-inf` for
//! non-finite values); those of timings.csv and adapt.csv with the csv
//! crate's own float text.

use serde::de::{self, Deserializer, Visitor};
use serde::{Deserialize, Serialize};

mod history;

pub use history::{BodyRecord, EnergyRecord, StepRecord};

/// The column names of a record type: the serde names of its fields, in
/// order (those of the struct its serde form goes through, for a type
/// with `#[serde(from = ...)]`); empty for a type that is not a struct.
pub fn columns<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
    /// A deserializer that only notes the field names a struct asks for.
    struct Fields<'a>(&'a mut &'static [&'static str]);

    impl<'de> Deserializer<'de> for Fields<'_> {
        type Error = de::value::Error;

        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
            Err(de::Error::custom("not a struct"))
        }

        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _name: &'static str,
            fields: &'static [&'static str],
            _visitor: V,
        ) -> Result<V::Value, Self::Error> {
            *self.0 = fields;
            Err(de::Error::custom("only the field names are read"))
        }

        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
            bytes byte_buf option unit unit_struct newtype_struct seq tuple
            tuple_struct map enum identifier ignored_any
        }
    }

    let mut fields: &'static [&'static str] = &[];
    // Always an error: the field names are all it is asked for.
    let _ = T::deserialize(Fields(&mut fields));
    fields
}

/// One row of timings.csv: the wall seconds of a step's phases, every
/// retried attempt and pressure pass included.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct TimingRecord {
    /// Step number (1-based).
    pub step: usize,
    /// Partition, Delaunay, alpha shape, elements.
    pub t_mesh: f64,
    /// Assembly and gather.
    pub t_assemble: f64,
    /// Solve and recovery (other ranks: waiting for rank 0).
    pub t_solve: f64,
    /// VTK and CSV.
    pub t_output: f64,
}

impl TimingRecord {
    /// The header of timings.csv.
    pub fn header() -> Vec<String> {
        columns::<Self>().iter().map(|s| s.to_string()).collect()
    }
}

/// One row of adapt.csv: a solve of an adapted step. In checkpoint.json
/// it is kept as the tuple `[step, cycle, particles, objective]` (see
/// [`adapt_tuples`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct AdaptRecord {
    /// Step number (1-based).
    pub step: usize,
    /// Cycle of the step: 0 for the cloud the step started with.
    pub cycle: usize,
    /// Particles of the cloud solved.
    pub particles: usize,
    /// Objective of the solve.
    pub objective: f64,
}

impl AdaptRecord {
    /// The header of adapt.csv.
    pub fn header() -> Vec<String> {
        columns::<Self>().iter().map(|s| s.to_string()).collect()
    }
}

/// `#[serde(with)]` for a list of [`AdaptRecord`]s as tuples
/// `[step, cycle, particles, objective]`, the form checkpoint.json has.
pub mod adapt_tuples {
    use super::AdaptRecord;
    use serde::{Deserialize, Deserializer, Serializer};

    type Tuple = (usize, usize, usize, f64);

    /// Writes `rows` as a list of tuples.
    ///
    /// # Errors
    /// As the serializer's.
    pub fn serialize<S: Serializer>(rows: &[AdaptRecord], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(
            rows.iter()
                .map(|r| (r.step, r.cycle, r.particles, r.objective)),
        )
    }

    /// Reads a list of tuples.
    ///
    /// # Errors
    /// As the deserializer's.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<AdaptRecord>, D::Error> {
        let rows = Vec::<Tuple>::deserialize(d)?;
        Ok(rows
            .into_iter()
            .map(|(step, cycle, particles, objective)| AdaptRecord {
                step,
                cycle,
                particles,
                objective,
            })
            .collect())
    }
}

/// One data file of the VTK series (series.pvd): the time it shows, its
/// name, and its part (0 the soil, 1 the rigid bodies). Its serde form is
/// the tuple `[time, file, part]`, as checkpoint.json keeps it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(from = "(f64, String, u32)", into = "(f64, String, u32)")]
pub struct SeriesEntry {
    /// Time of the step written.
    pub time: f64,
    /// File name, relative to the series' directory.
    pub file: String,
    /// Part: several parts at one time are shown together.
    pub part: u32,
}

impl From<(f64, String, u32)> for SeriesEntry {
    fn from((time, file, part): (f64, String, u32)) -> Self {
        SeriesEntry { time, file, part }
    }
}

impl From<SeriesEntry> for (f64, String, u32) {
    fn from(e: SeriesEntry) -> Self {
        (e.time, e.file, e.part)
    }
}

#[cfg(test)]
mod tests;
