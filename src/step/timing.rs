//! Wall seconds per phase of a step, gathered through scope guards.

use std::cell::Cell;
use std::time::Instant;

/// Wall seconds per phase of a step.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Timings {
    /// Partition, spacing, Delaunay, alpha shape, elements, boundary.
    pub mesh: f64,
    /// Element and contact assembly, gather.
    pub assemble: f64,
    /// Clarabel and the fields read back from its solution (rank 0; the
    /// other ranks wait here).
    pub solve: f64,
    /// VTK and CSV.
    pub output: f64,
}

impl Timings {
    /// Adds `other` phase by phase.
    pub fn add(&mut self, other: &Timings) {
        self.mesh += other.mesh;
        self.assemble += other.assemble;
        self.solve += other.solve;
        self.output += other.output;
    }

    /// The four phases in order: mesh, assemble, solve, output.
    pub fn as_array(&self) -> [f64; 4] {
        [self.mesh, self.assemble, self.solve, self.output]
    }
}

/// A phase of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Partition and remesh.
    Mesh,
    /// Assembly and gather.
    Assemble,
    /// Solve and recovery.
    Solve,
    /// Output.
    Output,
}

/// Accumulates the seconds of the scopes opened on it; shared by reference
/// between the phases of one step (attempts retried with Δt/2 and every
/// pass of the pressure iteration included).
#[derive(Debug, Default)]
pub struct Timer {
    seconds: [Cell<f64>; 4],
}

impl Timer {
    /// Opens a scope: its wall time counts in `phase` when the guard drops.
    pub fn scope(&self, phase: Phase) -> Scope<'_> {
        Scope {
            cell: &self.seconds[phase as usize],
            start: Instant::now(),
        }
    }

    /// Runs `f` inside a scope of `phase`.
    pub fn time<T>(&self, phase: Phase, f: impl FnOnce() -> T) -> T {
        let _scope = self.scope(phase);
        f()
    }

    /// The seconds so far.
    pub fn timings(&self) -> Timings {
        let s = |p: Phase| self.seconds[p as usize].get();
        Timings {
            mesh: s(Phase::Mesh),
            assemble: s(Phase::Assemble),
            solve: s(Phase::Solve),
            output: s(Phase::Output),
        }
    }
}

/// A running timer scope (see [`Timer::scope`]).
#[derive(Debug)]
pub struct Scope<'a> {
    cell: &'a Cell<f64>,
    start: Instant,
}

impl Drop for Scope<'_> {
    fn drop(&mut self) {
        self.cell
            .set(self.cell.get() + self.start.elapsed().as_secs_f64());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scopes_add_into_their_phase_only() {
        let timer = Timer::default();
        timer.time(Phase::Assemble, || {
            std::thread::sleep(std::time::Duration::from_millis(20))
        });
        {
            let _s = timer.scope(Phase::Assemble);
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let t = timer.timings();
        assert!(t.assemble >= 0.04, "{t:?}");
        assert_eq!((t.mesh, t.solve, t.output), (0.0, 0.0, 0.0));
    }
}
