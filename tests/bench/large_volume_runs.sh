#!/bin/sh
# Time and peak memory of one large volume in every out-of-core mode (BENCHMARKS.md, issue 13):
# in core (unless SKIP_CORE=1), streamed with --max-memory MEM, N blocks merged, mpirun -np R with
# --max-memory MEM a rank. One line per run: mode, wall s, user s, sys s, peak bytes (extract
# --json peak_bytes: VmHWM, the largest rank's under MPI; for blocks the largest block's), sha256.
# usage: tests/bench/large_volume_runs.sh ISOKIT VOLUME ISO MEM BLOCKS RANKS WORKDIR
set -eu
isokit=$1 vol=$2 iso=$3 mem=$4 blocks=$5 ranks=$6 work=$7
mkdir -p "$work"
js() { /usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"; }
timed() {  # timed NAME COMMAND...: runs it, prints wall user sys of it and its children
  name=$1
  shift
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$@" > "$work/$name.json"
  cat "$work/time"
}
line() { echo "$1 $2 $3 $(sha256sum "$4" | cut -c1-16)"; }
if [ "${SKIP_CORE:-0}" != 1 ]; then
  t=$(timed core nice -n 10 "$isokit" extract "$vol" --iso "$iso" -o "$work/out.ply" --json --quiet)
  line in-core "$t" "$(js "$work/core.json" peak_bytes)" "$work/out.ply"
fi
t=$(timed stream nice -n 10 "$isokit" extract "$vol" --iso "$iso" --stream --max-memory "$mem" -o "$work/out.ply" \
  --json --quiet)
line "streaming-$mem" "$t" "$(js "$work/stream.json" peak_bytes)" "$work/out.ply"
rm -rf "$work/parts"
i=0 peak=0 wall=0 user=0 sys=0
while [ $i -lt "$blocks" ]; do
  set -- $(timed block nice -n 10 "$isokit" extract "$vol" --iso "$iso" --block "$i/$blocks" --parts "$work/parts" \
    --max-memory "$mem" --json --quiet)
  wall=$(echo "$wall + $1" | bc) user=$(echo "$user + $2" | bc) sys=$(echo "$sys + $3" | bc)
  p=$(js "$work/block.json" peak_bytes)
  [ "$p" -gt "$peak" ] && peak=$p
  i=$(( i + 1 ))
done
t=$(timed merge nice -n 10 "$isokit" merge "$work/parts" -o "$work/out.ply" --json --quiet)
line "blocks-$blocks(sum)" "$wall $user $sys" "$peak" "$work/out.ply"
line "merge" "$t" "$(js "$work/merge.json" peak_bytes)" "$work/out.ply"
rm -rf "$work/parts"
t=$(timed mpi nice -n 10 mpirun --oversubscribe -np "$ranks" "$isokit" extract "$vol" --iso "$iso" --mpi \
  --max-memory "$mem" -o "$work/out.ply" --json --quiet)
line "mpirun-np$ranks" "$t" "$(js "$work/mpi.json" peak_bytes)" "$work/out.ply"
echo "vertices $(js "$work/mpi.json" vertices) triangles $(js "$work/mpi.json" triangles) bytes $(js "$work/mpi.json" bytes)"
rm -f "$work/out.ply"
