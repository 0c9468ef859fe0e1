#pragma once
// The plain geometry that extraction produces and export/render consume.
#include <cstdint>
#include <span>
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

// For each vertex, the sum of the unnormalised face normals cross(b - a, c - a) (length twice the
// area, counter-clockwise orientation) of the triangles that use it, in double, summed in triangle
// order. indices holds three vertex indices per triangle, each < positions.size(). With `only`
// (vertex ids, sorted ascending, unique) the sums of those vertices alone: result[q] belongs to
// only[q], for the few vertices of a large mesh that need one; empty: every vertex.
std::vector<Vec3> face_normal_sums(const std::vector<Vec3f>& positions, const std::vector<std::uint32_t>& indices,
                                   std::span<const std::uint32_t> only = {});

// Area-weighted vertex normals: face_normal_sums normalised. A vertex without any non-degenerate
// triangle gets (0, 0, 1), so no NaN ever appears. For meshes that arrive without normals.
std::vector<Vec3f> area_weighted_normals(const std::vector<Vec3f>& positions,
                                         const std::vector<std::uint32_t>& indices);

}  // namespace isokit
