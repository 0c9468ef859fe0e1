#include "isokit/stream/slab_plan.hpp"

#include <algorithm>
#include <fstream>
#include <string>

#include "isokit/error.hpp"
#include "isokit/gradient/gradient_field.hpp"

namespace isokit {

namespace {

constexpr std::size_t kRowBytes = 48;   // sizeof(EdgeRow), rounded up
constexpr std::size_t kSlotBytes = 28;  // a column slot (uint32) and its gradient (3 doubles)

std::size_t mib(std::size_t bytes) { return (bytes + (std::size_t(1) << 20) - 1) >> 20; }

std::size_t planes_and_rows(const SlabShape& s, std::size_t cells) {
    const std::size_t h = std::size_t(std::max(s.radius, 1));
    return (cells + 2 * h + 1) * s.plane_bytes() + kRowBytes * s.dims[1] * (cells + 3);
}

}  // namespace

std::size_t slab_bytes(const SlabShape& s, std::size_t cells, std::uint64_t v, std::uint64_t t) {
    // The normals pass keeps, per worker, the gradients of two columns (j and j + 1) of the slab's
    // rows: a slot (4 bytes) per grid point of each row's run between its first and last crossed
    // edge, and a gradient (24 bytes) per slot used, so at most (S + 1) nx slots a column.
    const std::size_t cache = std::size_t(std::max(s.workers, 1)) * 2 * (cells + 1) * s.dims[0] * kSlotBytes;
    return planes_and_rows(s, cells) + std::size_t(48 * v + 24 * t) + cache + kStreamBaseBytes;
}

std::size_t point_slab_bytes(const SlabShape& s, std::size_t cells, std::uint64_t points, std::uint64_t task_bricks_most,
                             std::uint64_t task_bricks_sum) {
    // Workers run disjoint tasks, each caching at most its peak of gradient bricks (counted exactly
    // by the count pass, which replays the cache).
    const std::uint64_t bricks = std::min<std::uint64_t>(std::uint64_t(std::max(s.workers, 1)) * task_bricks_most,
                                                         task_bricks_sum);
    return planes_and_rows(s, cells) + std::size_t(48 * points) + std::size_t(bricks) * GradientCache::kBrickBytes +
           kStreamBaseBytes;
}

std::size_t minimum_stream_bytes(const SlabShape& s) { return 2 * planes_and_rows(s, 1) + kStreamBaseBytes; }

std::size_t slab_cells_for(const SlabShape& s, std::size_t budget) {
    const std::size_t minimum = minimum_stream_bytes(s);
    if (budget < minimum)
        throw Error("--max-memory " + std::to_string(mib(budget)) + "M is too small to stream this volume: one slab (" +
                    std::to_string(2 * std::max(s.radius, 1) + 2) + " planes of " + std::to_string(s.dims[0]) + " x " +
                    std::to_string(s.dims[1]) + " voxels for this filter) needs at least " +
                    std::to_string(mib(minimum)) + "M");
    const std::size_t half = (budget - kStreamBaseBytes) / 2;
    std::size_t lo = 1, hi = std::max<std::size_t>(1, s.dims[2]);
    while (lo < hi) {  // the largest slab whose planes and rows fit in half the budget
        const std::size_t mid = (lo + hi + 1) / 2;
        if (planes_and_rows(s, mid) <= half) lo = mid;
        else hi = mid - 1;
    }
    return lo;
}

std::vector<ZRange> split_cells(ZRange cells, std::size_t per_slab) {
    std::vector<ZRange> out;
    per_slab = std::max<std::size_t>(per_slab, 1);
    for (std::size_t b = cells.begin; b < cells.end; b += per_slab)
        out.push_back({b, std::min(cells.end, b + per_slab)});
    return out;
}

std::vector<ZRange> block_ranges(std::size_t nz, std::size_t blocks) {
    const std::size_t cells = nz > 0 ? nz - 1 : 0;
    if (blocks == 0 || blocks > cells)
        throw Error("--blocks " + std::to_string(blocks) + ": the volume has " + std::to_string(cells) +
                    " cell rows along z; give 1 to " + std::to_string(cells) + " blocks");
    std::vector<ZRange> out;
    for (std::size_t i = 0; i < blocks; ++i) out.push_back({i * cells / blocks, (i + 1) * cells / blocks});
    return out;
}

std::size_t peak_resident_bytes() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::size_t(std::stoull(line.substr(6))) * 1024;  // kB
    return 0;
}

}  // namespace isokit
