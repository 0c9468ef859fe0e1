#pragma once
// Internal: the analytic samples. Each builder returns a Sample whose volume has its geometry
// (dims, spacing, origin) but no voxels yet; make_sample() fills them from `truth`.
#include <string>

#include "isokit/samples/sample.hpp"

namespace isokit::detail {

Sample build_sphere(const Dims& dims, const std::string& what);
Sample build_torus(const Dims& dims, const std::string& what);
Sample build_marschner_lobb(const Dims& dims, const std::string& what);

// Samples `truth.value` at every grid point of `s.volume` (plus noise of standard deviation
// noise * grid value range) into voxels of `type`; integer types get the linear range map.
void fill_sample_volume(Sample& s, VoxelType type, double noise, std::uint64_t seed, std::size_t max_bytes);

}  // namespace isokit::detail
