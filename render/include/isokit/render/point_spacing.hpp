#pragma once
// The spacing of a point set read from a file (which does not record it), so that its discs can
// be sized like those of freshly extracted points.
#include <vector>

#include "isokit/vec.hpp"

namespace isokit::render {

// The median distance from a point to its nearest other point, over up to 2048 points taken evenly
// through the list (coincident points ignored). 0 for fewer than two distinct points.
double estimate_point_spacing(const std::vector<Vec3f>& positions);

}  // namespace isokit::render
