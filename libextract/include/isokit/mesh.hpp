#pragma once
// The plain geometry that extraction produces and export/render consume.
#include <cstdint>
#include <vector>

#include "isokit/vec.hpp"

namespace isokit {

// Indexed triangle mesh in physical coordinates. normals[i] is the unit normal of positions[i];
// indices holds three vertex indices per triangle, counter-clockwise seen from the normal's side.
struct TriangleMesh {
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;
    std::vector<std::uint32_t> indices;

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t triangle_count() const { return indices.size() / 3; }
};

// Oriented surface points (dividing cubes); spacing is the nominal distance between neighbours,
// which the renderer uses as the disc radius.
struct PointCloud {
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;
    double spacing = 0.0;

    std::size_t size() const { return positions.size(); }
};

// Axis-aligned bounds of a set of positions; empty() when there are none.
struct Bounds {
    Vec3 lo{0, 0, 0}, hi{0, 0, 0};
    bool valid = false;
    bool empty() const { return !valid; }
};
Bounds bounds_of(const std::vector<Vec3f>& positions);

}  // namespace isokit
