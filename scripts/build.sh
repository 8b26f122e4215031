#!/usr/bin/env bash
# Configures (once) and builds maglev in build/ (Release). Fast when nothing changed.
# MAGLEV_BUILD_DIR: another build folder; MAGLEV_CMAKE_ARGS: its configuration (scripts/test.sh --sanitize).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${MAGLEV_BUILD_DIR:-$root/build}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" ${MAGLEV_CMAKE_ARGS:--DCMAKE_BUILD_TYPE=Release} >/dev/null
fi
cmake --build "$build" -j "$(nproc)" "$@" | grep -vE '^\[ *[0-9]+%\] (Building|Linking|Built)|^(Consolidate|Scanning)' || true
test "${PIPESTATUS[0]}" -eq 0
