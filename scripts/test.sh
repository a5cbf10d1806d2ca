#!/usr/bin/env bash
# The whole test suite: formatting, lints, rustdoc, unit, integration and doc tests.
# Brings the native build tools first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/setup.sh
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
# the modelling layer with Clarabel alone builds without CMake (no HiGHS)
cargo build -p mixcone --no-default-features --features clarabel --locked
# rustdoc on every public item, links resolved, no warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked
cargo test --workspace --locked
