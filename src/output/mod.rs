//! Output: VTK series for ParaView, `history.csv`, `summary.json`, charts.
//!
//! Every file that is written in one go (VTK pieces, `.pvd` collections,
//! JSON summaries, charts) is written atomically: to a temporary sibling
//! first, then renamed over the target, so a reader never sees a half-written
//! file. `history.csv` is an append log flushed after every row.
//!
//! | file            | writer                                  |
//! |-----------------|-----------------------------------------|
//! | `*.vtu`         | [`write_mesh_vtu`], [`write_quadratic_vtu`], [`write_polylines_vtu`] |
//! | `series.pvd`    | [`Series`]                              |
//! | `history.csv`   | [`History`] ([`StepRecord`] rows)       |
//! | `timings.csv`   | [`TimingLog`] ([`TimingRecord`] rows)   |
//! | `summary.json`  | [`write_json_atomic`]                   |
//! | `*.png`, `*.svg`| [`line_chart`]                          |

mod atomic;
mod chart;
mod error;
mod history;
mod pvd;
mod summary;
mod vtk;

pub use atomic::*;
pub use chart::*;
pub use error::*;
pub use history::*;
pub use pvd::*;
pub use summary::*;
pub use vtk::*;
