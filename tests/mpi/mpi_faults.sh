#!/bin/sh
# The failures of extract --mpi: a rank killed half way through makes mpirun exit non-zero within
# 30 s and leaves an existing output untouched; a full disk (ulimit -f) fails cleanly, leaving no
# output and no temporary; what --mpi cannot do is refused (usage errors exit 2); an isokit without
# its isokit-mpi says so.
# usage: mpi_faults.sh ISOKIT MPIEXEC WORKDIR
set -eu
isokit=$1
mpiexec=$2
work=$3
vol="$work/volumes/blobs.nrrd"
out="$work/mpi-faults"
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/../stream/helpers.sh"
only() {  # only NAMES...: the folder holds exactly these files (no temporary left)
  left=$(ls -A "$out" | grep -v -x -e stdout -e stderr -e mpirun.log "$@" || true)
  test -z "$left" || fail "left behind: $left"
}

# A rank killed once the emit pass has begun (the temporary output exists): the job ends non-zero
# within 30 s, the old output stays. The cross smoothing stretches the emit pass to ~2 s: without
# it the pass took 0.05-0.09 s on an idle machine, under the 0.1 s poll below, and the job had
# ended before the temporary was ever seen.
echo old > "$out/out.ply"
"$mpiexec" --oversubscribe -np 2 "$isokit" extract "$vol" --iso 8000 --gradient goss:4:65 --cross-sigma 2 \
  --max-memory 100M --threads 1 --mpi -o "$out/out.ply" > "$out/mpirun.log" 2>&1 &
job=$!
n=0
until ls -A "$out" | grep -q '^\.out\.ply\.tmp-'; do
  n=$(( n + 1 ))
  test $n -lt 1200 || { kill $job; fail "no temporary output after 120 s"; }
  kill -0 $job 2> /dev/null || { cat "$out/mpirun.log"; fail "mpirun ended before the emit pass"; }
  sleep 0.1
done
# mpirun's children are the ranks (plm isolated); /proc, as a minimal root has no ps.
victim=$(cat /proc/$job/task/*/children | tr ' ' '\n' | grep . | tail -n 1)
test -n "$victim" || fail "no rank process under mpirun ($job)"
start=$(date +%s)
kill -9 $victim
set +e
wait $job
code=$?
set -e
secs=$(( $(date +%s) - start ))
test $code -ne 0 || fail "mpirun exited 0 after a rank was killed"
test $secs -le 30 || fail "mpirun took $secs s to end after a rank was killed"
test "$(cat "$out/out.ply")" = old || fail "the killed job changed the existing output"
echo "killed rank $victim: mpirun exit $code after $secs s, the old output untouched"
rm -f "$out"/.out.ply.tmp-*  # a killed job cannot remove its temporary; the next run makes a new one

# A file-size limit of 20000 blocks (10 MB: enough for MPI's own shared-memory files, which need
# a few MB, far less than the 44 MB mesh of the grains): the ranks' writes fail, every rank
# learns it in the final agreement; no output, no temporary.
expect 1 "full.ply: write failed" sh -c "ulimit -f 20000; exec \"\$0\" --oversubscribe -np 2 \"\$1\" extract \
  \"\$2\" --iso 128 --mpi -o \"\$3\" --quiet" "$mpiexec" "$isokit" "$work/volumes/grains.nrrd" "$out/full.ply"
test ! -e "$out/full.ply" || fail "a failed write left full.ply"
only -e out.ply

# What --mpi cannot do, refused before any voxel is read.
expect 2 "--block writes one part" "$mpiexec" -np 1 "$isokit" extract "$vol" --iso 8000 --mpi --block 0/2 \
  --parts "$out/p"
expect 2 "samples are made in memory" "$mpiexec" -np 1 "$isokit" extract sample:sphere --mpi -o "$out/x.ply"
head -c 64 /dev/zero > "$out/flat.raw"  # 4 x 4 x 4 u8: 3 cell rows
expect 1 "run at most 3 ranks" "$mpiexec" --oversubscribe -np 4 "$isokit" extract "$out/flat.raw" --dims 4,4,4 \
  --type u8 --iso 1 --mpi -o "$out/x.ply"
rm "$out/flat.raw"
only -e out.ply

# isokit hands a --mpi rank over to isokit-mpi, the program beside it; an isokit copied without it
# says so (exit 1) and writes nothing.
mkdir "$out/alone"
cp "$isokit" "$out/alone/isokit"
expect 1 "isokit-mpi" "$mpiexec" -np 1 "$out/alone/isokit" extract "$vol" --iso 8000 --mpi -o "$out/x.ply"
rm -r "$out/alone"
only -e out.ply
echo "ok: every --mpi fault handled cleanly"
rm -rf "$out"
