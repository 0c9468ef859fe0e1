#!/bin/sh
# Dividing cubes out of core: `isokit points` writes the in-core file (sha256) streamed at two
# --max-memory values with 1 and 2 threads, merged from N = 1, 2, 5, 17 blocks, and (given MPIEXEC)
# under `mpirun -np 1..4 ... --mpi`, as PLY and GLB. The PLY is a point cloud (no face element).
# usage: points_identity.sh ISOKIT WORKDIR CASE FILTER SMALL LARGE [MPIEXEC] [-- POINT OPTIONS...]
#   SMALL, LARGE: the two --max-memory values (SMALL must split the volume into several slabs)
set -eu
isokit=$1
work=$2
case=$3
filter=$4
small=$5
large=$6
shift 6
mpiexec=""
if [ $# -gt 0 ] && [ "$1" != "--" ]; then mpiexec=$1; shift; fi
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
out="$work/points-$case-$(echo "$filter" | tr ':' '_')"
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/helpers.sh"
stream_case "$case"
raw=$(echo "$raw" | sed 's/--spacing/--voxel-spacing/')  # points' --spacing is the point spacing
# shellcheck disable=SC2086
run() { "$isokit" points "$vol" $raw --iso "$iso" --gradient "$filter" "$@"; }

run "$@" -o "$out/core.ply" --json > "$out/core.json"
run "$@" -o "$out/core.glb" > /dev/null
ref_ply=$(sha "$out/core.ply")
ref_glb=$(sha "$out/core.glb")
points=$(js "$out/core.json" points)
test "$points" -gt 1000 || fail "only $points points: the test set is too small to mean anything"
head -c 600 "$out/core.ply" | grep -q "element face" && fail "the point cloud's PLY has a face element"

for mem in "$small" "$large"; do
  for threads in 1 2; do
    run "$@" --stream --max-memory "$mem" --threads "$threads" -o "$out/s.ply" --json > "$out/s.json"
    test "$(js "$out/s.json" mode)" = streaming || fail "mode is not streaming"
    test "$(js "$out/s.json" points)" = "$points" || fail "streamed at $mem: $(js "$out/s.json" points) points, not $points"
    test "$(sha "$out/s.ply")" = "$ref_ply" || fail "streamed PLY at $mem, $threads threads differs from in-core"
    peak=$(js "$out/s.json" peak_bytes)
    estimate=$(js "$out/s.json" estimate_bytes)
    budget=$(( ${mem%M} * 1048576 ))
    # (not under the sanitizers, whose shadow memory the peak includes)
    [ -n "${ISOKIT_SANITIZED:-}" ] || test "$peak" -le "$budget" || fail "streamed at $mem: VmHWM $peak is over the budget"
    test "$estimate" -le "$budget" || fail "streamed at $mem: the formula's $estimate is over the budget"
    echo "streamed $mem $threads threads: $(js "$out/s.json" slabs) slabs, VmHWM $peak, formula $estimate"
  done
done
run "$@" --stream --max-memory "$small" -o "$out/s.ply" --json > "$out/small.json"
test "$(js "$out/small.json" slabs)" -gt 1 || fail "--max-memory $small did not split the volume"
run "$@" --stream --max-memory "$small" -o "$out/s.glb" > /dev/null
test "$(sha "$out/s.glb")" = "$ref_glb" || fail "streamed GLB differs from in-core"

for n in 1 2 5 17; do
  rm -rf "$out/parts"
  i=0
  while [ $i -lt $n ]; do
    run "$@" --block "$i/$n" --parts "$out/parts" --threads $(( i % 2 + 1 )) > /dev/null
    i=$(( i + 1 ))
  done
  "$isokit" merge "$out/parts" -o "$out/m.ply" > /dev/null
  "$isokit" merge "$out/parts" -o "$out/m.glb" > /dev/null
  test "$(sha "$out/m.ply")" = "$ref_ply" || fail "$n blocks merged to PLY differ from in-core"
  test "$(sha "$out/m.glb")" = "$ref_glb" || fail "$n blocks merged to GLB differ from in-core"
done

if [ -n "$mpiexec" ]; then
  for np in 1 2 3 4; do
    "$mpiexec" --oversubscribe -np $np "$isokit" points "$vol" $raw --iso "$iso" --gradient "$filter" "$@" --mpi \
      -o "$out/mpi.ply" --json > "$out/mpi.json" || fail "mpirun -np $np failed"
    test "$(sha "$out/mpi.ply")" = "$ref_ply" || fail "-np $np: the MPI file differs from the in-core one"
    test "$(js "$out/mpi.json" mode)" = mpi || fail "-np $np: mode is not mpi"
    "$mpiexec" --oversubscribe -np $np "$isokit" points "$vol" $raw --iso "$iso" --gradient "$filter" "$@" --mpi \
      -o "$out/mpi.glb" > /dev/null || fail "mpirun -np $np (GLB) failed"
    test "$(sha "$out/mpi.glb")" = "$ref_glb" || fail "-np $np: the MPI GLB differs from the in-core one"
  done
fi
echo "ok: points of $case $filter $*, $points points, identical in every mode"
rm -rf "$out"
