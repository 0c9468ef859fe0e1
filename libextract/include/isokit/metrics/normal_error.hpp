#pragma once
// Per-vertex angular error of a set of normals against a reference gradient: the exact gradient of
// a sample, or another filter's gradient field. The one definition bench, compare and render use.
#include <cstddef>
#include <functional>
#include <vector>

#include "isokit/metrics/angular_error.hpp"
#include "isokit/vec.hpp"

namespace isokit {

// A gradient at a physical position (value units per physical unit): the exact gradient of the
// function a volume samples, or an estimate such as GradientField::interpolate. The reference
// normal is -gradient / |gradient|. Must be safe to call from several threads at once.
using GradientFunction = std::function<Vec3(const Vec3&)>;

struct NormalErrors {
    // Degrees between normals[i] and the reference normal at positions[i], one per vertex, for
    // false colour. A vertex without a reference normal holds 0 (the bottom of a colour map).
    std::vector<float> degrees;
    // Over the measured vertices only, computed in double from the unrounded angles. Empty
    // (count 0) when no vertex has a reference normal.
    AngularErrorStats stats;
    // Vertices left out: the reference gradient vanishes there or is not finite, so the reference
    // has no normal to measure against (counting them as 0 degrees would flatter a filter).
    std::size_t unmeasured = 0;
};

// The angle, in degrees, between each normals[i] and -reference(positions[i]) (atan2 of the cross
// and dot products, in double). Each vertex depends on itself only and the statistics are summed
// in vertex order, so the result is the same for any `threads` (0: all cores). Throws Error when
// the sizes differ.
NormalErrors normal_errors(const std::vector<Vec3f>& positions, const std::vector<Vec3f>& normals,
                           const GradientFunction& reference, int threads = 0);

}  // namespace isokit
