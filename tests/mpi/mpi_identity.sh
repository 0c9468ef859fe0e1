#!/bin/sh
# One volume, one filter: `mpirun -np N isokit extract --mpi` writes the in-core file (sha256) for
# N = 1, 2, 3, 4 ranks, reports mode "mpi" and the ranks' largest peak memory, and leaves no
# temporary file behind.
# usage: mpi_identity.sh ISOKIT MPIEXEC WORKDIR CASE FILTER     (CASE: blobs | waves)
set -eu
isokit=$1
mpiexec=$2
work=$3
case=$4
filter=$5
out="$work/mpi-$case-$(echo "$filter" | tr ':' '_')"
rm -rf "$out"
mkdir -p "$out"
case $case in
  blobs) vol="$work/volumes/blobs.nrrd"; iso=8000; raw="" ;;
  waves) vol="$work/volumes/waves.raw"; iso=0.2; raw="--dims 64,64,1000 --type f32 --spacing 1,1,0.5" ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
fail() { echo "FAIL: $*"; exit 1; }
sha() { sha256sum "$1" | cut -d' ' -f1; }
js() { python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"; }

# shellcheck disable=SC2086
"$isokit" extract "$vol" $raw --iso "$iso" --gradient "$filter" --quiet -o "$out/core.ply"
ref=$(sha "$out/core.ply")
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
  rm "$out/mpi.ply"
done
test -z "$(ls -A "$out" | grep -v -e '^core.ply$' -e '^mpi.json$')" || fail "a temporary was left: $(ls -A "$out")"
echo "ok: $case $filter, identical for 1 to 4 ranks"
rm -rf "$out"
