#pragma once
// Connectivity of an indexed triangle mesh: its connected pieces (triangles that share a vertex
// belong together) and its open edges. Used to drop the specks that noise leaves around a surface
// and to tell closed surfaces from open ones.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "isokit/mesh.hpp"

namespace isokit {

struct MeshComponents {
    std::vector<std::uint32_t> of_triangle;  // component id of each triangle
    std::vector<std::size_t> triangles;      // triangle count of each component
    std::size_t count() const { return triangles.size(); }
};

// Components numbered in the order of their first triangle, so the numbering depends only on the
// mesh. Indices must be in range (as every isokit mesh's are).
MeshComponents connected_components(const TriangleMesh& mesh);

// Which components to keep: at least `min_triangles` triangles, and with `largest` only the one
// with the most triangles (the first of equals).
struct ComponentFilter {
    bool largest = false;
    std::size_t min_triangles = 0;
    bool active() const { return largest || min_triangles > 0; }
};

// The mesh restricted to the kept components: triangles and vertices keep their relative order,
// unused vertices are dropped. `before`/`after` receive the component counts when given.
TriangleMesh filter_components(const TriangleMesh& mesh, const ComponentFilter& filter, std::size_t* before = nullptr,
                               std::size_t* after = nullptr);

// Edges used by exactly one triangle. Zero for a closed surface; a viewer must then draw both
// sides of an open one.
std::size_t boundary_edge_count(const TriangleMesh& mesh);

}  // namespace isokit
