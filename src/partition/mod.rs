//! Domain decomposition: kd split, part boxes, halo and per-part clouds.
//!
//! The particle cloud is cut into `P` parts by recursive coordinate
//! bisection ([`kd_split`]): each subset is split at the median of the
//! longest extent of its bounding box, the part count `P` into `⌊P/2⌋` and
//! `⌈P/2⌉`, and the particle count in the same ratio, so that every part
//! owns `⌊N/P⌋` or `⌈N/P⌉` particles for any `P` (not only powers of two).
//!
//! A part then receives a *halo*: every particle it does not own that lies
//! within a given width of the bounding box of its owned particles
//! ([`PartBox`], [`halo`]). With the width `2·α·h_max` of the alpha-shape
//! remesh the halo is enough for a part to rebuild, on its own, every
//! surviving triangle it owns; the argument is in [`crate::remesh`].
//!
//! [`build_parts`] packs each part into a [`PartCloud`] holding only local
//! arrays (owned particles first, then the halo), which is what an MPI rank
//! or an in-process (rayon) part sees.
//!
//! Indices into the global arrays are `u32` (local indices); particle ids
//! are `u64` global keys.

mod cloud;
mod halo;
mod kd_split;
mod part_box;

pub use cloud::*;
pub use halo::*;
pub use kd_split::*;
pub use part_box::*;
