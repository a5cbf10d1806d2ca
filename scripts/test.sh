#!/usr/bin/env bash
# The whole test suite: formatting, lints, unit, integration and doc tests.
# Brings the native build tools first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/setup.sh
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked
