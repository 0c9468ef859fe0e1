#!/usr/bin/env python3
"""Two commands run alternately in fresh processes; prints the median wall time, peak memory
(ru_maxrss, which includes the forked interpreter before exec: meaningful above ~12 MiB) and minor
page faults of each. For A/B figures on a machine whose times drift: each
pair of runs sees the same conditions.

usage: alternate_runs.py [--repeat N] -- COMMAND_A -- COMMAND_B
  e.g. alternate_runs.py --repeat 11 -- build/cli/isokit extract T.nhdr --iso 0 -o t.ply --quiet \
       -- build/cli/isokit extract T.nhdr --iso 0 -o t.ply --quiet --sync
"""
import os
import statistics
import subprocess
import sys
import time


def main():
    args = sys.argv[1:]
    repeat = 11
    if args[:1] == ["--repeat"]:
        repeat, args = int(args[1]), args[2:]
    if args.count("--") != 2 or args[0] != "--":
        sys.exit(__doc__)
    split = args.index("--", 1)
    commands = [args[1:split], args[split + 1:]]
    runs = [[], []]
    for _ in range(repeat):
        for k, cmd in enumerate(commands):
            start = time.perf_counter()
            p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
            _, status, usage = os.wait4(p.pid, 0)
            if status != 0:
                sys.exit(f"exit status {status}: {' '.join(cmd)}")
            runs[k].append((time.perf_counter() - start, usage.ru_maxrss, usage.ru_minflt))
    for name, cmd, r in zip("AB", commands, runs):
        print(f"{name}: median {1e3 * statistics.median(x[0] for x in r):.1f} ms, "
              f"peak {statistics.median(x[1] for x in r):.0f} KiB, "
              f"{statistics.median(x[2] for x in r):.0f} faults ({repeat} runs): {' '.join(cmd)}")


if __name__ == "__main__":
    main()
