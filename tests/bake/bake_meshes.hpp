#pragma once
// Meshes with UVs shared by the atlas and tangent tests and by tangent_fixtures (the comparison
// with the reference MikkTSpace in tests/js): each exercises one part of the algorithm.
#include <cmath>
#include <cstdint>
#include <vector>

#include "../common/icosphere.hpp"
#include "isokit/bake/atlas.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"

namespace isokit::test {

// A value in [0, 1) that depends only on (seed, i): deterministic jitter.
inline double hash01(std::uint64_t seed, std::uint64_t i) {
    std::uint64_t x = seed * 0x9E3779B97F4A7C15ull + i * 0xBF58476D1CE4E5B9ull + 1;
    x ^= x >> 31;
    x *= 0x94D049BB133111EBull;
    x ^= x >> 29;
    return double(x >> 11) * (1.0 / 9007199254740992.0);
}

// A latitude-longitude sphere of radius 1 with the usual seam (the u = 0 and u = 1 columns are
// separate vertices) and per-column pole vertices, so that the pole rows hold triangles with two
// corners at the same position (MikkTSpace's degenerate triangles). uv = (longitude / 2 pi,
// colatitude / pi): v grows downwards from the north pole, as in the glTF image convention.
inline AtlasMesh uv_sphere(int segments, int rings) {
    AtlasMesh a;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segments; ++j) {
            const double theta = M_PI * i / rings, phi = 2 * M_PI * j / segments;
            const Vec3 p{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
            a.mesh.positions.push_back(to_float(p));
            a.mesh.normals.push_back(to_float(p));
            a.uvs.push_back({float(j) / segments, float(i) / rings});
        }
    auto at = [&](int i, int j) { return std::uint32_t(i * (segments + 1) + j); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j)  // counter-clockwise seen from outside
            a.mesh.indices.insert(a.mesh.indices.end(),
                                  {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    a.texture_size = 512;
    return a;
}

// An icosphere with jittered vertices and normals (as a decimated mesh looks) and a spherical
// projection for uv: the triangles across the u seam are stretched over the whole texture with
// the other orientation, so vertex fans mix both orientations.
inline AtlasMesh irregular_mesh() {
    AtlasMesh a;
    a.mesh = icosphere(3);
    for (std::size_t v = 0; v < a.mesh.positions.size(); ++v) {
        Vec3 p = to_double(a.mesh.positions[v]);
        for (int k = 0; k < 3; ++k) p[k] += 0.04 * (hash01(1, 3 * v + k) - 0.5);
        Vec3 n = (1 / length(p)) * p;
        for (int k = 0; k < 3; ++k) n[k] += 0.2 * (hash01(2, 3 * v + k) - 0.5);
        n = (1 / length(n)) * n;
        a.mesh.positions[v] = to_float(p);
        a.mesh.normals[v] = to_float(n);
        const double u = std::atan2(p[1], p[0]) / (2 * M_PI) + 0.5;
        const double w = std::acos(std::clamp(p[2] / length(p), -1.0, 1.0)) / M_PI;
        a.uvs.push_back({float(u), float(w)});
    }
    a.texture_size = 512;
    return a;
}

// A wavy height field over [-1, 1]^2 with analytic normals whose u is mirrored at x = 0
// (u = |x| / 2): the column of vertices on the mirror line joins triangles of both orientations.
inline AtlasMesh mirrored_grid(int n) {
    AtlasMesh a;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            const double x = -1 + 2.0 * j / n, y = -1 + 2.0 * i / n;
            const double z = 0.1 * std::sin(3 * x) * std::cos(2 * y);
            const Vec3 g{-0.3 * std::cos(3 * x) * std::cos(2 * y), 0.2 * std::sin(3 * x) * std::sin(2 * y), 1};
            a.mesh.positions.push_back(to_float(Vec3{x, y, z}));
            a.mesh.normals.push_back(to_float((1 / length(g)) * g));
            a.uvs.push_back({float(std::fabs(x) / 2), float((1 - y) / 2)});
        }
    auto at = [&](int i, int j) { return std::uint32_t(i * (n + 1) + j); };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            a.mesh.indices.insert(a.mesh.indices.end(),
                                  {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    a.texture_size = 512;
    return a;
}

// Marching cubes of a built-in sample with central-difference normals.
inline TriangleMesh sample_surface(const std::string& spec) {
    const Sample s = make_sample(parse_sample_spec(spec));
    const GradientField field(s.volume, make_filter(parse_filter("central")));
    return marching_cubes(s.volume, s.iso, field);
}

}  // namespace isokit::test
