#!/usr/bin/env bash
# The main job: builds mixcone and solves the example model, printing the answer.
# Brings the native build tools first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/setup.sh
cargo run --release --locked --example quickstart -- "$@"
