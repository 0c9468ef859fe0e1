// The driver only distributes cell rows and wires the engine to a writer: the engine's contract
// (stream_extract.hpp) makes the ranks' slabs the whole extraction's.
#include "isokit/mpi/mpi_extract.hpp"

#include <tbb/info.h>

#include <algorithm>
#include <exception>
#include <limits>
#include <vector>

#include "isokit/stream/slab_plan.hpp"
#include "mpi_ply_sink.hpp"

namespace isokit {

namespace {

constexpr std::size_t kMaxMessage = std::size_t(1) << 30;  // MPI counts are int

struct Rank {
    int rank = 0, ranks = 1;
    int node_ranks = 1;      // ranks on this rank's node, which share its memory and cores
    std::size_t budget = 0;  // bytes for this rank
};

Rank rank_of(MPI_Comm comm, const StreamOptions& stream) {
    Rank r;
    MPI_Comm_rank(comm, &r.rank);
    MPI_Comm_size(comm, &r.ranks);
    MPI_Comm node;
    MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, r.rank, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &r.node_ranks);
    MPI_Comm_free(&node);
    r.budget = stream.max_bytes > 0 ? stream.max_bytes : physical_memory_bytes() / std::size_t(r.node_ranks);
    return r;
}

// This rank's cell rows and threads; Error (the same on every rank) for more ranks than rows.
void assign_cells(const Rank& r, const PlaneSource& source, StreamOptions& stream, MpiStats& out) {
    const std::size_t nz = source.geometry().dims[2], rows = nz > 0 ? nz - 1 : 0;
    if (std::size_t(r.ranks) > rows)
        throw Error(source.geometry().source + ": " + std::to_string(r.ranks) + " ranks, but the volume has " +
                    std::to_string(rows) + " cell rows along z; run at most " + std::to_string(rows) + " ranks");
    out.ranks = r.ranks;
    out.cells = block_ranges(nz, std::size_t(r.ranks))[std::size_t(r.rank)];
    stream.cells = out.cells;
    if (stream.threads == 0) stream.threads = std::max(1, tbb::info::default_concurrency() / r.node_ranks);
}

// out.total from every rank's out.local: counts, slabs and reads summed, the rest the largest.
void sum_ranks(MPI_Comm comm, MpiStats& out) {
    const unsigned long long sums[4] = {out.local.vertices, out.local.triangles, out.local.slabs, out.local.bytes_read};
    unsigned long long summed[4] = {0, 0, 0, 0};
    MPI_Allreduce(sums, summed, 4, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    out.total.vertices = summed[0];
    out.total.triangles = summed[1];
    out.total.slabs = std::size_t(summed[2]);
    out.total.bytes_read = std::size_t(summed[3]);
    const double most[3] = {double(out.local.estimate_bytes), out.local.count_seconds, out.local.emit_seconds};
    double largest[3] = {0, 0, 0};
    MPI_Allreduce(most, largest, 3, MPI_DOUBLE, MPI_MAX, comm);
    out.total.estimate_bytes = std::size_t(largest[0]);
    out.total.count_seconds = largest[1];
    out.total.emit_seconds = largest[2];
}

// Sends or receives `bytes` in messages of at most 1 GiB.
void send_bytes(const void* data, std::size_t bytes, int to, MPI_Comm comm) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t done = 0; done < bytes; done += kMaxMessage)
        MPI_Send(p + done, int(std::min(kMaxMessage, bytes - done)), MPI_BYTE, to, 0, comm);
}
void receive_bytes(void* data, std::size_t bytes, int from, MPI_Comm comm) {
    auto* p = static_cast<unsigned char*>(data);
    for (std::size_t done = 0; done < bytes; done += kMaxMessage)
        MPI_Recv(p + done, int(std::min(kMaxMessage, bytes - done)), MPI_BYTE, from, 0, comm, MPI_STATUS_IGNORE);
}

}  // namespace

MpiStats mpi_extract_ply(MPI_Comm comm, PlaneSource& source, const StreamJob& job, const std::string& path,
                         const ExportOptions& options, StreamOptions stream, const MpiOptions& mpi) {
    MpiStats out;
    const Rank r = rank_of(comm, stream);
    // The write buffers take at most an eighth of the budget; the engine gets the rest.
    const std::size_t chunk = std::min(mpi.chunk_bytes, std::max(r.budget / 16, std::size_t(1) << 20));
    MpiPlySink sink(comm, path, options, chunk, job.points);
    try {
        assign_cells(r, source, stream, out);
        if (r.budget <= 2 * chunk)
            throw Error(source.geometry().source + ": --max-memory " + std::to_string(r.budget >> 20) +
                        "M leaves nothing beside the " + std::to_string((2 * chunk) >> 20) + "M of MPI write buffers");
        stream.max_bytes = r.budget - 2 * chunk;
        out.local = stream_extract(source, job, sink, stream);
    } catch (...) {
        sink.abandon();
        throw;
    }
    sum_ranks(comm, out);
    out.peak_bytes = sink.peak_bytes();
    out.collective_writes = sink.collective_writes();
    return out;
}

MpiStats mpi_extract_gather(MPI_Comm comm, PlaneSource& source, const StreamJob& job, TriangleMesh& mesh,
                            StreamOptions stream) {
    MpiStats out;
    const Rank r = rank_of(comm, stream);
    stream.max_bytes = r.budget;
    MeshSink sink;
    std::exception_ptr failed;
    try {
        assign_cells(r, source, stream, out);
        out.local = stream_extract(source, job, sink, stream);
    } catch (...) {
        failed = std::current_exception();
    }
    if (!all_ranks_ok(comm, !failed)) {
        if (failed) std::rethrow_exception(failed);
        throw PeerFailure();
    }
    sum_ranks(comm, out);
    if (out.total.vertices > std::numeric_limits<std::uint32_t>::max()) {
        if (r.rank != 0) throw PeerFailure();
        throw Error(std::string(job.points ? "dividing cubes: the output has " : "marching cubes: the surface has ") +
                    std::to_string(out.total.vertices) + (job.points ? " points" : " vertices") +
                    ", more than 32-bit indices can address");
    }
    // Each rank's indices shifted by the vertices of the ranks before it, then its part sent to
    // rank 0, which appends the parts in rank order.
    std::uint64_t base = 0;
    MPI_Exscan(&out.local.vertices, &base, 1, MPI_UINT64_T, MPI_SUM, comm);
    TriangleMesh& part = sink.mesh;
    if (r.rank == 0) {
        std::vector<unsigned long long> counts(2 * std::size_t(r.ranks));
        const unsigned long long mine[2] = {part.positions.size(), part.indices.size()};
        MPI_Gather(mine, 2, MPI_UNSIGNED_LONG_LONG, counts.data(), 2, MPI_UNSIGNED_LONG_LONG, 0, comm);
        mesh = std::move(part);
        mesh.positions.resize(out.total.vertices);
        mesh.normals.resize(out.total.vertices);
        mesh.indices.resize(3 * out.total.triangles);
        std::size_t v = std::size_t(counts[0]), i = std::size_t(counts[1]);
        for (int from = 1; from < r.ranks; ++from) {
            const std::size_t nv = std::size_t(counts[2 * from]), ni = std::size_t(counts[2 * from + 1]);
            receive_bytes(mesh.positions.data() + v, nv * sizeof(Vec3f), from, comm);
            receive_bytes(mesh.normals.data() + v, nv * sizeof(Vec3f), from, comm);
            receive_bytes(mesh.indices.data() + i, ni * sizeof(std::uint32_t), from, comm);
            v += nv;
            i += ni;
        }
    } else {
        const unsigned long long mine[2] = {part.positions.size(), part.indices.size()};
        MPI_Gather(mine, 2, MPI_UNSIGNED_LONG_LONG, nullptr, 2, MPI_UNSIGNED_LONG_LONG, 0, comm);
        for (std::uint32_t& index : part.indices) index = std::uint32_t(index + base);
        send_bytes(part.positions.data(), part.positions.size() * sizeof(Vec3f), 0, comm);
        send_bytes(part.normals.data(), part.normals.size() * sizeof(Vec3f), 0, comm);
        send_bytes(part.indices.data(), part.indices.size() * sizeof(std::uint32_t), 0, comm);
        mesh = TriangleMesh{};
    }
    const unsigned long long peak = peak_resident_bytes();
    unsigned long long largest = 0;
    MPI_Allreduce(&peak, &largest, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
    out.peak_bytes = std::size_t(largest);
    return out;
}

}  // namespace isokit
