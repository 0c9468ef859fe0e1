#pragma once
// One rank's share of a binary PLY written by all ranks with collective MPI-IO.
//
// The protocol (every step collective, the same on every rank):
//   begin:  agree that every rank counted; sum the counts and scan the bases; rank 0 creates the
//           temporary file beside the target and broadcasts its name; all open it; write call 0
//           (rank 0: the header);
//   slabs:  each section (vertices, faces) is packed into a buffer of C bytes and written when
//           full, so a rank makes ceil(bytes / C) calls a section; every rank makes K calls in all,
//           K the largest count of any rank (the others pad with empty calls);
//   finish: the last partial buffers, the padding, sync, close; agree on success (and the peak
//           memory); rank 0 renames the temporary into place or removes it, and says which.
// A rank that fails anywhere calls abandon(), which makes the calls it still owes (empty ones) so
// that no rank waits forever, and reports the failure in the final agreement.
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "isokit/export/export_options.hpp"
#include "isokit/stream/stream_extract.hpp"

namespace isokit {

class MpiPlySink : public SlabSink {
public:
    // With `points`, a point cloud's PLY (no face element), as PlySink.
    MpiPlySink(MPI_Comm comm, std::string path, ExportOptions options, std::size_t chunk_bytes, bool points = false);
    ~MpiPlySink() override;
    void begin(std::uint64_t vertices, std::uint64_t triangles) override;
    void slab(const TriangleMesh& mesh, std::uint64_t base_vertex, std::uint64_t base_triangle) override;
    void finish() override;
    // After an exception on this rank: the collective calls still owed, then the failure agreed.
    void abandon() noexcept;

    std::uint64_t total_vertices() const { return total_[0]; }
    std::uint64_t total_triangles() const { return total_[1]; }
    std::size_t peak_bytes() const { return peak_; }
    std::size_t collective_writes() const { return calls_; }

private:
    struct Section {
        std::uint64_t at = 0;  // file offset of the next flush
        std::vector<unsigned char> buffer;
    };
    enum class Stage { fresh, writing, done };
    void open_temporary();
    void write(std::uint64_t at, const void* data, std::size_t bytes);
    void flush(Section& s);
    void append(Section& s, std::size_t record, std::size_t count, auto&& pack);
    // The end of the protocol: padding, close, the agreement on `ok`, rename or removal.
    void conclude(bool ok);

    MPI_Comm comm_;
    int rank_ = 0;
    std::string path_, temp_;
    ExportOptions options_;
    std::size_t chunk_;
    bool points_ = false;
    Stage stage_ = Stage::fresh;
    MPI_File file_ = MPI_FILE_NULL;
    std::uint64_t total_[2] = {0, 0}, base_[2] = {0, 0};
    Section vertices_, faces_;
    std::size_t calls_ = 0, planned_calls_ = 0;
    std::string error_;  // this rank's first write error
    std::size_t peak_ = 0;
};

}  // namespace isokit
