#pragma once
// Hand-built geometry with known normals for the export tests (marching cubes is tested elsewhere).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>

#include "../common/icosphere.hpp"
#include "isokit/mesh.hpp"

namespace isokit::test {

// A flat n x n grid in z = 0 (normals +z): enough vertices to need u32 indices when n > 256.
inline TriangleMesh grid(std::uint32_t n) {
    TriangleMesh m;
    for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x) {
            m.positions.push_back({float(x) * 0.25f, float(y) * 0.25f, 0});
            m.normals.push_back({0, 0, 1});
        }
    for (std::uint32_t y = 0; y + 1 < n; ++y)
        for (std::uint32_t x = 0; x + 1 < n; ++x) {
            const std::uint32_t a = y * n + x, b = a + 1, c = a + n, d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    return m;
}

inline PointCloud sphere_points(int subdivisions) {
    const TriangleMesh m = icosphere(subdivisions, 2.0, {1, -2, 3});
    PointCloud p;
    p.positions = m.positions;
    p.normals = m.normals;
    p.spacing = 0.1;
    return p;
}

inline double angle_deg(const Vec3f& a, const Vec3f& b) {
    const Vec3 x = to_double(a), y = to_double(b);
    const double c = dot(x, y) / (length(x) * length(y));
    return std::acos(std::clamp(c, -1.0, 1.0)) * 180 / M_PI;
}

inline std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline void spit(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

// A fresh, empty folder for one test.
inline std::string scratch(const std::string& name) {
    const auto dir = std::filesystem::path(ISOKIT_BINARY_DIR) / "test-scratch" / "export" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

inline std::size_t files_in(const std::string& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
    return n;
}

}  // namespace isokit::test
