#pragma once
// Topology checks of triangle meshes for the marching-cubes tests.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <ostream>
#include <set>
#include <vector>

#include "isokit/mesh.hpp"
#include "isokit/volume.hpp"

namespace mc_test {

struct MeshReport {
    std::size_t vertices = 0, edges = 0, faces = 0;
    std::size_t nonmanifold_edges = 0;      // used by more than two triangles
    std::size_t open_edges_inside = 0;      // used once but not lying on the volume border
    std::size_t open_edges_border = 0;      // used once, on a border plane
    std::size_t orientation_conflicts = 0;  // an edge traversed twice in the same direction
    std::size_t zero_area = 0, duplicate_positions = 0, unused_vertices = 0, bad_indices = 0;
    std::size_t non_finite = 0, non_unit_normals = 0;
    std::size_t components = 0;
    long euler() const { return long(vertices) - long(edges) + long(faces); }
    bool closed_manifold() const {
        return nonmanifold_edges == 0 && open_edges_inside == 0 && open_edges_border == 0 &&
               orientation_conflicts == 0 && zero_area == 0 && duplicate_positions == 0 && unused_vertices == 0 &&
               bad_indices == 0 && non_finite == 0 && non_unit_normals == 0;
    }
    // Open only on the volume border.
    bool bordered_manifold() const {
        return nonmanifold_edges == 0 && open_edges_inside == 0 && orientation_conflicts == 0 && zero_area == 0 &&
               duplicate_positions == 0 && unused_vertices == 0 && bad_indices == 0 && non_finite == 0 &&
               non_unit_normals == 0;
    }
};

inline std::ostream& operator<<(std::ostream& o, const MeshReport& r) {
    return o << "V " << r.vertices << " E " << r.edges << " F " << r.faces << " chi " << r.euler() << " components "
             << r.components << " nonmanifold " << r.nonmanifold_edges << " open-inside " << r.open_edges_inside
             << " open-border " << r.open_edges_border << " orientation " << r.orientation_conflicts << " zero-area "
             << r.zero_area << " duplicates " << r.duplicate_positions << " unused " << r.unused_vertices
             << " bad-index " << r.bad_indices << " non-finite " << r.non_finite << " non-unit " << r.non_unit_normals;
}

inline MeshReport check_mesh(const isokit::TriangleMesh& m, const isokit::Volume& vol) {
    MeshReport r;
    r.vertices = m.positions.size();
    r.faces = m.triangle_count();
    if (m.normals.size() != m.positions.size()) ++r.bad_indices;
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        for (int a = 0; a < 3; ++a)
            if (!std::isfinite(m.positions[v][a]) || !std::isfinite(m.normals[v][a])) ++r.non_finite;
        const double len =
            std::sqrt(double(m.normals[v][0]) * m.normals[v][0] + double(m.normals[v][1]) * m.normals[v][1] +
                      double(m.normals[v][2]) * m.normals[v][2]);
        if (std::abs(len - 1.0) > 1e-5) ++r.non_unit_normals;
    }
    {
        std::vector<isokit::Vec3f> p = m.positions;
        std::sort(p.begin(), p.end());
        r.duplicate_positions = std::size_t(p.end() - std::unique(p.begin(), p.end()));
    }
    // Border planes: float coordinates computed the way the extractor computes them.
    auto on_plane = [&](const isokit::Vec3f& p, int axis, int side) {
        const double c = vol.origin[axis] + (side ? double(vol.dims[axis] - 1) : 0.0) * vol.spacing[axis];
        return p[axis] == static_cast<float>(c);
    };
    auto on_common_border = [&](std::uint32_t a, std::uint32_t b) {
        for (int axis = 0; axis < 3; ++axis)
            for (int side = 0; side < 2; ++side)
                if (on_plane(m.positions[a], axis, side) && on_plane(m.positions[b], axis, side)) return true;
        return false;
    };
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    std::vector<char> used(r.vertices, 0);
    std::vector<std::uint32_t> parent(r.vertices);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (std::size_t t = 0; t < r.faces; ++t) {
        const std::uint32_t* v = &m.indices[3 * t];
        if (v[0] >= r.vertices || v[1] >= r.vertices || v[2] >= r.vertices || v[0] == v[1] || v[1] == v[2] ||
            v[0] == v[2]) {
            ++r.bad_indices;
            continue;
        }
        std::array<double, 3> e1, e2;
        for (int a = 0; a < 3; ++a) {
            e1[a] = double(m.positions[v[1]][a]) - m.positions[v[0]][a];
            e2[a] = double(m.positions[v[2]][a]) - m.positions[v[0]][a];
        }
        const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                     cz = e1[0] * e2[1] - e1[1] * e2[0];
        if (cx * cx + cy * cy + cz * cz == 0) ++r.zero_area;
        for (int q = 0; q < 3; ++q) {
            used[v[q]] = 1;
            directed[{v[q], v[(q + 1) % 3]}]++;
            parent[find(v[q])] = find(v[(q + 1) % 3]);
        }
    }
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> undirected;
    for (const auto& [e, n] : directed) {
        if (n > 1) r.orientation_conflicts += std::size_t(n - 1);
        undirected[{std::min(e.first, e.second), std::max(e.first, e.second)}] += n;
    }
    r.edges = undirected.size();
    for (const auto& [e, n] : undirected) {
        if (n > 2) ++r.nonmanifold_edges;
        else if (n == 2 && directed.count({e.second, e.first}) == 0) ++r.orientation_conflicts;
        else if (n == 1) (on_common_border(e.first, e.second) ? r.open_edges_border : r.open_edges_inside)++;
    }
    std::set<std::uint32_t> roots;
    for (std::size_t v = 0; v < r.vertices; ++v) {
        if (!used[v]) ++r.unused_vertices;
        else roots.insert(find(std::uint32_t(v)));
    }
    r.components = roots.size();
    return r;
}

template <class T, class F>
isokit::Volume volume_from(isokit::Dims dims, F&& f) {
    isokit::Volume v = isokit::make_volume(dims, isokit::voxel_type_of<T>::value, "test volume");
    auto& data = std::get<std::vector<T>>(v.voxels);
    for (std::size_t k = 0; k < dims[2]; ++k)
        for (std::size_t j = 0; j < dims[1]; ++j)
            for (std::size_t i = 0; i < dims[0]; ++i) data[v.index(i, j, k)] = static_cast<T>(f(i, j, k));
    v.source = "test volume";
    return v;
}

}  // namespace mc_test
