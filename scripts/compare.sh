#!/usr/bin/env bash
# The paper's figures 5-7 as reports: the built-in torus and the MRbrain scan rendered with the
# center difference and Goss's 7-tap filter at alpha 4, 8 and 16 (isokit compare), each in a folder
# with per-filter images, a labelled grid, error maps (torus: against the analytic gradient), a
# difference image, stats.csv, the frequency responses and index.html.
# Usage: scripts/compare.sh [ISOKIT]   (outputs in out/compare/, COMPARE_OUT overrides)
set -euo pipefail
cd "$(dirname "$0")/.."
isokit=${1:-build/cli/isokit}
out=${COMPARE_OUT:-out/compare}
mkdir -p "$out"
filters=central,goss:4,goss:8,goss:16

"$isokit" compare sample:torus --filters "$filters" --difference central,goss:4 --zoom 1.3 --samples 2 -o "$out/torus" \
  --title "Torus with two sine waves (Goss, figure 5)"
"$isokit" compare samples/data/MRbrain.nhdr --iso 1600 --filters "$filters" --difference central,goss:4 \
  --azimuth 90 --elevation 20 --samples 2 -o "$out/mrbrain" --title "MRbrain, iso 1600 (Goss, figures 6-7)"

echo
echo "Reports: $out/torus/index.html and $out/mrbrain/index.html"
