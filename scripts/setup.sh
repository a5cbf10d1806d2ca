#!/usr/bin/env bash
# Makes sure the native build tools that HiGHS needs are present, then exports
# what cargo needs to find them. Source it (`. scripts/setup.sh`); the run and
# test scripts do.
#
# HiGHS (through the `highs` crate) builds from source with CMake and generates
# its bindings with bindgen, which needs libclang. When either is missing:
#   - as root, Debian's `cmake` and `libclang-dev` are installed with apt-get;
#   - otherwise (or when apt-get fails), the `cmake` and `libclang` wheels from
#     PyPI are installed into .tools/py in this checkout, and PATH and
#     LIBCLANG_PATH point there.
# MIXCONE_SETUP=pip forces the wheel route even as root (to test it, or on a
# machine without apt).

mixcone_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mixcone_tools="$mixcone_root/.tools/py"

mixcone_log() { printf 'setup: %s\n' "$*" >&2; }

mixcone_has_libclang() {
  # libclang.so or libclang-<version>.so (not libclang-cpp, which bindgen cannot use)
  compgen -G "$1/libclang.so*" >/dev/null || compgen -G "$1/libclang-[0-9]*.so*" >/dev/null
}

mixcone_find_libclang() {
  local dir
  if [ -n "${LIBCLANG_PATH:-}" ] && mixcone_has_libclang "$LIBCLANG_PATH"; then
    return 0
  fi
  for dir in /usr/lib/llvm-*/lib /usr/lib/x86_64-linux-gnu /usr/lib64 /usr/lib "$mixcone_tools/clang/native"; do
    if [ -d "$dir" ] && mixcone_has_libclang "$dir"; then
      export LIBCLANG_PATH="$dir"
      return 0
    fi
  done
  return 1
}

mixcone_use_private_tools() {
  if [ -d "$mixcone_tools" ]; then
    export PYTHONPATH="$mixcone_tools${PYTHONPATH:+:$PYTHONPATH}"
    export PATH="$mixcone_tools/bin:$PATH"
  fi
}

mixcone_have_tools() {
  command -v cmake >/dev/null 2>&1 && cmake --version >/dev/null 2>&1 && mixcone_find_libclang
}

mixcone_setup() {
  mixcone_use_private_tools
  if mixcone_have_tools; then
    return 0
  fi
  if [ "${MIXCONE_SETUP:-}" != pip ] && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    mixcone_log "installing cmake and libclang-dev with apt-get"
    mkdir -p "$mixcone_root/.tools"
    local log="$mixcone_root/.tools/apt.log"
    if { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq cmake libclang-dev; } >"$log" 2>&1; then
      mixcone_have_tools && return 0
    fi
    tail -n 5 "$log" >&2
    mixcone_log "apt-get did not provide them; trying PyPI wheels"
  fi
  local py
  py="$(command -v python3 || command -v python)" || { mixcone_log "need python3 with pip to fetch cmake and libclang"; return 1; }
  mixcone_log "installing the cmake and libclang wheels into $mixcone_tools"
  "$py" -m pip install --quiet --disable-pip-version-check --target "$mixcone_tools" cmake libclang >&2 || return 1
  mixcone_use_private_tools
  if mixcone_have_tools; then
    return 0
  fi
  mixcone_log "cmake or libclang still missing after installation"
  return 1
}

mixcone_setup || { mixcone_log "could not provide cmake and libclang"; return 1 2>/dev/null || exit 1; }
