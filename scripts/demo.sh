#!/usr/bin/env bash
# Quick start 1: set up, build, and run the main job on built-in samples and the shipped volumes:
# describe the volumes, print and plot the gradient filters, extract the paper's torus with several
# filters and export it (PLY, GLB, Draco GLB), oriented points by dividing cubes, and the
# per-filter comparison reports (renders, error maps, stats) of the torus and MRbrain.
# Idempotent and non-interactive; outputs go to out/demo/ (DEMO_OUT overrides).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
BUILD_TARGETS=isokit scripts/build.sh
isokit=build/cli/isokit
out=${DEMO_OUT:-out/demo}
mkdir -p "$out"

step() { printf '\n== %s\n' "$*"; }

step "Volumes: built-in samples and a real scan"
for v in sample:torus sample:sphere sample:marschner-lobb samples/data/nucleon.nrrd samples/data/MRbrain.nhdr; do
  "$isokit" info "$v"
  echo
done

step "Gradient filters: the center difference and Goss's filter (alpha 4, the paper's taps)"
"$isokit" filter --gradient central
"$isokit" filter --gradient goss --alpha 4 --raw
"$isokit" filter --response-set paper --response "$out/filters.svg"
"$isokit" filter --response-set paper --response "$out/filters.csv"

step "Marching cubes on the paper's torus (256x256x128) with several filters"
"$isokit" extract sample:torus --gradient central -o "$out/torus-central.glb"
"$isokit" extract sample:torus --gradient goss --alpha 4 -o "$out/torus-goss4.glb"
"$isokit" extract sample:torus --gradient goss:8 --draco -o "$out/torus-goss8-draco.glb"
"$isokit" extract sample:marschner-lobb --gradient farid7 -o "$out/marschner-lobb-farid7.ply"

step "A real scan: nucleon at the suggested iso value"
iso=$("$isokit" info samples/data/nucleon.nrrd --json | sed -n 's/.*"suggested_iso": *\([-0-9.e+]*\).*/\1/p')
"$isokit" extract samples/data/nucleon.nrrd --iso "$iso" --gradient goss -o "$out/nucleon-goss.ply"

step "Dividing cubes: oriented points on the sphere"
"$isokit" points sample:sphere --gradient goss -o "$out/sphere-points.ply"

step "Comparison reports: the paper's torus and MRbrain, center difference vs Goss alpha 4, 8, 16"
COMPARE_OUT="$out/compare" scripts/compare.sh "$isokit"

step "Done: outputs in $out/"
ls -l "$out"
echo "Open $out/compare/torus/index.html and $out/compare/mrbrain/index.html to compare the filters."
