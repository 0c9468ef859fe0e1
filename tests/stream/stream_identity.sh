#!/bin/sh
# One volume, one filter: the same file (sha256) in core, streamed at two --max-memory values, with
# 1 and 2 threads, and merged from N = 1, 2, 5, 17 blocks, as PLY and GLB. For the closed surface
# (blobs) every output also has 0 boundary edges and a consistent orientation.
# usage: stream_identity.sh ISOKIT WORKDIR CASE FILTER     (CASE: blobs | waves | grains)
set -eu
isokit=$1
work=$2
case=$3
filter=$4
here=$(dirname "$0")
out="$work/$case-$(echo "$filter" | tr ':' '_')"
rm -rf "$out"
mkdir -p "$out"
. "$here/helpers.sh"
stream_case "$case"
# shellcheck disable=SC2086
run() { "$isokit" "$@" $raw --iso "$iso" --gradient "$filter" --quiet; }

run extract "$vol" -o "$out/core.ply"
run extract "$vol" -o "$out/core.glb"
ref_ply=$(sha "$out/core.ply")
ref_glb=$(sha "$out/core.glb")
test "$(head -c 3 "$out/core.ply")" = "ply" || fail "no PLY written"

# shellcheck disable=SC2086
"$isokit" plan "$vol" $raw --gradient "$filter" --blocks 1 --json > "$out/plan.json"
min=$(js "$out/plan.json" minimum_memory)
small=$(( min / 1048576 + 8 ))M
large=$(( min / 1048576 + 48 ))M
for mem in "$small" "$large"; do
  for threads in 1 2; do
    run extract "$vol" --stream --max-memory "$mem" --threads "$threads" -o "$out/s.ply" --json > "$out/s.json"
    test "$(js "$out/s.json" mode)" = streaming || fail "mode is not streaming"
    test "$(sha "$out/s.ply")" = "$ref_ply" || fail "streamed PLY at $mem, $threads threads differs from in-core"
    peak=$(js "$out/s.json" peak_bytes)
    echo "streamed $mem $threads threads: $(js "$out/s.json" slabs) slabs, VmHWM $peak"
  done
done
run extract "$vol" --stream --max-memory "$small" -o "$out/s.glb"
test "$(sha "$out/s.glb")" = "$ref_glb" || fail "streamed GLB differs from in-core"

for n in 1 2 5 17; do
  rm -rf "$out/parts"
  i=0
  while [ $i -lt $n ]; do
    run extract "$vol" --block "$i/$n" --parts "$out/parts" --threads $(( i % 2 + 1 ))
    i=$(( i + 1 ))
  done
  "$isokit" merge "$out/parts" -o "$out/m.ply" --quiet
  "$isokit" merge "$out/parts" -o "$out/m.glb" --quiet
  test "$(sha "$out/m.ply")" = "$ref_ply" || fail "$n blocks merged to PLY differ from in-core"
  test "$(sha "$out/m.glb")" = "$ref_glb" || fail "$n blocks merged to GLB differ from in-core"
  if [ "$case" = blobs ]; then
    b=$(python3 "$here/ply_boundary.py" "$out/m.ply") || fail "$n blocks: inconsistent orientation"
    test "$b" = 0 || fail "$n blocks: $b boundary edges on a closed surface"
  fi
done
triangles=$(js "$out/s.json" triangles)
test "$triangles" -gt 1000 || fail "only $triangles triangles: the test surface is too small to mean anything"
echo "ok: $case $filter, $triangles triangles, identical in every mode"
rm -rf "$out"
