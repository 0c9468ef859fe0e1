#pragma once
// Internal to libextract: the risk estimate's tables (mean angle, selection, box smoothing), each
// built once, and linear interpolation in them.
#include <array>
#include <cstddef>

namespace isokit::risk_detail {

// A table built on first use and immutable after (the static's initialisation is thread-safe).
template <class Table>
const Table& built_once() {
    static const Table table;
    return table;
}

// Linear interpolation in a table at fractional index p, 0 < p < N - 1.
template <std::size_t N>
double interpolate(const std::array<double, N>& table, double p) {
    const std::size_t i = static_cast<std::size_t>(p);
    const double f = p - double(i);
    return (1 - f) * table[i] + f * table[i + 1];
}

}  // namespace isokit::risk_detail
