#!/usr/bin/python3
"""Writes an N^3 u8 NRRD for the large-volume benchmarks (BENCHMARKS.md, issue 13), plane by plane
so that memory stays at a few planes whatever N: a wavy sphere (radius 0.34 N, waves of 0.02 N),
value 128 on the surface, rising 8 per voxel inward, iso 128. Never commit the output.

    tests/bench/large_volume.py N OUT.nrrd
"""
import sys

import numpy as np


def main():
    n, path = int(sys.argv[1]), sys.argv[2]
    c = (n - 1) / 2.0
    y, x = np.mgrid[0:n, 0:n].astype(np.float32)
    waves = 0.02 * n * np.sin(x / (0.025 * n)) * np.sin(y / (0.035 * n))
    with open(path, "wb") as f:
        f.write(f"NRRD0004\ntype: uint8\ndimension: 3\nsizes: {n} {n} {n}\nencoding: raw\n"
                f"spacings: 1 1 1\n\n".encode())
        for k in range(n):
            r = np.sqrt((x - c) ** 2 + (y - c) ** 2 + np.float32((k - c) ** 2))
            v = np.clip(128.0 + 8.0 * (0.34 * n + waves - r), 0, 255)
            f.write(v.astype(np.uint8).tobytes())


if __name__ == "__main__":
    main()
