#pragma once
// isokit's own decimator: quadric half-edge collapses that keep the topology (the link condition)
// and the fine surface's side, down to a face count or until no collapse passes the checks.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "isokit/mesh.hpp"
#include "isokit/vec.hpp"

namespace isokit::detail {

// The triangles (indices into mesh's vertices, in the order of the fine triangles they were) left
// after collapsing edges of `mesh` in order of quadric error (Garland-Heckbert, area-weighted planes),
// each collapse moving one end point onto the other, until at most `target` remain or no collapse
// passes the checks. A collapse is refused when it would
// - change the topology: the end points' common neighbours must be the edge's opposite vertices
//   (the link condition), and no vertex may be left with fewer than three neighbours (nor more
//   than 16: slivers, and the cost of every later test there);
// - move a border vertex (open edges stay as they are);
// - fold a face over (its normal against its normal before), or leave the side of the fine
//   surface: the face normal must agree with the sum of its corners' `side` normals.
// Candidates are queued by cost and tested when their turn comes. Serial and free of hashing, so
// the result depends on the mesh alone.
std::vector<std::uint32_t> collapse_edges(const TriangleMesh& mesh, const std::vector<Vec3>& side, std::size_t target);

}  // namespace isokit::detail
