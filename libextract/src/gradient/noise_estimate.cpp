#include "isokit/gradient/noise_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <type_traits>
#include <vector>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/angular_error.hpp"
#include "isokit/uninitialized_buffer.hpp"

namespace isokit {

namespace {

double sum_squares(const std::vector<double>& taps) {
    double s = 0;
    for (double t : taps) s += t * t;
    return s;
}

// Evenly spread stride so that about `n / stride^3 <= max` points are visited.
std::size_t lattice_stride(std::size_t n, std::size_t max) {
    if (max == 0 || n <= max) return 1;
    return static_cast<std::size_t>(std::ceil(std::cbrt(double(n) / double(max))));
}

template <class T>
double residual_sigma_typed(const VolumeView<T>& v, std::size_t max_samples, std::size_t& used) {
    const Dims& d = v.dims;
    used = 0;
    if (d[0] < 3 || d[1] < 3 || d[2] < 3) return 0.0;
    const std::size_t interior = (d[0] - 2) * (d[1] - 2) * (d[2] - 2);
    const std::size_t step = lattice_stride(interior, max_samples);
    static constexpr double w[3] = {1.0, -2.0, 1.0};
    // At most (ceil(n^(1/3) / step))^3 residuals. A few MB for the median alone: from
    // uninitialized_buffer, on huge pages, since a fresh process pays ~10 us for every 4 KiB page.
    std::size_t capacity = 1;
    for (int a = 0; a < 3; ++a) capacity *= (d[a] - 2 + step - 1) / step;
    const std::shared_ptr<void> memory = uninitialized_buffer(capacity * sizeof(double));
    double* const r = static_cast<double*>(memory.get());
    std::size_t count = 0;
    for (std::size_t k = 1; k + 1 < d[2]; k += step)
        for (std::size_t j = 1; j + 1 < d[1]; j += step)
            for (std::size_t i = 1; i + 1 < d[0]; i += step) {
                double s = 0;
                for (int dz = -1; dz <= 1; ++dz)
                    for (int dy = -1; dy <= 1; ++dy) {
                        const double wzy = w[dz + 1] * w[dy + 1];
                        const T* row = v.data + (i - 1) + v.sy * (j + dy) + v.sz * (k + dz);
                        s += wzy * (static_cast<double>(row[0]) - 2.0 * static_cast<double>(row[1]) +
                                    static_cast<double>(row[2]));
                    }
                r[count++] = std::abs(s);
            }
    used = count;
    if (count == 0) return 0.0;
    const std::size_t mid = count / 2;
    std::nth_element(r, r + mid, r + count);
    // MAD of a zero-mean Gaussian is 0.6745 sigma; white noise passes D2x D2y D2z with gain 6^(3/2).
    const double mad = r[mid];
    return std::abs(v.scale) * 1.482602218505602 * mad / std::pow(6.0, 1.5);
}

// Grid points next to a crossing of iso along any grid edge: of the edge's two ends, the one whose
// value is nearer iso (so the gradient there is the surface's). Sorted, without repeats.
template <class T>
std::vector<std::size_t> crossing_points(const VolumeView<T>& v, double iso) {
    std::vector<std::size_t> pts;
    const Dims& d = v.dims;
    const std::size_t stride[3] = {1, v.sy, v.sz};
    for (std::size_t k = 0; k < d[2]; ++k)
        for (std::size_t j = 0; j < d[1]; ++j)
            for (std::size_t i = 0; i < d[0]; ++i) {
                const std::size_t p = i + v.sy * j + v.sz * k;
                const double a = v.scale * static_cast<double>(v.data[p]) + v.offset;
                const std::size_t c[3] = {i, j, k};
                for (int ax = 0; ax < 3; ++ax) {
                    if (c[ax] + 1 >= d[ax]) continue;
                    const std::size_t q = p + stride[ax];
                    const double b = v.scale * static_cast<double>(v.data[q]) + v.offset;
                    if ((a >= iso) == (b >= iso)) continue;
                    pts.push_back(std::abs(a - iso) <= std::abs(b - iso) ? p : q);
                }
            }
    std::sort(pts.begin(), pts.end());
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    return pts;
}

// Voxels rounding_sigma reads (spread evenly) to see whether floating-point voxels hold whole numbers.
constexpr std::size_t kRoundingProbes = std::size_t(1) << 16;

FilterSpec spec_of(const char* text) { return parse_filter(text); }

}  // namespace

double noise_gain(const GradientFilter& f) {
    if (!f.separable) {
        double s = 0;
        for (const auto& plane : f.stencil)
            for (const auto& row : plane)
                for (double w : row) s += w * w;
        return s;
    }
    const double cross = sum_squares(f.smoothing.taps);
    return sum_squares(f.derivative.taps) * cross * cross;
}

double residual_noise_sigma(const Volume& volume, std::size_t max_samples, std::size_t* used) {
    std::size_t n = 0;
    const double sigma = visit(volume, [&](const auto& view) { return residual_sigma_typed(view, max_samples, n); });
    if (used) *used = n;
    return sigma;
}

double value_step(const Volume& volume) {
    return visit(volume, [](const auto& view) {
        using T = std::remove_cv_t<std::remove_reference_t<decltype(*view.data)>>;
        if constexpr (std::is_floating_point_v<T>) {
            // Floating-point voxels that all hold whole numbers (CT in Hounsfield units, often
            // converted to float) were rounded to integers on the way: the same floor, step 1.
            const std::size_t n = view.dims[0] * view.dims[1] * view.dims[2];
            const std::size_t step = std::max<std::size_t>(1, n / kRoundingProbes);
            for (std::size_t i = 0; i < n; i += step) {
                const double x = static_cast<double>(view.data[i]);
                if (x != std::round(x)) return 0.0;
            }
        }
        return std::abs(view.scale);
    });
}

double rounding_sigma(const Volume& volume) { return value_step(volume) / std::sqrt(12.0); }

NoiseEstimate estimate_noise(const Volume& volume, double iso, std::size_t max_crossings) {
    NoiseEstimate e;
    const auto range = value_range(volume, volume.source.empty() ? "volume" : volume.source);
    e.value_range = range[1] - range[0];
    e.sigma = visit(
        volume, [&](const auto& view) { return residual_sigma_typed(view, std::size_t(1) << 21, e.residual_samples); });
    e.sigma_fraction = e.value_range > 0 ? e.sigma / e.value_range : 0.0;

    std::vector<std::size_t> pts = visit(volume, [&](const auto& view) { return crossing_points(view, iso); });
    if (pts.empty()) return e;
    if (max_crossings > 0 && pts.size() > max_crossings) {
        // Every n-th point of the sorted list: spread over the whole surface, deterministic.
        const double step = double(pts.size()) / double(max_crossings);
        std::vector<std::size_t> kept;
        kept.reserve(max_crossings);
        for (std::size_t n = 0; n < max_crossings; ++n) kept.push_back(pts[static_cast<std::size_t>(n * step)]);
        pts.swap(kept);
    }
    e.crossings = pts.size();

    // Slope from a strongly smoothing filter (low noise gain); detail from the center difference
    // against Goss alpha 4, 7 taps (the paper's filter), both with the same Gaussian (sigma 1) across
    // the axis: their difference is then one 1-D kernel along the axis, and the smoothing across cuts
    // the noise's share of the difference twelvefold, so detail stays measurable on noisy data.
    const GradientFilter smooth = make_filter(spec_of("sobel+s1"));
    const GradientFilter sharp = make_filter(spec_of("goss:4:7+s1"));
    const GradientFilter central = make_filter(spec_of("central+s1"));
    const GradientField fs(volume, smooth), fa(volume, sharp), fb(volume, central);
    const Dims& d = volume.dims;
    double slope2 = 0, angle2 = 0;
    std::size_t angles = 0;
    for (std::size_t p : pts) {
        const std::size_t i = p % d[0], j = (p / d[0]) % d[1], k = p / (d[0] * d[1]);
        auto voxel_units = [&](Vec3 g) {
            for (int a = 0; a < 3; ++a) g[a] *= volume.spacing[a];
            return g;
        };
        const Vec3 gs = voxel_units(fs.at_grid(i, j, k));
        const Vec3 ga = voxel_units(fa.at_grid(i, j, k));
        const Vec3 gb = voxel_units(fb.at_grid(i, j, k));
        slope2 += dot(gs, gs);
        if (length(ga) > 0 && length(gb) > 0) {
            const double t = angle_degrees(ga, gb) * std::numbers::pi / 180.0;
            angle2 += t * t;
            ++angles;
        }
    }
    slope2 /= double(pts.size());
    // E|g_S|^2 = |grad f|^2 + 3 sigma^2 gain_S: remove the noise's share (never below a tenth of
    // the measured value, so a surface drowned in noise still gets a finite, large relative noise).
    const double noisy_share = 3.0 * e.sigma * e.sigma * noise_gain(smooth);
    e.surface_slope = std::sqrt(std::max(slope2 - noisy_share, 0.1 * slope2));
    e.relative_noise = e.surface_slope > 0 ? e.sigma / e.surface_slope : 0.0;

    // The angle between two estimates is |(g_A - g_B) perpendicular| / |g| for small angles; noise
    // puts variance sigma^2 sum (d_A - d_B)^2 in each of the two perpendicular components.
    std::vector<double> diff = sharp.derivative.taps;
    const int ra = sharp.derivative.radius(), rb = central.derivative.radius();
    for (int n = -rb; n <= rb; ++n) diff[static_cast<std::size_t>(n + ra)] -= central.derivative.at(n);
    const double cross = sum_squares(sharp.smoothing.taps);  // the same smoothing across for both
    const double noise_angle2 = 2.0 * e.relative_noise * e.relative_noise * sum_squares(diff) * cross * cross;
    e.detail_raw = angles ? std::sqrt(angle2 / double(angles)) : 0.0;
    e.detail = std::sqrt(std::max(0.0, e.detail_raw * e.detail_raw - noise_angle2));
    return e;
}

}  // namespace isokit
