#include "geometry_view.hpp"

#include <cmath>

#include "isokit/error.hpp"

namespace isokit {

GeometryView view_of(const TriangleMesh& mesh) { return {&mesh.positions, &mesh.normals, &mesh.indices}; }

GeometryView view_of(const PointCloud& points) { return {&points.positions, &points.normals, nullptr}; }

void check_vertex_limit(const std::string& path, std::uint64_t vertex_count) {
    if (vertex_count > 0xFFFFFFFFull)
        throw Error(path + ": " + std::to_string(vertex_count) +
                    " vertices are more than u32 indices can address (at most 4294967295); refusing to write");
}

void check_glb_size(const std::string& path, std::uint64_t total_bytes) {
    if (total_bytes > glb_max_bytes)
        throw Error(path + ": the GLB would be " + std::to_string(total_bytes) +
                    " bytes, beyond the format's 2 GiB limit (2147483647 bytes); write .gltf + .bin or use "
                    "Draco or meshopt compression");
}

void check_geometry(const std::string& path, const GeometryView& g) {
    const auto& p = *g.positions;
    const auto& n = *g.normals;
    check_vertex_limit(path, p.size());
    if (n.size() != p.size())
        throw Error(path + ": " + std::to_string(p.size()) + " positions but " + std::to_string(n.size()) +
                    " normals; every vertex needs one normal");
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int a = 0; a < 3; ++a)
            if (!std::isfinite(p[i][a]) || !std::isfinite(n[i][a]))
                throw Error(path + ": vertex " + std::to_string(i) + " has a non-finite position or normal");
    if (!g.indices) return;
    const auto& idx = *g.indices;
    if (idx.size() % 3 != 0)
        throw Error(path + ": " + std::to_string(idx.size()) + " indices is not a whole number of triangles");
    for (std::size_t i = 0; i < idx.size(); ++i)
        if (idx[i] >= p.size())
            throw Error(path + ": index " + std::to_string(i) + " is " + std::to_string(idx[i]) +
                        ", but there are only " + std::to_string(p.size()) + " vertices");
}

}  // namespace isokit
