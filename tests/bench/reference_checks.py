#!/usr/bin/env python3
"""Two figures the risk estimate (libextract/src/gradient/filter_risk.cpp) rests on, recomputed:

1. The relative error of the 8-lobe Lanczos derivative at a grid point (the reference before the
   Kaiser one) at several frequencies: it is 2-7 % low from 0.06 pi on. The Kaiser reference's own
   response comes from `isokit filter --gradient goss:9:15 --response r.csv`.
2. The mean of |b + n| (n a 2-D Gaussian of unit variance per component: a Rice variable) against
   sqrt(b^2 + pi/2), the approximation behind counting a squared bias 4/pi-fold: within 4.5 %.

usage: /usr/bin/python3 tests/bench/reference_checks.py
"""
import numpy as np

LOBES = 8


def sinc_derivative(x):
    x = np.asarray(x, float)
    out = np.zeros_like(x)
    nz = x != 0
    out[nz] = (np.cos(np.pi * x[nz]) - np.sinc(x[nz])) / x[nz]
    return out


def lanczos_derivative(x):
    x = np.asarray(x, float)
    d = sinc_derivative(x) * np.sinc(x / LOBES) + np.sinc(x) * sinc_derivative(x / LOBES) / LOBES
    return np.where(np.abs(x) >= LOBES, 0.0, d)


def main():
    m = np.arange(-7, 8)
    d0 = lanczos_derivative(-m)
    d0 /= (m * d0).sum()  # exact slope on a ramp, as the old reference was normalised
    print("Lanczos-8 derivative at a grid point: relative error of the response")
    for w in (0.2, 0.5, 1.0, 1.5, 2.0):
        print(f"  {w / np.pi:.2f} pi: {(d0 * np.sin(w * m)).sum() / w - 1:+.4f}")
    n = np.random.default_rng(0).normal(size=(2_000_000, 2))
    worst = 0.0
    for b in (0, 0.25, 0.5, 0.75, 1, 1.5, 2, 3, 5):
        rice = np.hypot(b + n[:, 0], n[:, 1]).mean()
        worst = max(worst, abs(np.sqrt(b * b + np.pi / 2) / rice - 1))
    print(f"Rice mean vs sqrt(b^2 + pi/2): worst relative difference {worst:.4f}")


if __name__ == "__main__":
    main()
