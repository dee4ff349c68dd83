#!/usr/bin/env bash
# Sets up a fresh machine and runs the whole test suite (unit, integration,
# validation) in release mode.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --workspace --all-targets
cargo test --release --workspace
