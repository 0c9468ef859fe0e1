#pragma once
// Marching cubes (or dividing cubes) over a volume read plane by plane: a count pass over slabs
// (values only, no gradients), an exclusive scan of the counts, then an emit pass whose slabs go,
// in order, to a sink that knows every slab's place in the output. The output equals the in-core
// extraction of the whole volume byte for byte, for any budget, slab size and thread count. Distributed drivers use the same pieces: give
// each worker its cell rows (StreamOptions::cells), sum the counts and scan the bases across them.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "isokit/export/export_options.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/mesh.hpp"
#include "isokit/stream/plane_source.hpp"
#include "isokit/stream/slab_plan.hpp"
#include "isokit/surface/marching_cubes_slab.hpp"
#include "isokit/world_frame.hpp"

namespace isokit {

// Receives the slabs of the emit pass in order.
class SlabSink {
public:
    virtual ~SlabSink() = default;
    // Before the first slab: the totals of the run (its cell rows).
    virtual void begin(std::uint64_t vertices, std::uint64_t triangles) = 0;
    // A slab's vertices and triangles; its indices are relative to its first vertex, base_vertex in
    // the run (add it for the run's indices), base_triangle its first triangle in the run.
    virtual void slab(const TriangleMesh& mesh, std::uint64_t base_vertex, std::uint64_t base_triangle) = 0;
    // After the last slab (not called when a slab fails).
    virtual void finish() = 0;
};

struct StreamOptions {
    std::size_t max_bytes = 0;  // memory budget, bytes (0: physical memory)
    int threads = 0;            // 0: all cores
    Frame frame = Frame::world;
    ZRange cells{0, SIZE_MAX};  // cell rows to extract (a block); default all
};

struct StreamStats {
    std::uint64_t vertices = 0, triangles = 0;
    std::size_t slabs = 0;           // of the emit pass
    std::size_t estimate_bytes = 0;  // the largest slab's slab_bytes()
    std::size_t bytes_read = 0;      // voxel bytes read, both passes
    double count_seconds = 0, emit_seconds = 0;
};

// What a streamed run extracts: the iso-surface at `iso` (marching cubes, normals from `filter`),
// or with `points` the oriented points of dividing cubes (dividing_cubes_slab.hpp), `subdivisions`
// per cell edge (dividing_cubes_subdivisions of the whole volume's geometry) and `project` as
// DividingCubesOptions.
struct StreamJob {
    GradientFilter filter;
    double iso = 0;
    bool points = false;
    int subdivisions = 1;
    bool project = false;
};

// Streams the extraction of `source` into `sink`. The output equals the in-core run's
// (marching_cubes or dividing_cubes) byte for byte, for any budget, slab size and thread count;
// for points the sink's meshes have no indices and StreamStats::vertices counts the points. Throws
// Error for a budget below one slab (naming the minimum), an output beyond 32-bit indices, a bad
// iso, and whatever the source or the sink throw.
StreamStats stream_extract(PlaneSource& source, const StreamJob& job, SlabSink& sink,
                           const StreamOptions& options = {});

// Collects the slabs into one mesh (for outputs that need it whole: glTF, Draco, meshopt).
class MeshSink : public SlabSink {
public:
    void begin(std::uint64_t vertices, std::uint64_t triangles) override;
    void slab(const TriangleMesh& mesh, std::uint64_t base_vertex, std::uint64_t base_triangle) override;
    void finish() override {}
    TriangleMesh mesh;
};

// Binary PLY written in place: the header (write_ply's, same bytes) once the counts are known, then
// each slab's vertices and faces at their offsets. Atomic like every writer. ASCII PLY has no fixed
// offsets: Error. With `points`, a point cloud's PLY (write_points': no face element).
class PlySink : public SlabSink {
public:
    PlySink(std::string path, ExportOptions options, bool points = false);
    ~PlySink() override;
    void begin(std::uint64_t vertices, std::uint64_t triangles) override;
    void slab(const TriangleMesh& mesh, std::uint64_t base_vertex, std::uint64_t base_triangle) override;
    void finish() override;

private:
    struct File;
    std::string path_;
    ExportOptions options_;
    bool points_ = false;
    std::unique_ptr<File> file_;
    std::uint64_t vertex_at_ = 0, face_at_ = 0;
};

}  // namespace isokit
