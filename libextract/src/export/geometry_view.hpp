#pragma once
// A borrowed view of what a writer stores, so that meshes and point clouds share one code path
// without copying: indices == nullptr means a point cloud.
#include <cstdint>
#include <string>
#include <vector>

#include "isokit/mesh.hpp"

namespace isokit {

struct GeometryView {
    const std::vector<Vec3f>* positions = nullptr;
    const std::vector<Vec3f>* normals = nullptr;
    const std::vector<std::uint32_t>* indices = nullptr;  // nullptr: points

    bool points() const { return indices == nullptr; }
    std::size_t vertex_count() const { return positions->size(); }
    std::size_t triangle_count() const { return indices ? indices->size() / 3 : 0; }
};

GeometryView view_of(const TriangleMesh& mesh);
GeometryView view_of(const PointCloud& points);

// Checks what every format needs, throwing Error naming `path`: normals.size() == positions.size(),
// indices.size() % 3 == 0, each index < vertex count, finite values, and at most 2^32 - 1 vertices
// (the largest count whose indices fit u32 without the value glTF reserves for primitive restart).
void check_geometry(const std::string& path, const GeometryView& geometry);

// Refuses more vertices than u32 indices can address; separate so the limit is testable without
// allocating a mesh of that size.
void check_vertex_limit(const std::string& path, std::uint64_t vertex_count);

// GLB stores its total length in a u32 and the spec caps it at 2^31 - 1 bytes (2 GiB - 1) so that
// signed 32-bit readers cope; refuses larger files before anything is written.
inline constexpr std::uint64_t glb_max_bytes = 0x7FFFFFFFull;
void check_glb_size(const std::string& path, std::uint64_t total_bytes);

}  // namespace isokit
