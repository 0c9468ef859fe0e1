#include "isokit/mesh.hpp"

#include <algorithm>

namespace isokit {

Bounds bounds_of(const std::vector<Vec3f>& positions) {
    Bounds b;
    for (const auto& p : positions) {
        for (int a = 0; a < 3; ++a) {
            if (!b.valid || p[a] < b.lo[a]) b.lo[a] = p[a];
            if (!b.valid || p[a] > b.hi[a]) b.hi[a] = p[a];
        }
        b.valid = true;
    }
    return b;
}

std::vector<Vec3> face_normal_sums(const std::vector<Vec3f>& positions, const std::vector<std::uint32_t>& indices,
                                   std::span<const std::uint32_t> only) {
    const bool every = only.empty();
    std::vector<Vec3> sum(every ? positions.size() : only.size(), Vec3{0, 0, 0});
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const std::uint32_t* v = &indices[t];
        const Vec3 a = to_double(positions[v[0]]);
        const Vec3 n = cross(to_double(positions[v[1]]) - a, to_double(positions[v[2]]) - a);
        for (int k = 0; k < 3; ++k) {
            std::size_t slot = v[k];
            if (!every) {
                const auto it = std::lower_bound(only.begin(), only.end(), v[k]);
                if (it == only.end() || *it != v[k]) continue;
                slot = static_cast<std::size_t>(it - only.begin());
            }
            sum[slot] = sum[slot] + n;
        }
    }
    return sum;
}

std::vector<Vec3f> area_weighted_normals(const std::vector<Vec3f>& positions,
                                         const std::vector<std::uint32_t>& indices) {
    const std::vector<Vec3> sum = face_normal_sums(positions, indices);
    std::vector<Vec3f> out(sum.size());
    for (std::size_t i = 0; i < sum.size(); ++i) {
        const Vec3 n = normalized_or_zero(sum[i]);
        out[i] = n == Vec3{0, 0, 0} ? Vec3f{0, 0, 1} : to_float(n);
    }
    return out;
}

}  // namespace isokit
