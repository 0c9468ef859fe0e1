#pragma once
// How a streamed extraction splits the volume, and the memory it takes.
//
// A slab of S cell rows holds S + 2h + 1 planes (h = filter radius: h below, h + 1 above), so
//   peak ≈ (S + 2h + 1) · plane_bytes              the planes
//        + 48 · ny · (S + 3)                       per-row bookkeeping (EdgeRow)
//        + 48 · V + 24 · T                         the slab's output, held twice while trimmed
//        + workers · 2 · (S + 1) · nx · 28         gradient columns: two a worker, a 4-byte slot and a
//                                                  24-byte gradient per grid point of the slab's rows
//        + base                                    code, libraries, thread stacks (kStreamBaseBytes)
// with V, T the slab's vertices and triangles. A slab of dividing-cubes points (P points, C crossed
// cells) takes the planes and rows, 48 · P for its points (held twice while its tasks' results are
// joined), min(workers · 3 · ceil(nx/4) · ceil(ny/4), 8 · C) · 1600 for the gradient bricks, and base. The count pass sizes slabs for the planes and rows
// alone (half the budget); slabs whose output then does not fit are split before the emit pass.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "isokit/surface/marching_cubes_slab.hpp"
#include "isokit/volume.hpp"

namespace isokit {

inline constexpr std::size_t kStreamBaseBytes = std::size_t(32) << 20;

struct SlabShape {
    Dims dims{0, 0, 0};
    std::size_t voxel_bytes = 1;
    int radius = 1;   // GradientFilter::radius()
    int workers = 1;  // threads that extract at once
    std::size_t plane_bytes() const { return dims[0] * dims[1] * voxel_bytes; }
};

// The formula above for a slab of `cells` cell rows with v vertices and t triangles.
std::size_t slab_bytes(const SlabShape& shape, std::size_t cells, std::uint64_t v, std::uint64_t t);

// The formula above for a slab of `cells` cell layers of dividing cubes with `points` points, its
// tasks caching at most `task_bricks_most` gradient bricks each and `task_bricks_sum` together.
std::size_t point_slab_bytes(const SlabShape& shape, std::size_t cells, std::uint64_t points,
                             std::uint64_t task_bricks_most, std::uint64_t task_bricks_sum);

// The smallest budget that streams at all: one cell row, no surface.
std::size_t minimum_stream_bytes(const SlabShape& shape);

// Cell rows per slab so that planes and rows take at most half of budget - base (at least 1).
// Throws Error naming the minimum when budget < minimum_stream_bytes(shape).
std::size_t slab_cells_for(const SlabShape& shape, std::size_t budget);

// `cells` cut into consecutive slabs of `per_slab` cell rows (the last may be shorter).
std::vector<ZRange> split_cells(ZRange cells, std::size_t per_slab);

// Block i of n: cell rows [i (nz-1) / n, (i+1) (nz-1) / n). Throws Error when n is 0 or exceeds
// the nz - 1 cell rows (a block would be empty).
std::vector<ZRange> block_ranges(std::size_t nz, std::size_t blocks);

// The process's peak resident memory so far (Linux VmHWM), bytes; 0 where unknown.
std::size_t peak_resident_bytes();

}  // namespace isokit
