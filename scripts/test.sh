#!/usr/bin/env bash
# Sets up a fresh machine (OpenMPI and python's vtk included), checks
# formatting, lints with clippy (warnings are errors), checks that no two
# modules import each other, and runs the whole test suite in release mode:
# first everything built without MPI — the unit tests, then the test
# binaries tests/integration (the code's own promises), tests/validation
# (published values, each test under about a minute) and
# tests/validation_long (the runs of a minute or more), and the benchmark
# crate's fuzz test (scripts/bench/tests/fuzz.rs, which runs the
# target/release/pfem built first) — then the two-rank
# tests with the `mpi` feature (`mpirun -n 2` against one process;
# tests/mpi_ranks.rs, which Cargo builds only with that feature).
set -euo pipefail
cd "$(dirname "$0")/.."
PFEM_MPI=1 scripts/setup.sh
cargo fmt --all -- --check
cargo clippy --release --workspace --all-targets -- -D warnings
python3 scripts/module_graph.py >/dev/null
cargo build --release --workspace --all-targets
cargo test --release --workspace
cargo test --release --features mpi --test mpi_ranks
