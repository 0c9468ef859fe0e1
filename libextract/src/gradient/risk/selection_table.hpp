#pragma once
// Internal to libextract: the noise a vertex's selection adds along its edge (risk estimate).
#include <array>
#include <cmath>
#include <numbers>

#include "table.hpp"

namespace isokit::risk_detail {

// The noise the selection of a vertex adds along its edge. A vertex exists only where the noisy
// values of the edge's two voxels straddle iso, and that selects their noises n0 and n1: their
// difference tends to carry the values across, so at the vertices its variance exceeds the
// 2 sigma^2 of any other pair of voxels, while their sum stays free. Measured (`evaluate_auto_filter
// explain`, "noise at the vertices"): an unsmoothed derivative's noise along the edge is 1.15x the
// unconditional at relative noise 0.4 and 1.4x from 1.4 on; across the edge it is 1.0x. Counted
// as bias, that excess had doubled every estimate at relative noise above 1.
// With the field a ramp of slope g per voxel along the edge, crossing at an offset spread evenly
// over the line, and Gaussian noise: E[(n1 - n0)^2 | crossing] = 2 sigma^2 (1 + 2 k(r)),
// r = sigma / |g|, so weights w0 on n0 and w1 on n1 gain k (w1 - w0)^2 sigma^2 (k(0) = 0,
// k(inf) = 1/2; a Monte Carlo of the ramp agrees to 0.003: tests/bench/reference_checks.py). At
// a = u g (sigma = 1, b = g - a for the crossing offset u), E[(n1 - n0)^2; crossing] and
// P(crossing) are sums of truncated Gaussian moments; k integrates them over a, tabulated in log r.
class SelectionTable {
public:
    SelectionTable();
    double operator()(double r) const {
        if (!(r > 0)) return 0.0;
        if (!std::isfinite(r)) return 0.5;
        const double p = (std::log10(r) - kLogMin) / kStep;
        if (p <= 0) return table_[0];
        if (p >= kEntries - 1) return table_.back();
        return interpolate(table_, p);
    }

private:
    static double k_at(double r) {
        const double g = 1 / r;
        auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
        auto pdf = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi); };
        // Both voxels' noises independent: the crossing is n0 < a, n1 > -b or n0 > a, n1 < -b, and
        // E[n^2; n < x] = cdf(x) - x pdf(x). Simpson's rule over a in [-8, g + 8], beyond which no
        // crossing has weight (64 intervals agree with 600 to 1e-14, reference_checks.py).
        const double lo = -8, hi = g + 8, h = (hi - lo) / kPoints;
        double moment = 0, mass = 0;
        for (int q = 0; q <= kPoints; ++q) {
            const double a = lo + h * q, b = g - a, w = (q == 0 || q == kPoints) ? 1 : (q % 2 ? 4 : 2);
            const double pa = cdf(a), pb = cdf(b), qa = cdf(-a), qb = cdf(-b), fa = pdf(a), fb = pdf(b);
            moment +=
                w * ((pa - a * fa) * pb + pa * (pb - b * fb) + (qa + a * fa) * qb + qa * (qb + b * fb) + 4 * fa * fb);
            mass += w * (pa * pb + qa * qb);
        }
        return std::max(0.0, (moment / mass / 2 - 1) / 2);
    }
    static constexpr int kEntries = 41, kPoints = 64;
    static constexpr double kLogMin = -1.0, kStep = 0.075;  // r from 0.1 (k 1e-6) to 100 (k 0.49998)
    std::array<double, kEntries> table_{};
};

}  // namespace isokit::risk_detail
