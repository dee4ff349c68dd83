//! What a run may ask of the machine: memory and disk, known before
//! anything is allocated.
//!
//! Validation estimates, in O(1) per body, zone and rigid body, the work a
//! scene asks for — lattice points the fill scans, particles it keeps,
//! bytes the run holds and writes — and refuses a scene over its
//! [`Budget`] (docs/design.md §10). The budget is the
//! machine's: its memory (the cgroup limit where one is set, else
//! `MemTotal`), the free space where the output goes; a scene's `[limits]`
//! or the `--memory-gib` / `--disk-gib` flags replace either.
//!
//! The per-particle costs are measured peaks (`/usr/bin/time -v`, one
//! quasi-static step of the uniform Tresca footing): T6 used 54–56 kB per
//! particle from 1.5 × 10³ to 3.5 × 10⁴ particles (QDLDL and faer alike),
//! T3 17 kB; the constants below add about 15 %.

use crate::scene::{ElementKind, Limits};
use std::path::Path;

/// Peak memory per particle of a T6 run, bytes.
pub const T6_BYTES_PER_PARTICLE: f64 = 64e3;
/// Peak memory per particle of a T3 run, bytes.
pub const T3_BYTES_PER_PARTICLE: f64 = 20e3;
/// Memory any run holds besides its particles (binary, buffers), bytes.
pub const BASE_BYTES: f64 = 64e6;
/// Share of the machine's memory a run may plan to use.
pub const MEMORY_SHARE: f64 = 0.8;
/// Share of the free disk space a run may plan to fill.
pub const DISK_SHARE: f64 = 0.9;
/// Bytes per particle of one VTK frame (uncompressed, measured 267).
pub const FRAME_BYTES_PER_PARTICLE: f64 = 300.0;
/// Bytes of history.csv and timings.csv per step, plus per rigid body.
pub const ROW_BYTES: f64 = 400.0;
/// Per rigid body and step (history columns) or frame (its VTK piece).
pub const RIGID_ROW_BYTES: f64 = 200.0;
/// Lattice points the fill may scan per particle it may keep (a sliver
/// shape scans its bounding box, most of it outside), and at least
/// [`MIN_SCAN`] in all.
pub const SCAN_PER_PARTICLE: f64 = 20.0;
/// Scanning this many lattice points takes well under a second.
pub const MIN_SCAN: f64 = 1e7;

/// Where a budget figure comes from, for the message that refuses a scene.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// Measured on this machine (what was read).
    Machine(String),
    /// The scene's `[limits]` key.
    Scene,
    /// A command-line flag.
    Flag,
}

/// Memory and disk a run may plan to use, bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    /// Memory, bytes.
    pub memory: f64,
    /// Where `memory` comes from.
    pub memory_from: Source,
    /// Disk space for the output, bytes.
    pub disk: f64,
    /// Where `disk` comes from.
    pub disk_from: Source,
}

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

impl Budget {
    /// The budget of a run whose output goes to `out`: `flags` first, then
    /// the scene's `limits`, then the machine.
    pub fn resolve(limits: &Limits, flags: &Limits, out: &Path) -> Budget {
        let (memory, memory_from) = match (flags.memory_gib, limits.memory_gib) {
            (Some(g), _) => (g * GIB, Source::Flag),
            (None, Some(g)) => (g * GIB, Source::Scene),
            (None, None) => {
                let (bytes, what) = machine_memory();
                (MEMORY_SHARE * bytes, Source::Machine(what))
            }
        };
        let (disk, disk_from) = match (flags.disk_gib, limits.disk_gib) {
            (Some(g), _) => (g * GIB, Source::Flag),
            (None, Some(g)) => (g * GIB, Source::Scene),
            (None, None) => {
                let (bytes, what) = free_disk(out);
                (DISK_SHARE * bytes, Source::Machine(what))
            }
        };
        Budget {
            memory,
            memory_from,
            disk,
            disk_from,
        }
    }

    /// A budget that refuses nothing on work grounds (for tests of other
    /// checks).
    pub fn unlimited() -> Budget {
        Budget {
            memory: f64::INFINITY,
            memory_from: Source::Flag,
            disk: f64::INFINITY,
            disk_from: Source::Flag,
        }
    }

    /// The most particles a run with `element` fits in memory.
    pub fn particles(&self, element: ElementKind) -> f64 {
        let per = match element {
            ElementKind::T6 => T6_BYTES_PER_PARTICLE,
            ElementKind::T3 => T3_BYTES_PER_PARTICLE,
        };
        ((self.memory - BASE_BYTES) / per).max(0.0)
    }

    /// The most lattice points the fill may scan.
    pub fn scan(&self, element: ElementKind) -> f64 {
        (SCAN_PER_PARTICLE * self.particles(element)).max(MIN_SCAN)
    }
}

/// Bytes in GiB with 3 significant digits, for messages.
pub fn gib(bytes: f64) -> String {
    let g = bytes / GIB;
    if g >= 100.0 {
        format!("{g:.0} GiB")
    } else if g >= 0.01 {
        format!("{g:.3} GiB")
    } else {
        format!("{g:.2e} GiB")
    }
}

/// The machine's memory, bytes, and what it was read from: the cgroup
/// limit when one is set and smaller, else `MemTotal`; 8 GiB when neither
/// can be read.
fn machine_memory() -> (f64, String) {
    let total = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("MemTotal:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map(|kb| kb * 1024.0);
    let cgroup = [
        "/sys/fs/cgroup/memory.max",
        "/sys/fs/cgroup/memory/memory.limit_in_bytes",
    ]
    .iter()
    .find_map(|p| std::fs::read_to_string(p).ok())
    .and_then(|t| t.trim().parse::<f64>().ok());
    match (total, cgroup) {
        (Some(t), Some(c)) if c < t => (c, "the cgroup's memory limit".into()),
        (Some(t), _) => (t, "MemTotal in /proc/meminfo".into()),
        (None, Some(c)) => (c, "the cgroup's memory limit".into()),
        (None, None) => (8.0 * GIB, "an assumed 8 GiB (no /proc/meminfo)".into()),
    }
}

/// Free space for `out`, bytes: that of its nearest existing ancestor
/// (the directory itself when it exists, else the working directory).
fn free_disk(out: &Path) -> (f64, String) {
    let cwd = Path::new(".");
    let dir = out
        .ancestors()
        .find(|a| !a.as_os_str().is_empty() && a.is_dir())
        .unwrap_or(cwd);
    match statvfs_free(dir) {
        Some(bytes) => (bytes, format!("the free space at {}", dir.display())),
        None => (f64::INFINITY, "no limit (free space unknown)".into()),
    }
}

/// Bytes available to an unprivileged user on the file system of `dir`.
fn statvfs_free(dir: &Path) -> Option<f64> {
    let st = rustix::fs::statvfs(dir).ok()?;
    Some(st.f_bavail as f64 * st.f_frsize as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_before_scene_before_machine() {
        let scene = Limits {
            memory_gib: Some(2.0),
            disk_gib: None,
        };
        let flags = Limits {
            memory_gib: None,
            disk_gib: Some(3.0),
        };
        let b = Budget::resolve(&scene, &flags, Path::new("."));
        assert_eq!(b.memory, 2.0 * GIB);
        assert_eq!(b.memory_from, Source::Scene);
        assert_eq!(b.disk, 3.0 * GIB);
        assert_eq!(b.disk_from, Source::Flag);
        let flags = Limits {
            memory_gib: Some(1.0),
            disk_gib: None,
        };
        let b = Budget::resolve(&scene, &flags, Path::new("."));
        assert_eq!(b.memory, GIB);
        assert!(matches!(b.disk_from, Source::Machine(_)));
    }

    #[test]
    fn machine_memory_is_positive_and_finite() {
        let (m, _) = machine_memory();
        assert!(m.is_finite() && m > 0.0);
    }

    #[test]
    fn particles_follow_the_measured_cost() {
        let b = Budget {
            memory: BASE_BYTES + 64e3 * 1000.0,
            ..Budget::unlimited()
        };
        assert_eq!(b.particles(ElementKind::T6), 1000.0);
        assert_eq!(b.particles(ElementKind::T3), 3200.0);
        assert_eq!(b.scan(ElementKind::T6), MIN_SCAN);
    }
}
