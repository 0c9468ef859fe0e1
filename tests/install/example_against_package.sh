#!/bin/sh
# The installed package from a separate CMake project: configures examples/ against PREFIX only
# (no build tree, no package registry), builds goss_to_ply, runs it on a sample and compares it
# with the installed isokit: the same surface (vertex and triangle counts, the same PLY data) and
# normals close to the exact ones.
# Usage: example_against_package.sh SOURCE_DIR PREFIX SCRATCH CXX_COMPILER
set -eu
src=$1 prefix=$2 scratch=$3 cxx=$4
rm -rf "$scratch" && mkdir -p "$scratch"
cmake -S "$src/examples" -B "$scratch/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON >"$scratch/configure.log"
found=$(sed -n 's/^isokit_DIR:PATH=//p' "$scratch/build/CMakeCache.txt")
case "$found" in
  "$prefix"/*) ;;
  *) echo "FAIL: isokit found at '$found', not under $prefix"; exit 1 ;;
esac
cmake --build "$scratch/build" -j 2 >"$scratch/build.log"

volume=sample:sphere:48x48x40
"$prefix/bin/isokit" extract "$volume" --gradient goss -o "$scratch/cli.ply" --json --quiet >"$scratch/cli.json"
iso=$(sed -n 's/.*"iso": *\([-0-9.e+]*\).*/\1/p' "$scratch/cli.json" | head -n 1)
vertices=$(sed -n 's/.*"vertices": *\([0-9]*\).*/\1/p' "$scratch/cli.json" | head -n 1)
triangles=$(sed -n 's/.*"triangles": *\([0-9]*\).*/\1/p' "$scratch/cli.json" | head -n 1)
out=$("$scratch/build/goss_to_ply" "$volume" "$iso" "$scratch/example.ply")
echo "$out"
echo "isokit extract: iso $iso, $vertices vertices, $triangles triangles"
case "$out" in
  *": $vertices vertices, $triangles triangles, mean error "*) ;;
  *) echo "FAIL: the example's counts differ from isokit extract's"; exit 1 ;;
esac
# The same vertex and face data; the CLI's header also carries the volume, iso and filter comments.
body() { echo $(($(grep -abo -m1 '^end_header$' "$1" | cut -d: -f1) + 11)); }
cmp -i "$(body "$scratch/cli.ply"):$(body "$scratch/example.ply")" "$scratch/cli.ply" "$scratch/example.ply" ||
  { echo "FAIL: the PLY data differ"; exit 1; }
error=${out##*mean error }
error=${error%% deg*}
awk -v e="$error" 'BEGIN { exit !(e > 0 && e < 1) }' || { echo "FAIL: mean error $error deg (expected 0 < e < 1)"; exit 1; }
echo "ok: the example built against $found matches isokit extract"
