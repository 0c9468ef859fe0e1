#include "isokit/mesh_components.hpp"

#include <algorithm>
#include <numeric>

namespace isokit {

MeshComponents connected_components(const TriangleMesh& mesh) {
    const std::size_t nt = mesh.triangle_count();
    std::vector<std::uint32_t> parent(mesh.vertex_count());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (std::size_t t = 0; t < nt; ++t) {
        const std::uint32_t* v = &mesh.indices[3 * t];
        const std::uint32_t r = find(v[0]);
        parent[find(v[1])] = r;
        parent[find(v[2])] = r;
    }
    MeshComponents c;
    c.of_triangle.resize(nt);
    constexpr std::uint32_t none = ~std::uint32_t(0);
    std::vector<std::uint32_t> id_of_root(mesh.vertex_count(), none);
    for (std::size_t t = 0; t < nt; ++t) {
        std::uint32_t& id = id_of_root[find(mesh.indices[3 * t])];
        if (id == none) {
            id = static_cast<std::uint32_t>(c.triangles.size());
            c.triangles.push_back(0);
        }
        c.of_triangle[t] = id;
        ++c.triangles[id];
    }
    return c;
}

TriangleMesh filter_components(const TriangleMesh& mesh, const ComponentFilter& filter, std::size_t* before,
                               std::size_t* after) {
    const MeshComponents c = connected_components(mesh);
    std::vector<char> keep(c.count());
    for (std::size_t i = 0; i < c.count(); ++i) keep[i] = c.triangles[i] >= filter.min_triangles;
    if (filter.largest && c.count() > 0) {
        std::size_t best = c.count();
        for (std::size_t i = 0; i < c.count(); ++i)
            if (keep[i] && (best == c.count() || c.triangles[i] > c.triangles[best])) best = i;
        std::fill(keep.begin(), keep.end(), 0);
        if (best < c.count()) keep[best] = 1;
    }
    if (before) *before = c.count();
    if (after) *after = static_cast<std::size_t>(std::count(keep.begin(), keep.end(), 1));
    constexpr std::uint32_t none = ~std::uint32_t(0);
    std::vector<std::uint32_t> new_index(mesh.vertex_count(), none);
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
        if (keep[c.of_triangle[t]])
            for (int k = 0; k < 3; ++k) new_index[mesh.indices[3 * t + k]] = 0;
    TriangleMesh out;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        if (new_index[v] == none) continue;
        new_index[v] = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(mesh.positions[v]);
        out.normals.push_back(mesh.normals[v]);
    }
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
        if (keep[c.of_triangle[t]])
            for (int k = 0; k < 3; ++k) out.indices.push_back(new_index[mesh.indices[3 * t + k]]);
    return out;
}

std::size_t boundary_edge_count(const TriangleMesh& mesh) {
    std::vector<std::uint64_t> edges;
    edges.reserve(mesh.indices.size());
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            const std::uint64_t a = mesh.indices[3 * t + k], b = mesh.indices[3 * t + (k + 1) % 3];
            edges.push_back(std::min(a, b) << 32 | std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    std::size_t open = 0;
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        open += j - i == 1;
        i = j;
    }
    return open;
}

}  // namespace isokit
