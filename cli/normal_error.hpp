#pragma once
// Per-vertex angular error of extracted normals, against the analytic gradient of a sample or
// against another filter's gradient field. The normal convention is n = -grad f / |grad f|.
#include <vector>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/vec.hpp"
#include "isokit/world_frame.hpp"

namespace isokit::cli {

// Degrees between normals[i] and -truth.gradient(positions[i]); 0 where the true gradient vanishes.
// Positions and normals are in `frame` of `volume` (truth is known in its index frame).
std::vector<float> errors_against_truth(const std::vector<Vec3f>& positions, const std::vector<Vec3f>& normals,
                                        const AnalyticField& truth, const Volume& volume, Frame frame, int threads);

// Degrees between normals[i] and -reference.interpolate(positions[i]), positions and normals in
// `frame` of the reference's volume.
std::vector<float> errors_against_field(const std::vector<Vec3f>& positions, const std::vector<Vec3f>& normals,
                                        const GradientField& reference, Frame frame, int threads);

}  // namespace isokit::cli
