#!/usr/bin/env bash
# Sets up a fresh machine, builds pfem and runs the default scene (Prandtl's
# footing on Tresca soil). Results: out/footing_tresca/{series.pvd,*.vtu,history.csv,summary.json}.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release
target/release/pfem run "${1:-configs/footing_tresca.toml}" --out "${2:-out/footing_tresca}" --overwrite
