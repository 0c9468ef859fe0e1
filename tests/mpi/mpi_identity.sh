#!/bin/sh
# One volume, one filter: `mpirun -np N isokit extract --mpi` writes the in-core file (sha256) for
# N = 1, 2, 3, 4 ranks, as PLY (every rank writes its part with MPI-IO) and GLB (gathered on rank
# 0), reports mode "mpi" and the ranks' largest peak memory, and leaves no temporary file behind.
# usage: mpi_identity.sh ISOKIT MPIEXEC WORKDIR CASE FILTER     (CASE: blobs | waves | grains)
set -eu
isokit=$1
mpiexec=$2
work=$3
case=$4
filter=$5
out="$work/mpi-$case-$(echo "$filter" | tr ':' '_')"
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/../stream/helpers.sh"
stream_case "$case"
# shellcheck disable=SC2086
"$isokit" extract "$vol" $raw --iso "$iso" --gradient "$filter" --quiet -o "$out/core.ply"
# shellcheck disable=SC2086
"$isokit" extract "$vol" $raw --iso "$iso" --gradient "$filter" --quiet -o "$out/core.glb"
ref=$(sha "$out/core.ply")
ref_glb=$(sha "$out/core.glb")
for np in 1 2 3 4; do
  # shellcheck disable=SC2086
  "$mpiexec" --oversubscribe -np $np "$isokit" extract "$vol" $raw --iso "$iso" --gradient "$filter" --mpi \
    -o "$out/mpi.ply" --json > "$out/mpi.json" || fail "mpirun -np $np failed"
  test "$(sha "$out/mpi.ply")" = "$ref" || fail "-np $np: the MPI file differs from the in-core one"
  test "$(js "$out/mpi.json" mode)" = mpi || fail "-np $np: mode is not mpi"
  test "$(js "$out/mpi.json" ranks)" = $np || fail "-np $np: ranks is not $np"
  peak=$(js "$out/mpi.json" peak_bytes)
  test "$peak" -gt 1000000 || fail "-np $np: peak_bytes $peak is not a process's peak memory"
  echo "-np $np: same sha256, $(js "$out/mpi.json" slabs) slabs, $(js "$out/mpi.json" collective_writes) collective writes, largest VmHWM $peak"
  # shellcheck disable=SC2086
  "$mpiexec" --oversubscribe -np $np "$isokit" extract "$vol" $raw --iso "$iso" --gradient "$filter" --mpi \
    -o "$out/mpi.glb" --quiet || fail "mpirun -np $np (GLB) failed"
  test "$(sha "$out/mpi.glb")" = "$ref_glb" || fail "-np $np: the MPI GLB differs from the in-core one"
  rm "$out/mpi.ply" "$out/mpi.glb"
done
test -z "$(ls -A "$out" | grep -v -e '^core.ply$' -e '^core.glb$' -e '^mpi.json$')" || fail "a temporary was left: $(ls -A "$out")"
echo "ok: $case $filter, PLY and GLB identical for 1 to 4 ranks"
rm -rf "$out"
