#!/bin/sh
# Streaming throughput against in core (BENCHMARKS.md, issue 13): 5 alternating runs each of
# `isokit extract` in core, streamed with --max-memory 1G (the volume fits: one slab) and with a
# small budget (many slabs), on /var/tmp/v256.nrrd and /var/tmp/v512.nrrd
# (tests/bench/large_volume.py 256|512 FILE); prints medians and the in-core / streaming ratios.
# Not a test: the figures go in BENCHMARKS.md.
# usage: tests/bench/stream_throughput.sh ISOKIT OUT.txt
set -eu
isokit=$1
out=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
: > "$out"
for v in v256 v512; do
  small=40M
  [ $v = v512 ] && small=60M
  for r in 1 2 3 4 5; do
    for mode in core s1g s_small; do
      case $mode in
        core) args="" ;;
        s1g) args="--stream --max-memory 1G" ;;
        s_small) args="--stream --max-memory $small" ;;
      esac
      # shellcheck disable=SC2086
      /usr/bin/time -f "%e %U %S" "$isokit" extract /var/tmp/$v.nrrd --iso 128 $args -o "$tmp/out.ply" --json \
        > "$tmp/run.json" 2> "$tmp/time"
      echo "$v $mode $(tail -1 "$tmp/time") $(python3 -c "import json, sys; d = json.load(open(sys.argv[1])); print(d.get('slabs', 1), d['peak_bytes'])" "$tmp/run.json")" >> "$out"
    done
  done
done
python3 - "$out" <<'PY'
import collections, statistics, sys
rows = collections.defaultdict(list)
for line in open(sys.argv[1]):
    v, m, wall, user, sys_s, slabs, peak = line.split()
    rows[(v, m)].append((float(wall), float(user) + float(sys_s), int(slabs), int(peak)))
for (v, m), runs in rows.items():
    core = rows[(v, "core")]
    wall = statistics.median(r[0] for r in runs)
    cpu = statistics.median(r[1] for r in runs)
    print(f"{v} {m}: wall {wall:.3f} s, cpu {cpu:.3f} s, {runs[0][2]} slabs, peak {max(r[3] for r in runs) / 1e6:.1f} MB,"
          f" throughput vs in core: wall {statistics.median(r[0] for r in core) / wall:.2f},"
          f" cpu {statistics.median(r[1] for r in core) / cpu:.2f}")
PY
