#!/usr/bin/env bash
# Quick start 2: set up (with test tools), build, and run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --test
# The test build includes the MPI driver (ISOKIT_MPI) and its mpirun tests.
scripts/build.sh -DISOKIT_MPI=ON
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j "$jobs"
