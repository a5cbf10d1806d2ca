#!/usr/bin/env bash
# The main job: builds mixcone and plans a grasp of the built-in prism with the
# 3-finger gripper (12 samples, N = 2), writing result.json and pictures to results/.
# Brings the native build tools first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/setup.sh
cargo run --release --locked -p mixcone-grasp --bin mixcone-grasp -- plan --points 12 --cells 2 --out results "$@"
