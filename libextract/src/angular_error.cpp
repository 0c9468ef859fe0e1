#include "isokit/metrics/angular_error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "isokit/error.hpp"

namespace isokit {

double angle_degrees(const Vec3& a, const Vec3& b) {
    const double la = length(a), lb = length(b);
    if (!(la > 0) || !(lb > 0)) return 0.0;
    // atan2 of |a x b| and a.b stays accurate for tiny and near-180 degree angles, unlike acos.
    return std::atan2(length(cross(a, b)), dot(a, b)) * 180.0 / std::numbers::pi;
}

std::vector<double> angular_errors(const std::vector<Vec3f>& a, const std::vector<Vec3f>& b) {
    if (a.size() != b.size()) throw Error("angular error: normal sets differ in size");
    std::vector<double> out(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = angle_degrees(to_double(a[i]), to_double(b[i]));
    return out;
}

AngularErrorStats summarize(std::vector<double> e) {
    AngularErrorStats s;
    s.count = e.size();
    if (e.empty()) return s;
    double sum = 0, sum2 = 0;
    for (double x : e) {
        sum += x;
        sum2 += x * x;
        s.max = std::max(s.max, x);
    }
    s.mean = sum / e.size();
    s.rms = std::sqrt(sum2 / e.size());
    // Nearest-rank 95th percentile.
    const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * e.size())) - 1;
    std::nth_element(e.begin(), e.begin() + rank, e.end());
    s.p95 = e[rank];
    return s;
}

}  // namespace isokit
