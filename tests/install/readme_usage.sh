#!/bin/sh
# Runs every command of README.md's "Usage" section as written, one after another, in a scratch
# folder holding the shipped samples/, with the installed isokit first on PATH. Fails if any
# command fails (each one's output is in SCRATCH/NN.log).
# Usage: readme_usage.sh SOURCE_DIR PREFIX SCRATCH
set -eu
src=$1 prefix=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
ln -s "$src/samples" "$scratch/samples"
"$src/scripts/readme_commands.sh" Usage "$src/README.md" >"$scratch/commands.txt"
case "$(PATH="$prefix/bin:$PATH" command -v isokit)" in
  "$prefix/bin/isokit") ;;
  *) echo "FAIL: no isokit in $prefix/bin"; exit 1 ;;
esac
n=0 failed=0
while IFS= read -r cmd; do
  n=$((n + 1))
  log=$(printf '%s/%02d.log' "$scratch" "$n")
  if (cd "$scratch" && PATH="$prefix/bin:$PATH" sh -c "$cmd") >"$log" 2>&1 </dev/null; then
    echo "ok   $cmd"
  else
    echo "FAIL $cmd  (exit $?; output in $log)"
    tail -5 "$log"
    failed=$((failed + 1))
  fi
done <"$scratch/commands.txt"
echo "$((n - failed)) of $n README usage commands passed"
[ "$n" -gt 0 ] && [ "$failed" -eq 0 ]
