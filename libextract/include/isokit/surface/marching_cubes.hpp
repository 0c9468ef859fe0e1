#pragma once
// Marching cubes with normals from the trilinearly interpolated gradient of a chosen filter.
#include <cstddef>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/mesh.hpp"
#include "isokit/volume.hpp"

namespace isokit {

struct MarchingCubesOptions {
    int threads = 0;  // 0: all cores. The output is the same bytes for every thread count.
};

// Timings of the stages, seconds (filled when `stats` is given).
struct MarchingCubesStats {
    double classify_seconds = 0, triangles_seconds = 0, normals_seconds = 0, total_seconds = 0;
    std::size_t gradient_points = 0;  // grid points whose gradient was computed
};

// Extracts the iso-surface value == iso as a closed, crack-free indexed mesh (open only where it
// leaves the volume). Vertices lie on grid edges, one per crossed edge, in physical coordinates;
// the normal is -(interpolated gradient)/|..|, or the area-weighted face normal where that vanishes.
// An iso outside the value range gives an empty mesh.
TriangleMesh marching_cubes(const Volume& volume, double iso, const GradientField& field,
                            const MarchingCubesOptions& options = {}, MarchingCubesStats* stats = nullptr);

}  // namespace isokit
