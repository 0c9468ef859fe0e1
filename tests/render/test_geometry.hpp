#pragma once
// Hand-built test geometry: an icosphere with exact normals, points on a sphere, a faceted copy.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "isokit/mesh.hpp"

namespace isokit::test {

inline Vec3f unit(const Vec3f& v) {
    const float n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return {v[0] / n, v[1] / n, v[2] / n};
}

// Subdivided icosahedron of the given radius about `centre`; normals are the exact sphere normals.
inline TriangleMesh icosphere(int subdivisions, float radius = 1.0f, Vec3f centre = {0, 0, 0}) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<Vec3f> p{{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& v : p) v = unit(v);
    std::vector<std::uint32_t> f{0, 11, 5, 0, 5,  1,  0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                                 4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9,  4, 3, 4,  2, 3, 2, 6, 3,
                                 6, 8, 3, 8,  9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            p.push_back(unit({p[a][0] + p[b][0], p[a][1] + p[b][1], p[a][2] + p[b][2]}));
            const auto i = static_cast<std::uint32_t>(p.size() - 1);
            mid.emplace(key, i);
            return i;
        };
        std::vector<std::uint32_t> g;
        for (std::size_t i = 0; i < f.size(); i += 3) {
            const std::uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
            const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            g.insert(g.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        f = std::move(g);
    }
    TriangleMesh m;
    m.normals = p;
    for (const auto& v : p) m.positions.push_back({centre[0] + radius * v[0], centre[1] + radius * v[1], centre[2] + radius * v[2]});
    m.indices = std::move(f);
    return m;
}

// n points on the sphere (Fibonacci lattice) with exact normals; spacing = sqrt(area / n).
inline PointCloud sphere_points(int n, float radius = 1.0f) {
    PointCloud pc;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / n;
        const double r = std::sqrt(1.0 - z * z), phi = golden * i;
        const Vec3f u{static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)), static_cast<float>(z)};
        pc.normals.push_back(u);
        pc.positions.push_back({radius * u[0], radius * u[1], radius * u[2]});
    }
    pc.spacing = std::sqrt(4.0 * std::numbers::pi * radius * radius / n);
    return pc;
}

// The same triangles with unshared vertices carrying the face normal (what flat shading shows).
inline TriangleMesh faceted(const TriangleMesh& m) {
    TriangleMesh out;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3f& a = m.positions[m.indices[3 * t]];
        const Vec3f& b = m.positions[m.indices[3 * t + 1]];
        const Vec3f& c = m.positions[m.indices[3 * t + 2]];
        const Vec3f e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const Vec3f n = unit({e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]});
        for (const Vec3f* v : {&a, &b, &c}) {
            out.indices.push_back(static_cast<std::uint32_t>(out.positions.size()));
            out.positions.push_back(*v);
            out.normals.push_back(n);
        }
    }
    return out;
}

}  // namespace isokit::test
