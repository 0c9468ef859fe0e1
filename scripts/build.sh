#!/usr/bin/env bash
# Configures and builds isokit in build/ (Release, with the tests). Extra arguments go to cmake's
# configure step; BUILD_TARGETS="isokit ..." builds only those targets (the demo needs just the
# command). Idempotent: a second run only rebuilds what changed. In CI ($CI set) warnings are
# errors (ISOKIT_WERROR=ON).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
ci=()
[ -n "${CI:-}" ] && ci=(-DISOKIT_WERROR=ON)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${ci[@]}" "$@" >/dev/null
targets=()
for t in ${BUILD_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build build -j "$jobs" "${targets[@]}"
