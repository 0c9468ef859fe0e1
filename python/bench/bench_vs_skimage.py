"""isokit.marching_cubes (goss:4 normals) against skimage.measure.marching_cubes, from Python.

Usage: PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_vs_skimage.py [--size N] [--repeat R]

Both get the same C-order float32 array of the built-in samples (torus, Marschner-Lobb) at their
natural iso value; times are the median of R runs of the whole call (inputs checked, surface,
normals, output arrays). isokit runs on all cores and on one; skimage is single-threaded.
Prints one table row per volume: wall and CPU seconds, and the ratios skimage / isokit. Not a test: figures go in
BENCHMARKS.md.
"""
import argparse
import os
import platform
import statistics
import time

import isokit
from skimage import measure


def median_seconds(fn, repeat):
    """Median wall and CPU seconds (process CPU time: all threads) of `repeat` calls."""
    wall, cpu = [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return statistics.median(wall), statistics.median(cpu)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    n = args.size
    print(f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"load average {os.getloadavg()[0]:.1f} at the start")
    print(f"# wall seconds (cpu seconds), median of {args.repeat}; ratio = skimage / isokit")
    print(f"# {'volume':<26} {'vertices':>9} {'skimage':>15} {'isokit':>15} {'isokit 1 thread':>15} "
          f"{'ratio':>6} {'1 thread':>8} {'cpu':>5}")
    for name in ("torus", "marschner-lobb"):
        v = isokit.read_volume(f"sample:{name}:{n}x{n}x{n}")
        vol, iso = v.array, v.iso
        sk = median_seconds(lambda: measure.marching_cubes(vol, iso), args.repeat)
        ours = median_seconds(lambda: isokit.marching_cubes(vol, iso, gradient="goss:4"), args.repeat)
        one = median_seconds(lambda: isokit.marching_cubes(vol, iso, gradient="goss:4", threads=1), args.repeat)
        verts = len(isokit.marching_cubes(vol, iso, gradient="goss:4")[0])
        cell = lambda t: f"{t[0]:.3f} ({t[1]:.3f})"
        print(f"  {name + f' {n}^3 f32':<26} {verts:>9} {cell(sk):>15} {cell(ours):>15} {cell(one):>15} "
              f"{sk[0] / ours[0]:>6.1f} {sk[0] / one[0]:>8.1f} {sk[1] / ours[1]:>5.1f}")
    print(f"# load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
