#!/usr/bin/env bash
# Configures and builds isokit in build/ (Release, with the tests). Extra arguments go to cmake's
# configure step; BUILD_TARGETS="isokit ..." builds only those targets (the demo needs just the
# command). Idempotent: a second run only rebuilds what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
targets=()
for t in ${BUILD_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build build -j "$jobs" "${targets[@]}"
