#!/usr/bin/env bash
# Runs every model-file reader under libFuzzer (cargo-fuzz) for a bounded
# number of inputs each. Usage: scripts/fuzz.sh [RUNS] [TARGET...]
#   RUNS     inputs per target (default 100000)
#   TARGET   read_cbf, read_mps, read_json (default: all three)
# Needs the nightly toolchain (rustup) and cargo-fuzz (installed when missing).
# The corpus starts from fuzz/seeds/ and tests/data/instances.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/setup.sh

runs="${1:-100000}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(read_cbf read_mps read_json)

command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
for t in "${targets[@]}"; do
    corpus="fuzz/corpus/$t"
    mkdir -p "$corpus"
    cp -n fuzz/seeds/"$t"/* "$corpus"/
    case "$t" in
        read_cbf) ext=cbf ;;
        read_mps) ext=mps ;;
        *) ext="" ;;
    esac
    if [ -n "$ext" ] && [ -d tests/data/instances ]; then
        find tests/data/instances -name "*.$ext" -size -200k -exec cp -n {} "$corpus"/ \;
    fi
    echo "== fuzz $t: $runs runs"
    cargo +nightly fuzz run "$t" "$corpus" -- -runs="$runs" -max_len=65536
done
