#!/usr/bin/env bash
# Quick start 1: set up, build, and run the main job on built-in samples.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
isokit=build/cli/isokit
"$isokit" info sample:torus
"$isokit" info samples/data/nucleon.nrrd
