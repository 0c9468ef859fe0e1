#pragma once
// Dividing cubes one z-slab at a time: the engine of streamed, block and distributed point sets.
//
// The contract (as marching_cubes_slab.hpp's, simpler: points have no seams to share):
// - a slab is a range of cell layers [begin, end) along z; it owns the points of its cells;
// - it reads only slab_planes() (the planes of its cells and the filter's reach around them), so
//   normals come from the same voxels as in core, clamped only at the whole volume's edges;
// - points come in the whole extraction's order (cell layer, row, cell, subcell), so the slabs of
//   any split, concatenated in order, are dividing_cubes' cloud byte for byte, given the same
//   subdivisions (dividing_cubes_subdivisions of the whole volume's geometry).
#include <cstddef>
#include <cstdint>

#include "isokit/surface/dividing_cubes.hpp"
#include "isokit/surface/marching_cubes_slab.hpp"

namespace isokit {

struct PointSlabCounts {
    std::uint64_t points = 0;
    std::uint64_t crossed_cells = 0;  // cells the surface crosses
    // The gradient bricks (GradientCache) the emit pass holds at once: the most any one of the
    // slab's tasks of 8 cell layers holds, and the sum of those peaks over its tasks. Workers run
    // disjoint tasks, so W workers hold at most min(W * most, sum) bricks.
    std::uint64_t task_bricks_most = 0, task_bricks_sum = 0;
};

// Count pass: the points slab `cells` contributes with `subdivisions` per cell edge. `planes`
// holds planes first_plane .. of a volume of nz planes covering the cells' planes. Values only, no
// gradients. Throws Error for a non-finite iso, subdivisions < 1, or planes that do not cover it.
PointSlabCounts dividing_cubes_slab_count(const Volume& planes, std::size_t first_plane, std::size_t nz, double iso,
                                          ZRange cells, int subdivisions, int threads = 0);

// Emit pass: the slab's points (options.frame; options.spacing, image_size and max_bytes are not
// used: `subdivisions` says the density). `field` is a window field (GradientField's planes
// constructor) over planes covering slab_planes(), with the whole volume's geometry.
PointCloud dividing_cubes_slab(const GradientField& field, double iso, ZRange cells, int subdivisions,
                               const DividingCubesOptions& options = {});

}  // namespace isokit
