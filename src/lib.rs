//! # pfem
//!
//! Particle Finite Element Method for large-deformation geomechanics with
//! rigid-plastic materials. See `README.md` and the design notes.

pub mod config;
pub use pfem_kernels as kernels;
