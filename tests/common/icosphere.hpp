#pragma once
// The icosphere the export and render tests share: a sphere whose vertex normals are known exactly.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "isokit/mesh.hpp"

namespace isokit::test {

// Icosphere of radius r around c: every normal is exactly radial (then rounded to float), triangles
// counter-clockwise seen from outside. subdivisions 0 -> 12 vertices, 4 -> 2562.
inline TriangleMesh icosphere(int subdivisions, double r = 1.0, Vec3 c = {0, 0, 0}) {
    const double t = (1 + std::sqrt(5.0)) / 2;
    std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    for (auto& p : v) p = (1 / length(p)) * p;
    std::vector<std::uint32_t> f = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                                    4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                                    6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            Vec3 m = 0.5 * (v[a] + v[b]);
            v.push_back((1 / length(m)) * m);
            return mid[key] = static_cast<std::uint32_t>(v.size() - 1);
        };
        std::vector<std::uint32_t> g;
        for (std::size_t k = 0; k < f.size(); k += 3) {
            const auto a = f[k], b = f[k + 1], c2 = f[k + 2];
            const auto ab = midpoint(a, b), bc = midpoint(b, c2), ca = midpoint(c2, a);
            g.insert(g.end(), {a, ab, ca, b, bc, ab, c2, ca, bc, ab, bc, ca});
        }
        f = g;
    }
    TriangleMesh m;
    for (const auto& p : v) {
        m.positions.push_back(to_float(c + r * p));
        m.normals.push_back(to_float(p));
    }
    m.indices = f;
    return m;
}

}  // namespace isokit::test
