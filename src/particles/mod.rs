//! Particles: the struct-of-arrays store, typed global ids, and the
//! deterministic initial fill of deformable bodies.
//!
//! The fill puts particles on the boundary of every body (its vertices, the
//! rigid-body vertices lying on its edges, and points spaced by the local
//! spacing `h(x)` in between) and inside it on nested, aligned triangular
//! lattices whose level follows `h(x)`. Every particle except vertices and
//! feature points then gets a tiny deterministic jitter (a hash of its id) so
//! that no four particles are co-circular (docs/design.md §5.4).

mod fill;
mod spacing;
mod store;

pub use fill::*;
pub use spacing::*;
pub use store::*;

#[cfg(test)]
mod tests;
