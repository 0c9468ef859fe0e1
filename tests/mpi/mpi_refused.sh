#!/bin/sh
# A build without ISOKIT_MPI refuses extract --mpi as bad usage (exit 2), saying how to get it, and
# writes nothing.
# usage: mpi_refused.sh ISOKIT WORKDIR
set -eu
isokit=$1
out="$2/mpi-refused"
rm -rf "$out"
mkdir -p "$out"
set +e
"$isokit" extract "$2/volumes/grains.nrrd" --iso 128 --mpi -o "$out/x.ply" 2> "$out/stderr"
code=$?
set -e
test $code -eq 2 || { cat "$out/stderr"; echo "FAIL: exit $code, expected 2"; exit 1; }
grep -q "built without MPI; configure with -DISOKIT_MPI=ON" "$out/stderr" || { cat "$out/stderr"; echo "FAIL: message"; exit 1; }
test ! -e "$out/x.ply" || { echo "FAIL: an output was written"; exit 1; }
echo "ok: --mpi refused without ISOKIT_MPI"
rm -rf "$out"
