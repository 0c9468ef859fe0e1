// The driver only distributes cell rows and wires the engine to the collective writer: the
// engine's contract (stream_extract.hpp) makes the ranks' slabs the whole extraction's.
#include "isokit/mpi/mpi_extract.hpp"

#include <tbb/info.h>

#include <algorithm>

#include "isokit/stream/slab_plan.hpp"
#include "mpi_ply_sink.hpp"

namespace isokit {

MpiStats mpi_marching_cubes_ply(MPI_Comm comm, PlaneSource& source, const GradientFilter& filter, double iso,
                                const std::string& path, const ExportOptions& options, StreamOptions stream,
                                const MpiOptions& mpi) {
    MpiStats out;
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &out.ranks);
    // The ranks on this node share its memory and cores.
    MPI_Comm node;
    MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &node);
    int node_ranks = 1;
    MPI_Comm_size(node, &node_ranks);
    MPI_Comm_free(&node);

    const std::size_t budget =
        stream.max_bytes > 0 ? stream.max_bytes : physical_memory_bytes() / std::size_t(node_ranks);
    // The write buffers take at most an eighth of the budget; the engine gets the rest.
    const std::size_t chunk = std::min(mpi.chunk_bytes, std::max(budget / 16, std::size_t(1) << 20));
    MpiPlySink sink(comm, path, options, chunk);
    try {
        const std::size_t nz = source.geometry().dims[2], rows = nz > 0 ? nz - 1 : 0;
        if (std::size_t(out.ranks) > rows)
            throw Error(source.geometry().source + ": " + std::to_string(out.ranks) + " ranks, but the volume has " +
                        std::to_string(rows) + " cell rows along z; run at most " + std::to_string(rows) + " ranks");
        const std::vector<ZRange> cells = block_ranges(nz, std::size_t(out.ranks));
        out.cells = cells[std::size_t(rank)];
        stream.cells = out.cells;
        const std::size_t buffers = 2 * chunk;
        if (budget <= buffers)
            throw Error(source.geometry().source + ": --max-memory " + std::to_string(budget >> 20) +
                        "M leaves nothing beside the " + std::to_string(buffers >> 20) + "M of MPI write buffers");
        stream.max_bytes = budget - buffers;
        if (stream.threads == 0) stream.threads = std::max(1, tbb::info::default_concurrency() / node_ranks);
        out.local = stream_marching_cubes(source, filter, iso, sink, stream);
    } catch (...) {
        sink.abandon();
        throw;
    }
    out.total.vertices = sink.total_vertices();
    out.total.triangles = sink.total_triangles();
    const unsigned long long sums[2] = {out.local.slabs, out.local.bytes_read};
    unsigned long long summed[2] = {0, 0};
    MPI_Allreduce(sums, summed, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    out.total.slabs = std::size_t(summed[0]);
    out.total.bytes_read = std::size_t(summed[1]);
    const double most[3] = {double(out.local.estimate_bytes), out.local.count_seconds, out.local.emit_seconds};
    double largest[3] = {0, 0, 0};
    MPI_Allreduce(most, largest, 3, MPI_DOUBLE, MPI_MAX, comm);
    out.total.estimate_bytes = std::size_t(largest[0]);
    out.total.count_seconds = largest[1];
    out.total.emit_seconds = largest[2];
    out.peak_bytes = sink.peak_bytes();
    out.collective_writes = sink.collective_writes();
    return out;
}

}  // namespace isokit
