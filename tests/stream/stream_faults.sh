#!/bin/sh
# The failures of the out-of-core modes: merge refuses missing, duplicated, corrupt, truncated,
# altered and mismatched parts (naming the part, leaving an existing output untouched); a full disk
# (ulimit -f) fails cleanly; a budget below one slab is refused naming the minimum; usage errors.
# usage: stream_faults.sh ISOKIT WORKDIR
set -eu
isokit=$1
work=$2
vol="$work/volumes/grains.nrrd"
out="$work/faults"
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/helpers.sh"
blocks() {  # blocks DIR ISO: all 5 blocks of the grains volume
  i=0
  while [ $i -lt 5 ]; do
    "$isokit" extract "$vol" --iso "$2" --block "$i/5" --parts "$1" --quiet
    i=$(( i + 1 ))
  done
}
fresh() { rm -rf "$out/p"; cp -r "$out/good" "$out/p"; }
blocks "$out/good" 128
blocks "$out/other" 100
echo old > "$out/m.ply"

fresh; rm "$out/p/part-00002-of-00005.isopart"
expect 1 "part-00002-of-00005.isopart (block 2 of 5) is missing" "$isokit" merge "$out/p" -o "$out/m.ply"
fresh; cp "$out/p/part-00001-of-00005.isopart" "$out/p/copy.isopart"
expect 1 "block 1 again" "$isokit" merge "$out/p" -o "$out/m.ply"
fresh; part="$out/p/part-00003-of-00005.isopart"
size=$(wc -c < "$part")
printf 'X' | dd of="$part" bs=1 seek=$(( size - 7 )) conv=notrunc 2> /dev/null
expect 1 "part-00003-of-00005.isopart: triangle data is corrupt" "$isokit" merge "$out/p" -o "$out/m.ply"
fresh; truncate -s -5 "$out/p/part-00004-of-00005.isopart"
expect 1 "part-00004-of-00005.isopart: .*truncated" "$isokit" merge "$out/p" -o "$out/m.ply"
fresh; sed -i '2s/"triangles":/"triangles":1/' "$out/p/part-00000-of-00005.isopart"
expect 1 "part-00000-of-00005.isopart: part header is corrupt" "$isokit" merge "$out/p" -o "$out/m.ply"
fresh; cp "$out/other/part-00003-of-00005.isopart" "$out/p/"
expect 1 "part-00003-of-00005.isopart: made with other parameters" "$isokit" merge "$out/p" -o "$out/m.ply"
test "$(cat "$out/m.ply")" = old || fail "a refused merge changed the existing output"
fresh
"$isokit" merge "$out/p" -o "$out/m.ply" --quiet
"$isokit" extract "$vol" --iso 128 -o "$out/core.ply" --quiet
cmp "$out/m.ply" "$out/core.ply" || fail "the good parts do not merge to the in-core file"

# A file-size limit of 4000 blocks (2 MB, more than the inflated voxels, far less than the 42 MB
# mesh): the streamed PLY hits it; no output, no temporary left.
rm -f "$out/full.ply"
expect 1 "full.ply" sh -c "ulimit -f 4000; exec \"\$0\" extract \"\$1\" --iso 128 --stream -o \"\$2\" --quiet" \
  "$isokit" "$vol" "$out/full.ply"
test ! -e "$out/full.ply" || fail "a failed streamed write left full.ply"
test -z "$(ls "$out" | grep -v -e '^p$' -e '^good$' -e '^other$' -e '^m.ply$' -e '^core.ply$' -e '^std')" ||
  fail "a failed write left a temporary: $(ls "$out")"
expect 1 "isopart" sh -c "ulimit -f 4000; exec \"\$0\" extract \"\$1\" --iso 128 --block 0/1 --parts \"\$2\" --quiet" \
  "$isokit" "$vol" "$out/fullparts"

expect 1 "needs at least" "$isokit" extract "$vol" --iso 128 --stream --max-memory 1M -o "$out/x.ply"
expect 2 "samples are made in memory" "$isokit" extract sample:sphere --stream -o "$out/x.ply"
expect 2 "--parts" "$isokit" extract "$vol" --iso 128 --block 0/2 -o "$out/x.ply"
expect 2 "I/N" "$isokit" extract "$vol" --iso 128 --block 2/2 --parts "$out/x"
expect 1 "1 to 70 blocks" "$isokit" extract "$vol" --iso 128 --block 0/71 --parts "$out/x"
expect 1 "holds no part files" "$isokit" merge "$out/other/.." -o "$out/x.ply"
echo "ok: every fault refused cleanly"
rm -rf "$out"
