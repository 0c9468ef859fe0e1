#pragma once
// The risk estimate's vertices grouped by their distance from the volume's faces. Internal to libextract.
#include <cstddef>
#include <vector>

#include "isokit/gradient/surface_vertices.hpp"
#include "isokit/volume.hpp"

namespace isokit::risk_detail {

// Vertices grouped by how near their edge lies to a face of the volume, in voxels (0 .. kReach, at
// kReach no filter reads past a face). Clamping at the faces makes the filters' bias there unlike
// their bias inside, so each group gets its own mean squared bias; neighbouring distances share a
// group until it holds kMinGroup vertices, so that no group's mean rests on a handful of noisy
// terms.
struct FaceGroups {
    std::vector<std::size_t> distance;  // each vertex's distance from the nearest face, voxels (at most kReach)
    std::vector<std::size_t> of;        // the group of each vertex
    std::vector<std::size_t> size;      // vertices in each group
    std::size_t count = 0;
};

FaceGroups face_groups(const Dims& dims, const std::vector<SurfaceVertex>& vertices);

}  // namespace isokit::risk_detail
