#pragma once
// A histogram of the values of a volume (scale and offset applied), for thresholds and reports.
#include <cstdint>
#include <vector>

#include "isokit/volume.hpp"

namespace isokit {

// Bin k covers [first_edge + k * width, first_edge + (k + 1) * width).
struct Histogram {
    double first_edge = 0;
    double width = 1;
    std::vector<std::uint64_t> counts;

    double lower_edge(std::size_t k) const { return first_edge + static_cast<double>(k) * width; }
    double centre(std::size_t k) const { return first_edge + (static_cast<double>(k) + 0.5) * width; }
};

// Histogram of every voxel's value. Integer-valued volumes whose range spans at most `max_bins`
// values get one bin per value (centred on it, so no two values share a bin); anything else gets
// `max_bins` equal bins over [min, max]. A constant volume gives one bin. Throws Error naming
// `what` for non-finite values.
Histogram value_histogram(const Volume& volume, std::size_t max_bins = 256, std::string_view what = "volume");

}  // namespace isokit
