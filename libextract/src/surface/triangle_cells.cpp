#include "isokit/surface/triangle_cells.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>

#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include "isokit/error.hpp"

namespace isokit {

namespace {

// Cell coordinate along one axis of a centroid whose coordinates sum to `sum`: floor of its index,
// clamped to the cells (a volume of n voxels along an axis has n - 1 cells; a flat axis of 1 voxel
// has none: 0).
std::size_t cell_coordinate(double sum, double origin, double spacing, std::size_t n) {
    const double index = (sum / 3 - origin) / spacing;
    const double last = n >= 2 ? static_cast<double>(n - 2) : 0.0;
    return static_cast<std::size_t>(std::clamp(std::floor(index), 0.0, last));
}

// triangle_cell for many triangles of one volume: a multiplication instead of the two divisions per
// axis, and triangle_cell's formula itself where the product lies so near a cell boundary that the
// two could round to different sides; so the cell is always triangle_cell's.
class CellFinder {
public:
    explicit CellFinder(const Volume& v) : volume_(v) {
        for (int a = 0; a < 3; ++a) {
            inverse_[a] = 1.0 / v.spacing[a];
            const std::size_t n = v.dims[a];
            last_[a] = n >= 2 ? n - 2 : 0;
            // The product and the quotient differ by a few units in the last place of the terms
            // (index, mean * inverse, origin * inverse; inside the cells |mean| <= |origin| +
            // index * spacing): far less than this.
            tolerance_[a] = 1e-12 * (1.0 + 2.0 * double(last_[a] + 1) + 2.0 * std::abs(v.origin[a] * inverse_[a]));
        }
    }

    Dims operator()(const TriangleMesh& mesh, std::size_t t) const {
        Dims cell{0, 0, 0};
        const std::uint32_t* v = &mesh.indices[3 * t];
        for (int a = 0; a < 3; ++a) {
            const double sum = double(mesh.positions[v[0]][a]) + mesh.positions[v[1]][a] + mesh.positions[v[2]][a];
            const double index = (sum * (1.0 / 3) - volume_.origin[a]) * inverse_[a];
            // Inside the cells, truncation is the floor.
            if (index >= 0 && index < double(last_[a] + 1)) {
                const std::size_t f = static_cast<std::size_t>(index);
                const double frac = index - double(f);
                if (frac > tolerance_[a] && frac < 1.0 - tolerance_[a]) {
                    cell[a] = f;
                    continue;
                }
            }
            cell[a] = cell_coordinate(sum, volume_.origin[a], volume_.spacing[a], volume_.dims[a]);
        }
        return cell;
    }

private:
    const Volume& volume_;
    std::array<double, 3> inverse_{}, tolerance_{};
    std::array<std::size_t, 3> last_{};
};

}  // namespace

Dims triangle_cell(const Volume& volume, const TriangleMesh& mesh, std::size_t t) {
    Dims cell{0, 0, 0};
    for (int a = 0; a < 3; ++a) {
        double sum = 0;
        for (int c = 0; c < 3; ++c) sum += mesh.positions[mesh.indices[3 * t + c]][a];
        cell[a] = cell_coordinate(sum, volume.origin[a], volume.spacing[a], volume.dims[a]);
    }
    return cell;
}

TriangleMesh keep_masked_cells(const TriangleMesh& mesh, const Volume& volume, const Volume& mask) {
    if (mask.dims != volume.dims) {
        std::ostringstream m;
        m << "mask: dimensions " << mask.dims[0] << " x " << mask.dims[1] << " x " << mask.dims[2]
          << " differ from the volume's " << volume.dims[0] << " x " << volume.dims[1] << " x " << volume.dims[2];
        throw Error(m.str());
    }
    constexpr std::uint32_t unused = ~std::uint32_t(0);
    std::vector<std::uint32_t> remap(mesh.vertex_count(), unused);
    std::vector<std::uint32_t> kept;
    kept.reserve(mesh.indices.size());
    const CellFinder cell_of(volume);
    visit(mask, [&](auto view) {
        for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
            const Dims c = cell_of(mesh, t);
            const auto upper = [&](int a) { return std::min(c[a] + 1, volume.dims[a] - 1); };
            if (view.raw(upper(0), upper(1), upper(2)) == 0) continue;
            for (int k = 0; k < 3; ++k) kept.push_back(mesh.indices[3 * t + k]);
        }
    });
    for (std::uint32_t v : kept) remap[v] = 0;
    TriangleMesh out;
    for (std::size_t v = 0; v < remap.size(); ++v) {
        if (remap[v] == unused) continue;
        remap[v] = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(mesh.positions[v]);
        if (v < mesh.normals.size()) out.normals.push_back(mesh.normals[v]);
    }
    out.indices.reserve(kept.size());
    for (std::uint32_t v : kept) out.indices.push_back(remap[v]);
    return out;
}

namespace {

// Triangles [begin, end) of one step of the spread pipeline, and their spreads.
struct SpreadChunk {
    std::size_t begin = 0, end = 0;
    std::vector<float> spread;
};

// The spreads of the chunk's triangles. The voxels of their cells were last read by the extraction
// long before, so each block of triangles first finds its cells and asks for their voxel lines,
// then reads them (the misses overlap instead of following one another). Marching cubes writes
// the triangles of a cell one after another: the spread of the last cell is reused.
template <class T>
void chunk_spreads(const VolumeView<T>& view, const std::array<std::size_t, 8>& corner, const CellFinder& cell_of,
                   const TriangleMesh& mesh, SpreadChunk& c) {
    c.spread.resize(c.end - c.begin);
    constexpr std::size_t kBlock = 64;
    std::array<std::size_t, kBlock> at{};
    std::size_t last = SIZE_MAX;
    float s = 0;
    for (std::size_t b = c.begin; b < c.end; b += kBlock) {
        const std::size_t n = std::min(kBlock, c.end - b);
        for (std::size_t q = 0; q < n; ++q) {
            const Dims cell = cell_of(mesh, b + q);
            at[q] = cell[0] + view.sy * cell[1] + view.sz * cell[2];
            for (std::size_t k : corner) __builtin_prefetch(view.data + at[q] + k);
        }
        for (std::size_t q = 0; q < n; ++q) {
            if (at[q] != last) {
                const T* p = view.data + at[q];
                // scale * v + offset is monotone in v (rounding keeps order), so the extremes of the
                // stored values give those of the values, with NaN kept as before.
                T lo = p[0], hi = lo;
                for (int k = 1; k < 8; ++k) {
                    lo = std::min(lo, p[corner[k]]);
                    hi = std::max(hi, p[corner[k]]);
                }
                const double low = view.scale * double(lo) + view.offset, high = view.scale * double(hi) + view.offset;
                s = static_cast<float>(view.scale < 0 ? low - high : high - low);
                last = at[q];
            }
            c.spread[b + q - c.begin] = s;
        }
    }
}

}  // namespace

std::vector<float> cell_value_spread(const TriangleMesh& mesh, const Volume& volume, int threads) {
    // The spreads of a chunk of triangles are found in parallel (loads only); the chunks' maxima go
    // into the vertices one chunk at a time, with plain stores. A maximum does not depend on the
    // order it is taken in, so the result is the same for any thread count or chunk order. (One
    // atomic compare-exchange per vertex and triangle, as before, stalled the loads around it.)
    if (threads < 0)
        throw Error("value spread: option 'threads' must be >= 0 (0: all cores), got " + std::to_string(threads));
    std::vector<float> spread(mesh.vertex_count(), 0.0f);
    const std::size_t triangles = mesh.triangle_count();
    if (triangles == 0) return spread;
    constexpr std::size_t kChunk = 4096;
    const CellFinder cell_of(volume);
    const int cores = std::max(1, tbb::info::default_concurrency());
    const int workers = std::min(threads > 0 ? threads : cores, cores);
    const std::size_t tokens = 4 * std::size_t(workers);
    tbb::task_arena arena(workers);
    arena.execute([&] {
        visit(volume, [&](auto view) {
            // A cell's 8 corners as offsets from its lower corner; a flat axis (1 voxel) has no upper one.
            const std::size_t step[3] = {view.dims[0] > 1 ? 1u : 0u, view.dims[1] > 1 ? view.sy : 0u,
                                         view.dims[2] > 1 ? view.sz : 0u};
            std::array<std::size_t, 8> corner{};
            for (int k = 0; k < 8; ++k)
                corner[k] = (k & 1) * step[0] + ((k >> 1) & 1) * step[1] + ((k >> 2) & 1) * step[2];
            std::size_t next = 0;
            tbb::parallel_pipeline(
                tokens,
                tbb::make_filter<void, SpreadChunk*>(tbb::filter_mode::serial_in_order,
                                                     [&](tbb::flow_control& fc) -> SpreadChunk* {
                                                         if (next == triangles) {
                                                             fc.stop();
                                                             return nullptr;
                                                         }
                                                         auto* c = new SpreadChunk;
                                                         c->begin = next;
                                                         c->end = next = std::min(triangles, next + kChunk);
                                                         return c;
                                                     }) &
                    tbb::make_filter<SpreadChunk*, SpreadChunk*>(tbb::filter_mode::parallel,
                                                                 [&](SpreadChunk* c) {
                                                                     chunk_spreads(view, corner, cell_of, mesh, *c);
                                                                     return c;
                                                                 }) &
                    tbb::make_filter<SpreadChunk*, void>(tbb::filter_mode::serial_out_of_order, [&](SpreadChunk* c) {
                        const std::unique_ptr<SpreadChunk> owned(c);
                        for (std::size_t t = c->begin; t != c->end; ++t) {
                            const float s = c->spread[t - c->begin];
                            for (int q = 0; q < 3; ++q) {
                                float& slot = spread[mesh.indices[3 * t + q]];
                                if (s > slot) slot = s;
                            }
                        }
                    }));
        });
    });
    return spread;
}

}  // namespace isokit
