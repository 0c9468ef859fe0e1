#pragma once
// Internal to libextract: the mean angle a Gaussian error of a unit vector makes (risk estimate).
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "table.hpp"

namespace isokit::risk_detail {

// Mean angle (radians) between a unit vector and itself plus an isotropic Gaussian error whose two
// perpendicular components have total variance T: tabulated in log T, interpolated. With
// s = sqrt(T / 2), the error's component along the vector x s and across it rho s (rho Rayleigh),
// the angle is atan2(rho s, c), c = 1 + x s, and its mean over rho has a closed form (integrate by
// parts): pi/2 e^(a^2/2) erfc(a / sqrt 2) with a = |c| / s, or pi minus that for c < 0. So only
// x is integrated numerically. Below the table the angle is proportional to sqrt(T) (it is
// sqrt(T / 2) sqrt(pi / 2) (1 + O(T)), within 0.05 % at the first entry).
class MeanAngleTable {
public:
    MeanAngleTable();
    // The table is read for every filter and vertex in each pass, so it is read without a
    // logarithm: T's exponent and leading mantissa bits index a table at kPerOctave steps an octave,
    // interpolated linearly in T by the remaining bits (steps of at most 6 %: within 2e-4 of the
    // table in log T, taken from it once). std::log10 took a tenth of the estimate's time.
    double operator()(double T) const {
        if (!(T > 0)) return 0.0;
        if (T < kFineMin) return fine_[0] * std::sqrt(T / kFineMin);  // proportional to sqrt(T)
        if (T >= kFineMax) return fine_.back();
        const std::uint64_t bits = std::bit_cast<std::uint64_t>(T);
        const std::size_t n = static_cast<std::size_t>((bits >> kFractionBits) - kFirstIndex);
        const double f = double(bits & kFractionMask) * (1.0 / double(kFractionMask + 1));
        return fine_[n] + f * (fine_[n + 1] - fine_[n]);
    }

private:
    // The table proper, in log10 T.
    double logarithmic(double T) const {
        const double p = (std::log10(T) - kLogMin) / kStep;
        if (p <= 0) return table_[0] * std::sqrt(T / std::pow(10.0, kLogMin));  // proportional to sqrt(T)
        if (p >= kEntries - 1) return table_.back();
        return interpolate(table_, p);
    }
    // The mean over rho of atan(rho / a): pi/2 e^(a^2/2) erfc(a / sqrt 2), asymptotically
    // sqrt(pi/2) / a (1 - 1/a^2 + 3/a^4 - 15/a^6) where e^(a^2/2) would overflow.
    static double across_mean(double a) {
        if (a > 30) {
            const double r = 1 / (a * a);
            return std::sqrt(std::numbers::pi / 2) / a * (1 - r * (1 - r * (3 - 15 * r)));
        }
        return std::numbers::pi / 2 * std::exp(0.5 * a * a) * std::erfc(a / std::sqrt(2.0));
    }
    static constexpr int kEntries = 91, kHalfGrid = 160;
    static constexpr double kLogMin = -3.0, kStep = 0.1, kDx = 0.05;
    // The fast table: 2^-10 (just below the log table's first entry) to 2^20 (past its last).
    static constexpr int kFineFirstOctave = -10, kFineOctaves = 30, kOctaveBits = 4;
    static constexpr std::size_t kPerOctave = std::size_t(1) << kOctaveBits;
    static constexpr int kFractionBits = 52 - kOctaveBits;
    static constexpr std::uint64_t kFractionMask = (std::uint64_t(1) << kFractionBits) - 1;
    static constexpr double kFineMin = 1.0 / 1024, kFineMax = 1024.0 * 1024.0;
    static constexpr std::uint64_t kFirstIndex = std::bit_cast<std::uint64_t>(kFineMin) >> kFractionBits;
    std::array<double, kEntries> table_{};
    std::array<double, kFineOctaves * kPerOctave + 1> fine_{};
};

}  // namespace isokit::risk_detail
