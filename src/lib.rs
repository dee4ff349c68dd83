//! # pfem
//!
//! Particle Finite Element Method for large-deformation geomechanics with
//! rigid-plastic materials. See `README.md`; the design the code relies
//! on (the step's data flow, the conic program and its signs, elements,
//! cones, the alpha shape, the decomposition) is `docs/design.md`.

pub mod config;
pub use pfem_kernels as kernels;
pub mod adapt;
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
