#include "isokit/histogram.hpp"

#include <algorithm>
#include <cmath>

namespace isokit {

namespace {

bool integer_valued(const Volume& v) {
    const bool integer_type = v.type() != VoxelType::f32 && v.type() != VoxelType::f64;
    return integer_type && v.scale == 1.0 && v.offset == std::floor(v.offset);
}

}  // namespace

Histogram value_histogram(const Volume& volume, std::size_t max_bins, std::string_view what) {
    const auto [lo, hi] = value_range(volume, what);
    max_bins = std::max<std::size_t>(max_bins, 1);
    Histogram h;
    if (volume.voxel_count() == 0) return h;
    if (hi == lo) {
        h.first_edge = lo - 0.5;
        h.width = 1;
        h.counts.assign(1, volume.voxel_count());
        return h;
    }
    std::size_t bins = max_bins;
    if (integer_valued(volume) && hi - lo + 1 <= static_cast<double>(max_bins)) {
        // One bin per integer value, centred on it: the threshold then falls half-way between two
        // values, where no voxel sits exactly on the iso-surface.
        bins = static_cast<std::size_t>(hi - lo) + 1;
        h.first_edge = lo - 0.5;
        h.width = 1;
    } else {
        h.first_edge = lo;
        h.width = (hi - lo) / static_cast<double>(bins);
    }
    h.counts.assign(bins, 0);
    visit(volume, [&](auto view) {
        const std::size_t n = view.dims[0] * view.dims[1] * view.dims[2];
        const double inv = 1.0 / h.width;
        for (std::size_t idx = 0; idx < n; ++idx) {
            const double value = view.scale * static_cast<double>(view.data[idx]) + view.offset;
            const double pos = (value - h.first_edge) * inv;
            std::size_t k = pos <= 0 ? 0 : static_cast<std::size_t>(pos);
            if (k >= bins) k = bins - 1;  // the maximum lies on the last edge
            ++h.counts[k];
        }
    });
    return h;
}

}  // namespace isokit
