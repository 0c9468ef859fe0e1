#pragma once
// Hand-built geometry with known normals for the export tests (marching cubes is tested elsewhere).
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

// The JSON of a .gltf file, or the JSON chunk of a .glb.
inline nlohmann::json gltf_json(const std::string& path) {
    const std::string s = slurp(path);
    if (!path.ends_with(".glb")) return nlohmann::json::parse(s);
    if (s.substr(0, 4) != "glTF") throw std::runtime_error(path + ": no GLB magic");
    std::uint32_t n = 0;
    std::memcpy(&n, s.data() + 12, 4);
    return nlohmann::json::parse(s.substr(20, n));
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

// A 4x4 RGB PNG of the flat tangent-space normal (128, 128, 255), written by hand (zlib, CRCs).
inline std::vector<std::uint8_t> flat_normal_map_png() {
    return {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44,
            0x52, 0x00, 0x00, 0x00, 0x04, 0x00, 0x00, 0x00, 0x04, 0x08, 0x02, 0x00, 0x00, 0x00, 0x26,
            0x93, 0x09, 0x29, 0x00, 0x00, 0x00, 0x10, 0x49, 0x44, 0x41, 0x54, 0x78, 0xda, 0x63, 0x68,
            0x68, 0xf8, 0x0f, 0x47, 0x0c, 0xc4, 0x71, 0x00, 0x36, 0xd1, 0x1f, 0xf1, 0x02, 0xd7, 0x21,
            0x2b, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
}

// Spherical texture coordinates in [0, 1] (u around z, v from the +z pole) and unit tangents
// along u (w = +1; +x where the pole makes u undefined) for a mesh centred at `centre`.
inline void sphere_uv_tangents(const TriangleMesh& m, const Vec3& centre, std::vector<Vec2f>& uv,
                               std::vector<Vec4f>& t) {
    uv.clear();
    t.clear();
    for (const Vec3f& p : m.positions) {
        const Vec3 d = to_double(p) - centre;
        const double r = length(d), phi = std::atan2(d[1], d[0]);
        uv.push_back({float(phi / (2 * M_PI) + 0.5), float(std::acos(std::clamp(d[2] / r, -1.0, 1.0)) / M_PI)});
        const double h = std::hypot(d[0], d[1]);
        if (h > 1e-9 * r) t.push_back({float(-d[1] / h), float(d[0] / h), 0.f, 1.f});
        else t.push_back({1.f, 0.f, 0.f, 1.f});
    }
}

inline std::size_t files_in(const std::string& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
    return n;
}

}  // namespace isokit::test
