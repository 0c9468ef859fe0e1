#pragma once
// Dividing cubes (Cline, Lorensen et al. 1988): oriented points on the iso-surface.
#include <cstddef>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/mesh.hpp"
#include "isokit/volume.hpp"

namespace isokit {

struct DividingCubesOptions {
    double spacing = 0.0;   // wanted point spacing, physical units; 0: one subcell per voxel edge
    int image_size = 0;     // > 0: dense enough for an image_size-pixel preview of the whole volume
    bool project = false;   // Newton steps onto the trilinear iso-surface
    int threads = 0;        // 0: all cores; same output for every thread count
    std::size_t max_bytes = 0;  // refuse requests whose estimated output exceeds this (0: machine memory)
};

struct DividingCubesStats {
    int subdivisions = 0;            // n: each crossed cell is split into n x n x n subcells
    std::size_t crossed_cells = 0;
    std::size_t estimated_points = 0;
    double seconds = 0;
};

PointCloud dividing_cubes(const Volume& volume, double iso, const GradientField& field,
                          const DividingCubesOptions& options = {}, DividingCubesStats* stats = nullptr);

}  // namespace isokit
