#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ISOKIT_FUZZ=ON) if needed and runs each for a bounded time,
# two at a time. Fails on any crash, leak, timeout, out-of-memory or sanitizer report, and on any
# harness that does not build. Also replays the saved regression inputs tests/data/regressions/<h>-*.
#
#   tests/fuzz/run_fuzzers.sh [harness ...]      (default: all nine)
# Environment: FUZZ_BUILD_DIR (default build-fuzz), FUZZ_SECONDS per harness (default 30),
#              FUZZ_JOBS harnesses in parallel (default 2).
# New inputs go to $FUZZ_BUILD_DIR/fuzz/work/<h>/ (the seed corpus in git stays as it is); a crashing
# input is saved as $FUZZ_BUILD_DIR/fuzz/artifacts/<h>-crash-*; the per-harness figures go to
# $FUZZ_BUILD_DIR/fuzz/summary.txt.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
case "$build" in /*) ;; *) build="$root/$build" ;; esac
seconds="${FUZZ_SECONDS:-30}"
jobs="${FUZZ_JOBS:-2}"
all=(nrrd metaimage nifti slice_stack raw ply gltf volume_spec filter_name)
if (($#)); then harnesses=("$@"); else harnesses=("${all[@]}"); fi

# A build dir configured otherwise (scripts/sanitize.sh's build-asan, which has ISOKIT_FUZZ=ON
# with clang) is reused as it is: only the harnesses are built.
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DISOKIT_FUZZ=ON -DISOKIT_BUILD_TESTS=OFF >/dev/null
fi
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target "${targets[@]}"

bin="$build/fuzz"
work="$bin/work"
artifacts="$bin/artifacts"
logs="$bin/logs"
mkdir -p "$work" "$artifacts" "$logs"
# Each input is written to a file: on tmpfs that costs microseconds, on a journalled disk
# milliseconds (an ext4 truncate per input cuts the rate tenfold).
if [[ -d /dev/shm && -w /dev/shm ]]; then scratch="$(mktemp -d -p /dev/shm)"; else scratch="$(mktemp -d)"; fi
trap 'rm -rf "$scratch"' EXIT

run_one() {
  local h="$1"
  mkdir -p "$work/$h"
  # TMPDIR: the harness's scratch folder lands here and is removed with it, even after a crash.
  local rc=0
  TMPDIR="$scratch" "$bin/fuzz_$h" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -print_final_stats=1 -use_value_profile=1 -artifact_prefix="$artifacts/$h-" \
    "$work/$h" "$root/tests/fuzz/corpus/$h" >"$logs/$h.log" 2>&1 || rc=$?
  echo "$rc" >"$logs/$h.rc"
}

start=$(date +%s)
running=0
for h in "${harnesses[@]}"; do
  run_one "$h" &
  running=$((running + 1))
  if ((running >= jobs)); then wait -n || true; running=$((running - 1)); fi
done
wait || true
elapsed=$(( $(date +%s) - start ))

failed=0
summary="$bin/summary.txt"
printf '%-12s %12s %8s %10s %8s %s\n' harness executions seconds exec/s corpus result >"$summary"
for h in "${harnesses[@]}"; do
  rc=$(cat "$logs/$h.rc" 2>/dev/null || echo 99)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$logs/$h.log" | tail -1)
  secs=$(sed -n 's/.*Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$logs/$h.log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$logs/$h.log" | tail -1)
  files=$(find "$work/$h" -type f | wc -l)
  result=ok
  if [[ "$rc" != 0 ]] || grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|SUMMARY: ' "$logs/$h.log"; then
    result="FAILED (exit $rc, log $logs/$h.log)"
    failed=1
  fi
  printf '%-12s %12s %8s %10s %8s %s\n' "$h" "${execs:-?}" "${secs:-?}" "${rate:-?}" "$files" "$result" >>"$summary"
done

# Inputs that once crashed a harness must keep passing.
shopt -s nullglob
for h in "${harnesses[@]}"; do
  saved=("$root"/tests/data/regressions/"$h"-*)
  ((${#saved[@]})) || continue
  if ! TMPDIR="$scratch" "$bin/fuzz_$h" -rss_limit_mb=2048 -timeout=10 "${saved[@]}" >"$logs/$h.replay.log" 2>&1; then
    echo "regression replay FAILED for $h (log $logs/$h.replay.log)" >>"$summary"
    failed=1
  fi
done
echo "wall time: ${elapsed}s for ${#harnesses[@]} harnesses x ${seconds}s, $jobs at a time" >>"$summary"
cat "$summary"
if ((failed)); then
  for h in "${harnesses[@]}"; do
    [[ "$(cat "$logs/$h.rc" 2>/dev/null)" == 0 ]] || { echo "---- $h"; grep -m1 -A30 -E 'ERROR|runtime error|deadly|violated' "$logs/$h.log" || tail -30 "$logs/$h.log"; }
  done
  exit 1
fi
