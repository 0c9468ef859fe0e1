#pragma once
// Internal to the export module: normals for files that carry none (PLY/OBJ from other tools).
#include <cstdint>
#include <vector>

#include "isokit/vec.hpp"

namespace isokit {

// Area-weighted vertex normals (sum of the unnormalised face normals of the incident triangles),
// unit length; a vertex without any non-degenerate triangle gets (0, 0, 1) so no NaN ever appears.
std::vector<Vec3f> area_weighted_normals(const std::vector<Vec3f>& positions, const std::vector<std::uint32_t>& indices);

}  // namespace isokit
