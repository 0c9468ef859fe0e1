#include "isokit/stream/stream_extract.hpp"

#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "isokit/error.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/timer.hpp"

namespace isokit {

namespace {

struct CountedSlab {
    ZRange cells;
    SlabCounts counts;
};

// Reads the planes of each slab in turn, keeping the overlap of consecutive slabs in memory.
class Sweep {
public:
    Sweep(PlaneSource& source, int radius) : source_(source), radius_(radius) {}
    // The planes slab `cells` needs, and the first of them.
    const Volume& planes_for(ZRange cells) {
        const ZRange need = slab_planes(cells, source_.geometry().dims[2], radius_);
        if (need != held_range_) {
            const bool reuse = held_range_.size() > 0 && need.begin >= held_range_.begin;
            Volume previous = std::move(held_);
            if (!reuse) previous = Volume{};  // one buffer at a time
            held_ = source_.read(need, std::move(previous), reuse ? held_range_ : ZRange{});
            held_range_ = need;
        }
        return held_;
    }
    std::size_t first() const { return held_range_.begin; }

private:
    PlaneSource& source_;
    int radius_;
    Volume held_;
    ZRange held_range_;
};

std::string rows_text(ZRange r) { return std::to_string(r.begin) + ".." + std::to_string(r.end - 1); }

}  // namespace

StreamStats stream_marching_cubes(PlaneSource& source, const GradientFilter& filter, double iso, SlabSink& sink,
                                  const StreamOptions& options) {
    if (!std::isfinite(iso)) throw Error("marching cubes: iso value " + std::to_string(iso) + " is not finite");
    if (options.threads < 0)
        throw Error("marching cubes: option 'threads' must be >= 0 (0: all cores), got " +
                    std::to_string(options.threads));
    const Volume& g = source.geometry();
    const std::size_t nz = g.dims[2];
    StreamStats st;
    const ZRange all{0, nz > 0 ? nz - 1 : 0};
    const ZRange cells{std::min(options.cells.begin, all.end), std::min(options.cells.end, all.end)};
    if (g.dims[0] < 2 || g.dims[1] < 2 || cells.begin >= cells.end) {
        sink.begin(0, 0);
        sink.finish();
        return st;
    }
    SlabShape shape;
    shape.dims = g.dims;
    shape.voxel_bytes = type_size(g.type());
    shape.radius = filter.radius();
    const int cores = std::max(1, tbb::info::default_concurrency());
    shape.workers = std::min(options.threads > 0 ? options.threads : cores, cores);
    const std::size_t budget = options.max_bytes > 0 ? options.max_bytes : physical_memory_bytes();
    std::size_t per_slab = 0;
    try {
        per_slab = slab_cells_for(shape, budget);
    } catch (const Error& e) {
        throw Error(g.source + ": " + e.what());  // the message names the volume, as every read error does
    }

    // Count pass; a slab whose output would not fit is halved (and its halves counted) until it does.
    Timer timer;
    std::vector<CountedSlab> slabs;
    // One sweep for both passes: when the volume is one slab, the emit pass finds its planes held.
    Sweep sweep(source, shape.radius);
    {
        auto count = [&](ZRange r) {
            const Volume& planes = sweep.planes_for(r);
            // In core the whole volume is checked before extracting; here each slab as it comes.
            check_finite(planes, g.source + " (its k counted from plane " + std::to_string(sweep.first()) + ")");
            return CountedSlab{r, marching_cubes_slab_count(planes, sweep.first(), nz, iso, r, options.threads)};
        };
        std::vector<CountedSlab> todo;
        for (ZRange r : split_cells(cells, per_slab)) todo.push_back(count(r));
        std::reverse(todo.begin(), todo.end());
        while (!todo.empty()) {
            const CountedSlab s = todo.back();
            todo.pop_back();
            const std::size_t need = slab_bytes(shape, s.cells.size(), s.counts.vertices, s.counts.triangles);
            if (need <= budget) {
                slabs.push_back(s);
                continue;
            }
            if (s.cells.size() == 1)
                throw Error(g.source + ": --max-memory " + std::to_string(budget >> 20) + "M: cell row " +
                            std::to_string(s.cells.begin) + " alone holds " + std::to_string(s.counts.vertices) +
                            " vertices and " + std::to_string(s.counts.triangles) + " triangles and needs " +
                            std::to_string((need >> 20) + 1) + "M");
            const std::size_t mid = s.cells.begin + s.cells.size() / 2;
            const CountedSlab hi = count({mid, s.cells.end});
            const CountedSlab lo = count({s.cells.begin, mid});
            todo.push_back(hi);
            todo.push_back(lo);
        }
    }
    for (const CountedSlab& s : slabs) {
        st.vertices += s.counts.vertices;
        st.triangles += s.counts.triangles;
        st.estimate_bytes =
            std::max(st.estimate_bytes, slab_bytes(shape, s.cells.size(), s.counts.vertices, s.counts.triangles));
    }
    if (st.vertices > std::numeric_limits<std::uint32_t>::max())
        throw Error("marching cubes: the surface has " + std::to_string(st.vertices) +
                    " vertices, more than 32-bit indices can address");
    st.count_seconds = timer.seconds();

    // Emit pass, every slab at the place the scan gave it.
    timer.reset();
    sink.begin(st.vertices, st.triangles);
    MarchingCubesOptions mc;
    mc.threads = options.threads;
    mc.frame = options.frame;
    std::uint64_t base_v = 0, base_t = 0;
    for (const CountedSlab& s : slabs) {
        const Volume& planes = sweep.planes_for(s.cells);
        const GradientField field(planes, filter, sweep.first(), nz);
        const TriangleMesh mesh = marching_cubes_slab(field, iso, s.cells, mc);
        if (mesh.vertex_count() != s.counts.vertices || mesh.triangle_count() != s.counts.triangles)
            throw Error(g.source + ": cell rows " + rows_text(s.cells) +
                        " gave other counts in the second pass than in the first: did the file change?");
        sink.slab(mesh, base_v, base_t);
        base_v += s.counts.vertices;
        base_t += s.counts.triangles;
    }
    sink.finish();
    st.slabs = slabs.size();
    st.emit_seconds = timer.seconds();
    st.bytes_read = source.bytes_read();
    return st;
}

void MeshSink::begin(std::uint64_t vertices, std::uint64_t triangles) {
    mesh = TriangleMesh{};
    mesh.positions.reserve(vertices);
    mesh.normals.reserve(vertices);
    mesh.indices.reserve(3 * triangles);
}

void MeshSink::slab(const TriangleMesh& m, std::uint64_t base_vertex, std::uint64_t) {
    mesh.positions.insert(mesh.positions.end(), m.positions.begin(), m.positions.end());
    mesh.normals.insert(mesh.normals.end(), m.normals.begin(), m.normals.end());
    for (std::uint32_t i : m.indices) mesh.indices.push_back(std::uint32_t(i + base_vertex));
}

}  // namespace isokit
