#pragma once
// The MPI driver of the slab engine (built with ISOKIT_MPI). Every rank of a communicator extracts
// its own cell rows of a volume file, reading only those planes and their ghost planes from the
// file (no voxels cross the network); the ranks sum their counts, scan their bases, and write one
// binary PLY with collective MPI-IO at the offsets the scan gives (formats that need the whole mesh
// gather it on rank 0 instead). The file equals the in-core run's byte for byte for any number of
// ranks, and appears only when every rank succeeded.
//
// Every function here is collective: all ranks of `comm` call it, in the same order.
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "isokit/error.hpp"
#include "isokit/export/export_options.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/stream/plane_source.hpp"
#include "isokit/stream/stream_extract.hpp"

namespace isokit {

// Thrown on the ranks that did not fail themselves when another rank failed (that rank throws
// its own Error): front ends report the failure once, from the rank that met it.
class PeerFailure : public Error {
public:
    PeerFailure() : Error("another rank failed") {}
};

// True on every rank when every rank passes ok = true.
bool all_ranks_ok(MPI_Comm comm, bool ok);

struct MpiOptions {
    // Bytes a rank buffers for each of the file's two sections (vertices, faces) before a
    // collective write; at most 1 GiB (MPI counts are int) and a sixteenth of the rank's budget
    // (at least 1 MiB), rounded down to whole records.
    std::size_t chunk_bytes = std::size_t(16) << 20;
};

struct MpiStats {
    StreamStats local;  // this rank's run: its counts, slabs, bytes read, seconds
    // The whole run: counts, slabs and bytes read summed over the ranks; estimate_bytes and
    // seconds the largest of any rank.
    StreamStats total;
    ZRange cells;                       // this rank's cell rows
    std::size_t peak_bytes = 0;         // the largest VmHWM of any rank
    std::size_t collective_writes = 0;  // MPI_File_write_at_all calls, the same on every rank
    int ranks = 0;
};

// The extraction `job` of `source` (a surface, or points) into the binary PLY `path` (options as
// write_ply takes them; ASCII, Draco and meshopt are refused). Rank r of n extracts cell rows
// block_ranges(nz, n)[r]. stream.max_bytes is each rank's budget (0: the node's memory shared
// by its ranks), including the two write buffers; stream.threads 0 shares the node's cores among
// its ranks. The output goes to a temporary file beside `path` that rank 0 renames into place
// once every rank has written its part; on any failure it is removed and an existing `path` is
// left untouched. Throws Error on the rank that failed, PeerFailure on the others.
MpiStats mpi_extract_ply(MPI_Comm comm, PlaneSource& source, const StreamJob& job, const std::string& path,
                         const ExportOptions& options, StreamOptions stream = {}, const MpiOptions& mpi = {});

// The extraction `job` as above, for outputs that need the whole mesh (glTF/GLB, Draco, meshopt,
// OBJ, ASCII PLY): each rank extracts its cell rows, and rank 0 receives the parts in rank order
// (indices shifted), so `mesh` on rank 0 is the in-core mesh (or point set: no indices); it is
// empty on the others. Rank 0 holds the whole mesh (not the volume). Throws as mpi_extract_ply.
MpiStats mpi_extract_gather(MPI_Comm comm, PlaneSource& source, const StreamJob& job, TriangleMesh& mesh,
                            StreamOptions stream = {});

}  // namespace isokit
