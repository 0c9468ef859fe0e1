#!/usr/bin/env python3
"""Two figures the risk estimate (libextract/src/gradient/filter_risk.cpp and risk/) rests on, recomputed:

1. The relative error of the 8-lobe Lanczos derivative at a grid point (the reference before the
   Kaiser one) at several frequencies: it is 2-7 % low from 0.06 pi on. The Kaiser reference's own
   response comes from `isokit filter --gradient goss:9:15 --response r.csv`.
2. The mean of |b + n| (n a 2-D Gaussian of unit variance per component: a Rice variable) against
   sqrt(b^2 + pi/2), the approximation behind counting a squared bias 4/pi-fold: within 4.5 %.
3. The selection term k(r) (SelectionTable): the closed form, with 64 and with 600 Simpson
   intervals, against a Monte Carlo of the ramp it models (slope 1 per voxel along the edge, noise
   r, the crossing anywhere on the line): k = (E[(n1 - n0)^2 | crossing] / (2 r^2) - 1) / 2.
4. The same term on a 3-D grid: every crossing edge of a noisy tilted plane and of spheres of
   radius 10 and 30 voxels (distance fields, slope 1), the pair's measured excess E[(n1 - n0)^2] /
   (2 sigma^2) - 1 against the mean of 2 k(sigma / |g|), g each edge's clean chord.

usage: /usr/bin/python3 tests/bench/reference_checks.py
"""
from math import erfc, exp, pi, sqrt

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


def selection_k(r, intervals):
    """SelectionTable's k_at: Simpson over the crossing offset a = u g (sigma = 1, g = 1 / r)."""
    g = 1 / r
    cdf = lambda x: 0.5 * erfc(-x / sqrt(2))
    pdf = lambda x: exp(-0.5 * x * x) / sqrt(2 * pi)
    lo, hi = -8.0, g + 8.0
    h = (hi - lo) / intervals
    moment = mass = 0.0
    for q in range(intervals + 1):
        a = lo + h * q
        b = g - a
        w = 1 if q in (0, intervals) else (4 if q % 2 else 2)
        pa, pb, qa, qb, fa, fb = cdf(a), cdf(b), cdf(-a), cdf(-b), pdf(a), pdf(b)
        moment += w * ((pa - a * fa) * pb + pa * (pb - b * fb) + (qa + a * fa) * qb + qa * (qb + b * fb) + 4 * fa * fb)
        mass += w * (pa * pb + qa * qb)
    return max(0.0, (moment / mass / 2 - 1) / 2)


def selection_monte_carlo(r, rng, samples=2_000_000):
    span = 8 + 4 * r  # crossings farther out have no weight
    u = rng.uniform(-span, span + 1, samples)
    n0, n1 = rng.normal(0, r, samples), rng.normal(0, r, samples)
    crossing = (-u + n0) * (1 - u + n1) < 0
    d = (n1 - n0)[crossing]
    return (np.mean(d * d) / (2 * r * r) - 1) / 2


def selection_checks():
    rng = np.random.default_rng(1)
    print("selection k(r): closed form (64 / 600 intervals) against a Monte Carlo of the ramp")
    worst_mc = worst_intervals = 0.0
    for r in (0.3, 0.5, 1.0, 1.4, 2.0, 5.0, 10.0):
        k64, k600, mc = selection_k(r, 64), selection_k(r, 600), selection_monte_carlo(r, rng)
        worst_mc, worst_intervals = max(worst_mc, abs(k64 - mc)), max(worst_intervals, abs(k64 - k600))
        print(f"  r {r:5.1f}: {k64:.5f} / {k600:.5f}, Monte Carlo {mc:.4f}")
    print(f"  worst |closed form - Monte Carlo| {worst_mc:.4f}, |64 - 600 intervals| {worst_intervals:.1e}")


def selection_grid_checks():
    print("selection k on a 3-D grid: measured excess / modelled, every crossing edge (n crossings)")
    rs = np.logspace(-1, 2, 121)
    ks = np.array([selection_k(r, 64) for r in rs])
    k_of = lambda r: np.interp(np.log10(np.clip(r, 0.1, 100)), np.log10(rs), ks)
    n = 80
    x = np.arange(n) - n / 2 + 0.37
    X, Y, Z = np.meshgrid(x, x + 0.11, x - 0.23, indexing="ij")
    R = np.sqrt(X * X + Y * Y + Z * Z)
    fields = [("tilted plane", (0.3 * X + 0.5 * Y + 0.81 * Z) / sqrt(0.09 + 0.25 + 0.6561)),
              ("sphere r 30", R - 30), ("sphere r 10", R - 10)]
    for name, field in fields:
        for sigma in (0.2, 0.4, 0.7, 1.4, 2.5):
            rng = np.random.default_rng(1)
            noise = rng.normal(0, sigma, field.shape)
            d, g = [], []
            for axis in range(3):
                v, f, e = (np.moveaxis(a, axis, 0) for a in (field + noise, field, noise))
                crossing = (v[:-1] < 0) != (v[1:] < 0)
                d.append((e[1:] - e[:-1])[crossing]), g.append((f[1:] - f[:-1])[crossing])
            d, g = np.concatenate(d), np.concatenate(g)
            measured = np.mean(d * d) / (2 * sigma * sigma) - 1
            modelled = np.mean(2 * k_of(sigma / np.abs(g)))
            print(f"  {name:12s} relative noise {sigma:3.1f}: {measured / modelled:.3f} ({len(d)})")


if __name__ == "__main__":
    selection_checks()
    selection_grid_checks()
    main()
