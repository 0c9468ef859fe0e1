#pragma once
// Marching cubes one z-slab at a time: the engine of streamed, block and distributed extraction.
//
// The contract that makes every split give the whole extraction's bytes:
// - a slab is a range of cell rows [begin, end) along z (cells between planes k and k + 1);
// - it owns the vertices of the grid rows k in [begin, end) (and of the top plane nz - 1 when end
//   is the last cell row): an edge belongs to the row of its lower corner, so each vertex has one
//   owner and the seams need no welding;
// - it reads only slab_planes(): h = filter radius planes below its first row and h + 1 (at least
//   2) above its last, so gradients are computed from the same voxels as in core, clamped only at
//   the whole volume's edges;
// - its triangle indices are relative to its first vertex (some point past its own vertices, into
//   the next slab's first row); adding the exclusive scan of the slabs' vertex counts gives the
//   whole mesh's indices. Vertices and triangles come in the whole extraction's order.
#include <cstddef>
#include <cstdint>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/surface/marching_cubes.hpp"

namespace isokit {

// Cell rows [begin, end) along z, or planes [begin, end).
struct ZRange {
    std::size_t begin = 0, end = 0;
    std::size_t size() const { return end - begin; }
    bool operator==(const ZRange&) const = default;
};

// The planes a slab of `cells` in a volume of nz planes reads, for a filter reaching `radius`
// voxels (GradientFilter::radius(): derivative and cross smoothing).
ZRange slab_planes(ZRange cells, std::size_t nz, int radius);

struct SlabCounts {
    std::uint64_t vertices = 0, triangles = 0;
};

// Count pass: the vertices and triangles slab `cells` contributes. `planes` holds planes
// first_plane .. of a volume of nz planes and must cover slab_planes() (the count needs only the
// cells' planes and one above, but one buffer serves both passes). Cheap: classification only.
SlabCounts marching_cubes_slab_count(const Volume& planes, std::size_t first_plane, std::size_t nz, double iso,
                                     ZRange cells, int threads = 0);

// Emit pass: the slab's vertices (positions and normals, in options.frame) and triangles, indices
// relative to its first vertex. `field` is a window field (GradientField's planes constructor) over
// planes covering slab_planes(); its volume carries the whole volume's geometry (origin, spacing,
// directions). options.region is not supported here (Error if set). Throws Error as marching_cubes.
TriangleMesh marching_cubes_slab(const GradientField& field, double iso, ZRange cells,
                                 const MarchingCubesOptions& options = {}, MarchingCubesStats* stats = nullptr);

}  // namespace isokit
