#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (ISOKIT_SANITIZE=ON):
# configures build-asan (Debug at -O1: sanitizer reports with usable stacks at a bearable speed),
# builds only what the tests need (the test executables and the isokit command), runs ctest there.
# Any sanitizer report fails the test that triggered it (halt_on_error; leaks fail at exit).
# Scripted tests labelled browser, validator or slow (headless Chromium, glTF-Validator under
# Node) exercise file formats, not our memory safety, and are left to the plain configuration, as
# are those labelled install (they install the whole build, which this one builds only in part).
# The Python module is off here: an ASan-built extension cannot load into an uninstrumented python3.
#
# With clang available the build is clang's and also has ISOKIT_FUZZ=ON (coverage
# instrumentation, harmless without libFuzzer), so that tests/fuzz/run_fuzzers.sh can reuse its
# libraries: FUZZ_BUILD_DIR=build-asan tests/fuzz/run_fuzzers.sh (what .ci/run does).
#
#   scripts/sanitize.sh     Environment: SANITIZE_BUILD_DIR (default build-asan),
#                           SANITIZE_CXX (default clang++ if present, else c++)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SANITIZE_BUILD_DIR:-$root/build-asan}"
case "$build" in /*) ;; *) build="$root/$build" ;; esac
jobs=$(nproc 2>/dev/null || echo 2)
cxx="${SANITIZE_CXX:-$(command -v clang++ || echo c++)}"
fuzz=OFF
[[ "$(basename "$cxx")" == clang++* ]] && fuzz=ON

cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DISOKIT_SANITIZE=ON -DISOKIT_FUZZ="$fuzz" -DISOKIT_BUILD_TESTS=ON \
  -DISOKIT_PYTHON=OFF >/dev/null
# The test executables (one per module with sources), the fixture writers that scripted tests run
# (export_fixtures), and the CLI they drive; not benchmarks.
mapfile -t targets < <(cmake --build "$build" --target help | sed -n 's/^\.\.\. \(test_[a-z_]*\|[a-z_]*_fixtures\)$/\1/p')
cmake --build "$build" -j "$jobs" --target isokit "${targets[@]}"

export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
ctest --test-dir "$build" --output-on-failure -j "$jobs" -LE 'browser|validator|slow|install'
