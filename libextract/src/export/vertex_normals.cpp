#include "vertex_normals.hpp"

namespace isokit {

std::vector<Vec3f> area_weighted_normals(const std::vector<Vec3f>& positions, const std::vector<std::uint32_t>& indices) {
    std::vector<Vec3> sum(positions.size(), Vec3{0, 0, 0});
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const Vec3 a = to_double(positions[indices[t]]);
        const Vec3 n = cross(to_double(positions[indices[t + 1]]) - a, to_double(positions[indices[t + 2]]) - a);
        for (int k = 0; k < 3; ++k) sum[indices[t + k]] = sum[indices[t + k]] + n;
    }
    std::vector<Vec3f> out(positions.size());
    for (std::size_t i = 0; i < sum.size(); ++i) {
        const double l = length(sum[i]);
        out[i] = l > 0 && std::isfinite(l) ? to_float((1.0 / l) * sum[i]) : Vec3f{0, 0, 1};
    }
    return out;
}

}  // namespace isokit
