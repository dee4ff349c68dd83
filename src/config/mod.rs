//! Loading scene files: parsing, validation and the errors a user reads.
//!
//! A scene is a TOML file (`configs/*.toml`) whose types, defaults and
//! per-section checks are [`crate::scene`]'s; every struct denies unknown
//! keys and strings become enums there and nowhere deeper. Here
//! [`Scene::load`](crate::scene::Scene::load) reads, parses and validates
//! (the checks across sections are in `checks`), and every error carries the
//! file, the key, the offending line and a fix ([`SceneError`]).

mod budget;
mod checks;
mod error;
mod validate;

pub use budget::{Budget, Source};

pub use error::*;
