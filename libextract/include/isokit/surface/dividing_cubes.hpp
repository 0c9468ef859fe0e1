#pragma once
// Dividing cubes (Cline, Lorensen, Ludke, Crawford & Teeter 1988, "Two algorithms for the
// three-dimensional reconstruction of tomograms"): oriented points on the iso-surface.
//
// Every cell the surface crosses is split into n x n x n subcells; values at subcell corners come
// from trilinear interpolation of the cell's 8 voxels, and each subcell whose corners straddle the
// iso value yields one point at its centre. The normal is -g/|g| with g the trilinear interpolation
// of the chosen filter's gradients at the cell corners (the paper's adjustable-gradient normals).
// "Inside" means value >= iso. Nothing is stored per cell or subcell; only the output grows.
#include <cstddef>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/mesh.hpp"
#include "isokit/volume.hpp"
#include "isokit/world_frame.hpp"

namespace isokit {

struct DividingCubesOptions {
    double spacing = 0.0;        // wanted point spacing, physical units; 0: one subcell per voxel edge
    int image_size = 0;          // > 0: dense enough for an image_size-pixel preview of the whole volume
    bool project = false;        // Newton steps onto the trilinear iso-surface
    int threads = 0;             // 0: all cores; same output for every thread count
    std::size_t max_bytes = 0;   // refuse requests whose estimated output exceeds this (0: machine memory)
    Frame frame = Frame::world;  // world: points and normals in the volume's world frame; index: axis-aligned
};

struct DividingCubesStats {
    int subdivisions = 0;  // n: each crossed cell is split into n x n x n subcells
    std::size_t crossed_cells = 0;
    std::size_t estimated_points = 0;
    double seconds = 0;
    // --project: mean and largest distance (physical units) the Newton steps moved a point.
    double mean_projection = 0;
    double max_projection = 0;
};

// n for a volume and options: the smallest n whose subcell edge (spacing of each axis / n) is at
// most options.spacing; with image_size N, at most the pixel footprint of an N-pixel view of the
// whole volume (bounding-box diagonal / N, as a camera fitted to the bounds sees it); else 1.
// Throws Error for a negative or non-finite spacing, both spacing and image_size given, or an n
// beyond 4096.
int dividing_cubes_subdivisions(const Volume& volume, const DividingCubesOptions& options);

// PointCloud::spacing for n subdivisions: the subcell edge of the longest voxel axis.
double dividing_cubes_point_spacing(const Volume& volume, int subdivisions);

// The point set. Positions in physical units (options.frame), in slab order (deterministic for any thread count);
// PointCloud::spacing is the subcell edge (largest axis). An iso outside the value range gives an
// empty cloud. Throws Error for a non-finite iso, a field of another volume, NaN/Inf voxels, or an
// estimated peak memory (crossed cells * n^2 points, see dividing_cubes.cpp) beyond max_bytes.
PointCloud dividing_cubes(const Volume& volume, double iso, const GradientField& field,
                          const DividingCubesOptions& options = {}, DividingCubesStats* stats = nullptr);

}  // namespace isokit
