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
#include "isokit/surface/dividing_cubes_slab.hpp"

namespace isokit {

namespace {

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

// What the engine streams: marching cubes or dividing cubes, each a count and an emit per slab.
struct SurfaceKernel {
    static constexpr const char* kName = "marching cubes";
    static constexpr const char* kItems = "vertices";
    double iso;
    const GradientFilter& filter;
    using Counts = SlabCounts;
    Counts count(const Volume& planes, std::size_t first, std::size_t nz, ZRange cells, int threads) const {
        return marching_cubes_slab_count(planes, first, nz, iso, cells, threads);
    }
    std::size_t bytes(const SlabShape& shape, std::size_t cells, const Counts& c) const {
        return slab_bytes(shape, cells, c.vertices, c.triangles);
    }
    static std::uint64_t vertices(const Counts& c) { return c.vertices; }
    static std::uint64_t triangles(const Counts& c) { return c.triangles; }
    static std::string holds(const Counts& c) {
        return std::to_string(c.vertices) + " vertices and " + std::to_string(c.triangles) + " triangles";
    }
    TriangleMesh emit(const GradientField& field, ZRange cells, int threads, Frame frame) const {
        MarchingCubesOptions mc;
        mc.threads = threads;
        mc.frame = frame;
        return marching_cubes_slab(field, iso, cells, mc);
    }
};

struct PointKernel {
    static constexpr const char* kName = "dividing cubes";
    static constexpr const char* kItems = "points";
    double iso;
    const GradientFilter& filter;
    int subdivisions;
    bool project;
    using Counts = PointSlabCounts;
    Counts count(const Volume& planes, std::size_t first, std::size_t nz, ZRange cells, int threads) const {
        return dividing_cubes_slab_count(planes, first, nz, iso, cells, subdivisions, threads);
    }
    std::size_t bytes(const SlabShape& shape, std::size_t cells, const Counts& c) const {
        return point_slab_bytes(shape, cells, c.points, c.task_bricks_most, c.task_bricks_sum);
    }
    static std::uint64_t vertices(const Counts& c) { return c.points; }
    static std::uint64_t triangles(const Counts&) { return 0; }
    static std::string holds(const Counts& c) {
        return std::to_string(c.points) + " points of " + std::to_string(c.crossed_cells) + " crossed cells";
    }
    TriangleMesh emit(const GradientField& field, ZRange cells, int threads, Frame frame) const {
        DividingCubesOptions dc;
        dc.project = project;
        dc.threads = threads;
        dc.frame = frame;
        PointCloud cloud = dividing_cubes_slab(field, iso, cells, subdivisions, dc);
        return TriangleMesh{std::move(cloud.positions), std::move(cloud.normals), {}};
    }
};

template <class Kernel>
StreamStats stream_slabs(PlaneSource& source, const Kernel& kernel, SlabSink& sink, const StreamOptions& options) {
    using Counts = typename Kernel::Counts;
    struct CountedSlab {
        ZRange cells;
        Counts counts;
    };
    if (!std::isfinite(kernel.iso))
        throw Error(std::string(Kernel::kName) + ": iso value " + std::to_string(kernel.iso) + " is not finite");
    if (options.threads < 0)
        throw Error(std::string(Kernel::kName) + ": option 'threads' must be >= 0 (0: all cores), got " +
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
    shape.radius = kernel.filter.radius();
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
            return CountedSlab{r, kernel.count(planes, sweep.first(), nz, r, options.threads)};
        };
        std::vector<CountedSlab> todo;
        for (ZRange r : split_cells(cells, per_slab)) todo.push_back(count(r));
        std::reverse(todo.begin(), todo.end());
        while (!todo.empty()) {
            const CountedSlab s = todo.back();
            todo.pop_back();
            const std::size_t need = kernel.bytes(shape, s.cells.size(), s.counts);
            if (need <= budget) {
                slabs.push_back(s);
                continue;
            }
            if (s.cells.size() == 1)
                throw Error(g.source + ": --max-memory " + std::to_string(budget >> 20) + "M: cell row " +
                            std::to_string(s.cells.begin) + " alone holds " + Kernel::holds(s.counts) +
                            " and needs " + std::to_string((need >> 20) + 1) + "M");
            const std::size_t mid = s.cells.begin + s.cells.size() / 2;
            const CountedSlab hi = count({mid, s.cells.end});
            const CountedSlab lo = count({s.cells.begin, mid});
            todo.push_back(hi);
            todo.push_back(lo);
        }
    }
    for (const CountedSlab& s : slabs) {
        st.vertices += Kernel::vertices(s.counts);
        st.triangles += Kernel::triangles(s.counts);
        st.estimate_bytes = std::max(st.estimate_bytes, kernel.bytes(shape, s.cells.size(), s.counts));
    }
    if (st.vertices > std::numeric_limits<std::uint32_t>::max())
        throw Error(std::string(Kernel::kName) + ": the output has " + std::to_string(st.vertices) +
                    " " + Kernel::kItems + ", more than 32-bit indices can address");
    st.count_seconds = timer.seconds();

    // Emit pass, every slab at the place the scan gave it.
    timer.reset();
    sink.begin(st.vertices, st.triangles);
    std::uint64_t base_v = 0, base_t = 0;
    for (const CountedSlab& s : slabs) {
        const Volume& planes = sweep.planes_for(s.cells);
        const GradientField field(planes, kernel.filter, sweep.first(), nz);
        const TriangleMesh mesh = kernel.emit(field, s.cells, options.threads, options.frame);
        if (mesh.vertex_count() != Kernel::vertices(s.counts) || mesh.triangle_count() != Kernel::triangles(s.counts))
            throw Error(g.source + ": cell rows " + rows_text(s.cells) +
                        " gave other counts in the second pass than in the first: did the file change?");
        sink.slab(mesh, base_v, base_t);
        base_v += Kernel::vertices(s.counts);
        base_t += Kernel::triangles(s.counts);
    }
    sink.finish();
    st.slabs = slabs.size();
    st.emit_seconds = timer.seconds();
    st.bytes_read = source.bytes_read();
    return st;
}

}  // namespace

StreamStats stream_extract(PlaneSource& source, const StreamJob& job, SlabSink& sink, const StreamOptions& options) {
    if (!job.points) return stream_slabs(source, SurfaceKernel{job.iso, job.filter}, sink, options);
    return stream_slabs(source, PointKernel{job.iso, job.filter, job.subdivisions, job.project}, sink, options);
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
