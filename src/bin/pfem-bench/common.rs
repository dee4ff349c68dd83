//! What the benchmarks share: the output folder, a scene's quiet copy, a
//! timed run, and writing files.

use crate::records::Summary;
use pfem::config::Scene;
use pfem::driver::{run, RunOptions};
use std::path::{Path, PathBuf};

/// A benchmark's copy of `base`: no VTK, no checkpoints, the first body at
/// particle spacing `spacing`.
pub fn quiet(base: &Scene, spacing: f64) -> Scene {
    let mut s = base.clone();
    s.output.vtk = false;
    s.output.checkpoint_every = 0;
    s.bodies[0].spacing = spacing;
    s
}

/// Where the benchmarks' runs write: `OUT/runs`, each run over the last.
pub fn runs_dir(out: &Path) -> PathBuf {
    out.join("runs")
}

/// Runs `scene` (loaded from `path`) in one process into [`runs_dir`]; its
/// summary or error, and its wall seconds either way.
pub fn run_scene(out: &Path, scene: &Scene, path: &Path) -> (Result<Summary, pfem::Error>, f64) {
    let opts = RunOptions {
        out: runs_dir(out),
        parts: 1,
        progress: false,
        resume: false,
    };
    let t = std::time::Instant::now();
    let result = run(scene, path, &opts, &pfem::parallel::Serial)
        .map(|s| Summary::from(s.expect("one process reports")));
    (result, t.elapsed().as_secs_f64())
}

/// [`run_scene`] for a benchmark that stops at the first failed run.
pub fn run_timed(out: &Path, scene: &Scene, path: &Path) -> Result<(Summary, f64), pfem::Error> {
    let (result, wall) = run_scene(out, scene, path);
    Ok((result?, wall))
}

/// Creates `dir` and its parents.
pub fn create_dir(dir: &Path) -> Result<(), pfem::Error> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))
}

/// Writes `contents` to `path`.
pub fn write_file(path: &Path, contents: impl AsRef<[u8]>) -> Result<(), pfem::Error> {
    std::fs::write(path, contents).map_err(io_err(path))
}

/// Writes a benchmark's markdown (its table, with any text around it) to
/// `OUT/NAME.md`; returns the path.
pub fn write_table(out: &Path, name: &str, text: &str) -> Result<PathBuf, pfem::Error> {
    let md = out.join(format!("{name}.md"));
    write_file(&md, text)?;
    Ok(md)
}

/// An I/O error on `path`, as the library reports one.
pub fn io_err(path: &Path) -> impl Fn(std::io::Error) -> pfem::Error + '_ {
    move |e| pfem::Error::Io {
        path: path.to_path_buf(),
        source: e,
    }
}
