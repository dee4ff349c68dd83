//! The long runs, one binary: each test here takes a minute or more in
//! release (about 100 s and 110 s alone on one core), so `cargo test --test
//! integration` and `--test validation` stay quick while `cargo test
//! --workspace` (scripts/test.sh) still runs these.
//!
//! - `column`: configs/column_collapse.toml run to rest, against Lube et
//!   al.'s laws and the static bounds of a deposit at rest;
//! - `pipe`: a rough pipe pushed into Tresca soil with weight, whose trench
//!   closes over it, and without weight, whose trench stays open.
//!
//! `cargo test --release --test validation_long [NAME]`.

#[path = "../common/mod.rs"]
mod common;

mod column;
mod pipe;
