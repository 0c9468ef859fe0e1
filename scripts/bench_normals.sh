#!/usr/bin/env bash
# Reproduces the "Normal quality" section of BENCHMARKS.md: `isokit bench` on the three samples at
# noise 0, 0.01 and 0.05, with the default filter list, writing CSV and SVG to bench/results/.
# Usage: scripts/bench_normals.sh [BUILD_DIR] [REPEAT]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
repeat=${2:-3}
out=bench/results
mkdir -p "$out"
for s in sphere:128x128x128 torus:256x256x128 marschner-lobb:64x64x64; do
  name=${s%%:*}
  for n in 0 0.01 0.05; do
    echo "bench sample:$s --noise $n" >&2
    "$build/cli/isokit" bench "sample:$s" --noise "$n" --repeat "$repeat" --quiet \
      --csv "$out/$name-noise$n.csv" --plot "$out/$name-noise$n.svg" > "$out/$name-noise$n.txt"
  done
done
