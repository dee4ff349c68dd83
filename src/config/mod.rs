//! Scene files: typed, defaulted, validated at the edge.
//!
//! A scene is a TOML file (`configs/*.toml`). Every struct denies unknown
//! keys; strings become enums here and nowhere deeper. [`Scene::load`] parses
//! and validates; errors carry the file, the key, the offending line and a fix.

mod budget;
mod checks;
mod error;
mod validate;

pub use budget::{Budget, Source};

pub use crate::scene::*;
pub use error::*;
