#include "mean_angle_table.hpp"

namespace isokit::risk_detail {

MeanAngleTable::MeanAngleTable() {
    std::array<double, 2 * kHalfGrid + 1> weight{};  // the Gaussian along the vector, on a 0.05 grid
    double weights = 0;
    for (int a = -kHalfGrid; a <= kHalfGrid; ++a)
        weights += weight[static_cast<std::size_t>(a + kHalfGrid)] = std::exp(-0.5 * (kDx * a) * (kDx * a));
    for (int i = 0; i < kEntries; ++i) {
        const double s = std::sqrt(std::pow(10.0, kLogMin + i * kStep) / 2);
        double sum = 0;
        for (int a = -kHalfGrid; a <= kHalfGrid; ++a) {
            const double c = 1.0 + s * kDx * a, m = across_mean(std::abs(c) / s);
            sum += weight[static_cast<std::size_t>(a + kHalfGrid)] * (c >= 0 ? m : std::numbers::pi - m);
        }
        table_[static_cast<std::size_t>(i)] = sum / weights;
    }
    for (std::size_t n = 0; n < fine_.size(); ++n) {
        const int octave = kFineFirstOctave + static_cast<int>(n / kPerOctave);
        fine_[n] = logarithmic(std::ldexp(1.0 + double(n % kPerOctave) / kPerOctave, octave));
    }
}

}  // namespace isokit::risk_detail
