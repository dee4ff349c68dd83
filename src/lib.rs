//! # pfem
//!
//! Particle Finite Element Method for large-deformation geomechanics with
//! rigid-plastic materials. See `README.md` and the design notes.

// Errors are the cold path: a scene error carries the file, key, line,
// snippet and fix so it can be printed as it is; boxing it would buy
// nothing measurable. Numerical loops index several arrays in lockstep.
#![allow(clippy::result_large_err, clippy::needless_range_loop)]

pub mod config;
pub use pfem_kernels as kernels;
pub mod assembly;
pub mod driver;
pub mod energy;
pub mod error;
pub mod mesh;
pub mod program;
pub mod record;
pub mod rigid;
pub mod scene;
pub mod solve;
pub mod state;
pub mod step;

pub use error::Error;
pub mod geometry;
pub mod output;
pub mod parallel;
pub mod particles;
pub mod partition;
pub mod remesh;
pub mod report;
