#include "isokit/otsu_threshold.hpp"

#include <vector>

namespace isokit {

double otsu_threshold(const Histogram& h) {
    const std::size_t n = h.counts.size();
    if (n == 0) return h.first_edge;
    double total = 0, total_moment = 0;
    std::size_t occupied = 0, only = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double c = static_cast<double>(h.counts[k]);
        total += c;
        total_moment += c * static_cast<double>(k);
        if (h.counts[k] > 0) {
            ++occupied;
            only = k;
        }
    }
    if (occupied < 2) return h.centre(only);

    // Between-class variance of the split after bin t, up to the constant factor 1/total^2:
    // (total_moment * w0 - total * m0)^2 / (w0 * (total - w0)), with w0, m0 the count and first
    // moment of bins 0..t. Bin indices stand in for values: the bins are equally wide.
    std::vector<double> score(n - 1, -1.0);
    double w0 = 0, m0 = 0, best = -1.0;
    for (std::size_t t = 0; t + 1 < n; ++t) {
        w0 += static_cast<double>(h.counts[t]);
        m0 += static_cast<double>(h.counts[t]) * static_cast<double>(t);
        const double w1 = total - w0;
        if (w0 == 0 || w1 == 0) continue;
        const double d = total_moment * w0 - total * m0;
        score[t] = d * d / (w0 * w1);
        if (score[t] > best) best = score[t];
    }
    // Middle of the splits that reach the maximum (to within rounding): with empty bins between
    // two classes every split in the gap scores the same, and the middle of the gap is the
    // natural boundary.
    const double tolerance = best * 1e-12;
    std::size_t first = 0;
    while (score[first] < best - tolerance) ++first;
    std::size_t last = first;
    while (last + 2 < n && score[last + 1] >= best - tolerance) ++last;
    const double edge_first = h.lower_edge(first + 1), edge_last = h.lower_edge(last + 1);
    return 0.5 * (edge_first + edge_last);
}

double otsu_threshold(const Volume& volume, std::size_t max_bins, std::string_view what) {
    return otsu_threshold(value_histogram(volume, max_bins, what));
}

}  // namespace isokit
