#include "box_smoothing.hpp"

#include "isokit/gradient/kernel.hpp"

namespace isokit::risk_detail {

BoxSmoothing::BoxSmoothing() : r_(gaussian_smoothing(kFieldSmoothing).radius()) {
    const Kernel g = gaussian_smoothing(kFieldSmoothing);
    for (int L = 0; L < 2; ++L) {
        const int n = L == 0 ? kAlong : kAcross;
        weights_[std::size_t(L)].assign(std::size_t(n * (2 * r_ + 1)), 0.0);
        for (int i = 0; i < n; ++i) {
            double sum = 0;
            for (int j = std::max(0, i - r_); j <= std::min(n - 1, i + r_); ++j) sum += g.at(j - i);
            for (int j = std::max(0, i - r_); j <= std::min(n - 1, i + r_); ++j)
                weights_[std::size_t(L)][std::size_t(i * (2 * r_ + 1) + j - i + r_)] = g.at(j - i) / sum;
        }
    }
}

}  // namespace isokit::risk_detail
