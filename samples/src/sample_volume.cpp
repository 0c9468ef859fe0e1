// Sampling an analytic field onto the grid: noise, and the linear map into integer voxel types.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

#include "isokit/error.hpp"
#include "sample_builders.hpp"

namespace isokit::detail {

namespace {

// Value of voxel (i, j, k): the analytic value plus its noise. A pure function of the voxel, so
// every pass below sees the same numbers and any thread may compute any voxel.
struct VoxelValue {
    const Sample* s;
    double sigma;
    std::uint64_t seed;
    double operator()(std::size_t i, std::size_t j, std::size_t k) const {
        const Volume& v = s->volume;
        double f = s->truth.value(v.position(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)));
        if (sigma > 0) f += sigma * gaussian_deviate(seed, v.index(i, j, k));
        return f;
    }
};

// Min and max over the grid. min/max are exact, so the reduction order does not matter.
std::array<double, 2> grid_range(const Volume& v, const VoxelValue& value) {
    using Range = std::array<double, 2>;
    const Range empty{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, v.dims[2]), empty,
        [&](const tbb::blocked_range<std::size_t>& zs, Range acc) {
            for (std::size_t k = zs.begin(); k != zs.end(); ++k)
                for (std::size_t j = 0; j < v.dims[1]; ++j)
                    for (std::size_t i = 0; i < v.dims[0]; ++i) {
                        const double f = value(i, j, k);
                        acc[0] = std::min(acc[0], f);
                        acc[1] = std::max(acc[1], f);
                    }
            return acc;
        },
        [](Range a, const Range& b) {
            return Range{std::min(a[0], b[0]), std::max(a[1], b[1])};
        });
}

template <class T>
void fill(Volume& vol, const VoxelValue& value, double lo, double hi) {
    auto& data = std::get<std::vector<T>>(vol.voxels);
    double inv = 1, tmin = 0, tmax = 0;
    if constexpr (std::is_integral_v<T>) {
        tmin = static_cast<double>(std::numeric_limits<T>::min());
        tmax = static_cast<double>(std::numeric_limits<T>::max());
        // value = scale * stored + offset maps [tmin, tmax] onto [lo, hi].
        vol.scale = hi > lo ? (hi - lo) / (tmax - tmin) : 1.0;
        vol.offset = lo - tmin * vol.scale;
        inv = 1.0 / vol.scale;
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vol.dims[2]), [&](const tbb::blocked_range<std::size_t>& zs) {
        for (std::size_t k = zs.begin(); k != zs.end(); ++k)
            for (std::size_t j = 0; j < vol.dims[1]; ++j)
                for (std::size_t i = 0; i < vol.dims[0]; ++i) {
                    const double f = value(i, j, k);
                    if constexpr (std::is_integral_v<T>) {
                        const double stored = std::clamp(std::round((f - vol.offset) * inv), tmin, tmax);
                        data[vol.index(i, j, k)] = static_cast<T>(stored);
                    } else {
                        data[vol.index(i, j, k)] = static_cast<T>(f);
                    }
                }
    });
}

}  // namespace

void fill_sample_volume(Sample& s, VoxelType type, double noise, std::uint64_t seed, std::size_t max_bytes) {
    const std::string what = s.volume.source.empty() ? std::string("sample") : s.volume.source;
    if (!std::isfinite(noise) || noise < 0)
        throw Error(what + ": noise must be a finite fraction >= 0 of the value range");
    Volume grid = make_volume(s.volume.dims, type, what, max_bytes);
    grid.spacing = s.volume.spacing;
    grid.origin = s.volume.origin;
    grid.source = s.volume.source;
    s.volume = std::move(grid);

    VoxelValue value{&s, 0.0, seed};
    std::array<double, 2> range{0, 0};
    const bool integral = type != VoxelType::f32 && type != VoxelType::f64;
    if (noise > 0 || integral) range = grid_range(s.volume, value);
    if (noise > 0) {
        // sigma is a fraction of the noise-free range; the integer map then needs the noisy range.
        value.sigma = noise * (range[1] - range[0]);
        if (integral) range = grid_range(s.volume, value);
    }
    visit(s.volume, [&](auto view) {
        using T = std::remove_cv_t<std::remove_reference_t<decltype(*view.data)>>;
        fill<T>(s.volume, value, range[0], range[1]);
    });
}

}  // namespace isokit::detail
