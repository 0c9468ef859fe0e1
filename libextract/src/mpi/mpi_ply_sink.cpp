#include "mpi_ply_sink.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>

#include "../export/ply.hpp"
#include "isokit/error.hpp"
#include "isokit/mpi/mpi_extract.hpp"
#include "isokit/stream/slab_plan.hpp"

namespace isokit {

namespace {

constexpr std::size_t kRecordLcm = kPlyVertexRecord * kPlyFaceRecord;  // a chunk holds whole records of both
constexpr std::size_t kMaxChunk = std::size_t(1) << 30;

std::string mpi_error_text(int code) {
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(code, text, &length);
    return std::string(text, std::size_t(length));
}

std::size_t calls_for(std::uint64_t bytes, std::size_t chunk) { return std::size_t((bytes + chunk - 1) / chunk); }

// Rank 0's temporary beside the target (as AtomicFile names it), or an Error naming the target.
std::string create_temporary(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        throw Error(path + ": exists and is not a regular file; --mpi writes a regular file at offsets");
    const auto parent = std::filesystem::path(path).parent_path();
    const std::string folder = parent.empty() ? std::string(".") : parent.string();
    std::string temp = folder + "/." + std::filesystem::path(path).filename().string() + ".tmp-XXXXXX";
    const int fd = ::mkstemp(temp.data());
    if (fd < 0) throw Error(path + ": cannot write in folder '" + folder + "': " + std::strerror(errno));
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    ::close(fd);
    return temp;
}

}  // namespace

bool all_ranks_ok(MPI_Comm comm, bool ok) {
    int mine = ok ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, comm);
    return all == 1;
}

MpiPlySink::MpiPlySink(MPI_Comm comm, std::string path, ExportOptions options, std::size_t chunk_bytes, bool points)
    : comm_(comm), path_(std::move(path)), options_(std::move(options)), points_(points) {
    MPI_Comm_rank(comm_, &rank_);
    chunk_ = std::max(kRecordLcm, std::min(chunk_bytes, kMaxChunk) / kRecordLcm * kRecordLcm);
    if (options_.ascii) throw Error(path_ + ": ASCII PLY has no fixed record offsets; --mpi writes binary PLY");
    if (options_.draco.enabled || options_.meshopt.enabled)
        throw Error(path_ + ": Draco and meshopt need the whole mesh; --mpi writes plain binary PLY");
    // A file-size limit must surface as a write error naming the file, not kill the rank.
    std::signal(SIGXFSZ, SIG_IGN);
}

MpiPlySink::~MpiPlySink() = default;

void MpiPlySink::open_temporary() {
    std::string error;
    if (rank_ == 0) {
        try {
            temp_ = create_temporary(path_);
        } catch (const Error& e) {
            error = e.what();
        }
    }
    unsigned long long length = temp_.size();
    MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, 0, comm_);
    if (length == 0) {
        stage_ = Stage::done;
        if (rank_ == 0) throw Error(error);
        throw PeerFailure();
    }
    temp_.resize(length);
    MPI_Bcast(temp_.data(), int(length), MPI_CHAR, 0, comm_);
    const int rc = MPI_File_open(comm_, temp_.c_str(), MPI_MODE_WRONLY, MPI_INFO_NULL, &file_);
    if (!all_ranks_ok(comm_, rc == MPI_SUCCESS)) {
        stage_ = Stage::done;
        if (rank_ == 0) ::unlink(temp_.c_str());
        if (rc != MPI_SUCCESS) throw Error(path_ + ": cannot open " + temp_ + " with MPI-IO: " + mpi_error_text(rc));
        throw PeerFailure();
    }
}

void MpiPlySink::begin(std::uint64_t vertices, std::uint64_t triangles) {
    if (!all_ranks_ok(comm_, true)) {  // a rank that failed counting says so in abandon()
        stage_ = Stage::done;
        throw PeerFailure();
    }
    const std::uint64_t local[2] = {vertices, triangles};
    MPI_Allreduce(local, total_, 2, MPI_UINT64_T, MPI_SUM, comm_);
    MPI_Exscan(local, base_, 2, MPI_UINT64_T, MPI_SUM, comm_);
    if (rank_ == 0) base_[0] = base_[1] = 0;  // Exscan leaves rank 0's result undefined
    if (total_[0] > std::numeric_limits<std::uint32_t>::max()) {
        stage_ = Stage::done;
        if (rank_ != 0) throw PeerFailure();
        throw Error("marching cubes: the surface has " + std::to_string(total_[0]) +
                    " vertices, more than 32-bit indices can address");
    }
    open_temporary();

    const std::string header = ply_header(
        std::size_t(total_[0]), points_ ? std::nullopt : std::optional<std::size_t>(total_[1]), options_);
    vertices_.at = header.size() + base_[0] * kPlyVertexRecord;
    faces_.at = header.size() + total_[0] * kPlyVertexRecord + base_[1] * kPlyFaceRecord;
    const unsigned long long mine =
        1 + calls_for(vertices * kPlyVertexRecord, chunk_) + calls_for(triangles * kPlyFaceRecord, chunk_);
    unsigned long long most = 0;
    MPI_Allreduce(&mine, &most, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm_);
    planned_calls_ = std::size_t(most);
    stage_ = Stage::writing;
    if (rank_ == 0) write(0, header.data(), header.size());
    else write(0, nullptr, 0);
    vertices_.buffer.reserve(std::min<std::uint64_t>(chunk_, vertices * kPlyVertexRecord));
    faces_.buffer.reserve(std::min<std::uint64_t>(chunk_, triangles * kPlyFaceRecord));
}

void MpiPlySink::write(std::uint64_t at, const void* data, std::size_t bytes) {
    MPI_Status status;
    const int rc = MPI_File_write_at_all(file_, MPI_Offset(at), data, int(bytes), MPI_BYTE, &status);
    ++calls_;
    if (!error_.empty()) return;
    if (rc != MPI_SUCCESS) {
        error_ = path_ + ": write failed: " + mpi_error_text(rc);
        return;
    }
    int written = 0;
    MPI_Get_count(&status, MPI_BYTE, &written);
    if (std::size_t(written) != bytes)
        error_ = path_ + ": write failed: " + std::to_string(written) + " of " + std::to_string(bytes) +
                 " bytes written (disk full or a file-size limit?)";
}

void MpiPlySink::flush(Section& s) {
    write(s.at, s.buffer.data(), s.buffer.size());
    s.at += s.buffer.size();
    s.buffer.clear();
}

// Packs `count` records of `record` bytes into the section, pack(first, n, out) writing records
// first .. first + n - 1, and writes each chunk as it fills (chunks hold whole records).
void MpiPlySink::append(Section& s, std::size_t record, std::size_t count, auto&& pack) {
    for (std::size_t first = 0; first < count;) {
        const std::size_t n = std::min(count - first, (chunk_ - s.buffer.size()) / record);
        const std::size_t used = s.buffer.size();
        s.buffer.resize(used + n * record);
        pack(first, n, s.buffer.data() + used);
        first += n;
        if (s.buffer.size() == chunk_) flush(s);
    }
}

void MpiPlySink::slab(const TriangleMesh& mesh, std::uint64_t base_vertex, std::uint64_t) {
    if (stage_ != Stage::writing) throw Error(path_ + ": slab before the header");
    append(vertices_, kPlyVertexRecord, mesh.positions.size(),
           [&](std::size_t first, std::size_t n, unsigned char* out) {
               pack_ply_vertices(mesh.positions.data() + first, mesh.normals.data() + first, n, out);
           });
    const std::uint64_t base = base_[0] + base_vertex;
    append(faces_, kPlyFaceRecord, mesh.indices.size() / 3, [&](std::size_t first, std::size_t n, unsigned char* out) {
        pack_ply_faces(mesh.indices.data() + 3 * first, n, base, out);
    });
}

void MpiPlySink::finish() {
    if (stage_ != Stage::writing) throw Error(path_ + ": finished before the header");
    if (!vertices_.buffer.empty()) flush(vertices_);
    if (!faces_.buffer.empty()) flush(faces_);
    const std::string error = error_;
    conclude(error.empty());
    if (!error.empty()) throw Error(error);
}

void MpiPlySink::abandon() noexcept {
    if (stage_ == Stage::fresh) {
        stage_ = Stage::done;
        all_ranks_ok(comm_, false);  // the agreement begin() waits in
    } else if (stage_ == Stage::writing) {
        try {
            conclude(false);
        } catch (...) {  // the failure being handled is the one to report
        }
    }
}

void MpiPlySink::conclude(bool ok) {
    stage_ = Stage::done;
    while (calls_ < planned_calls_) write(0, nullptr, 0);
    const int synced = MPI_File_sync(file_);
    if (ok && synced != MPI_SUCCESS) {
        error_ = path_ + ": sync failed: " + mpi_error_text(synced);
        ok = false;
    }
    MPI_File_close(&file_);
    // One reduction carries both: any failure (max of the flags) and the largest peak memory.
    const unsigned long long mine[2] = {ok ? 0ull : 1ull, peak_resident_bytes()};
    unsigned long long all[2] = {0, 0};
    MPI_Allreduce(mine, all, 2, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm_);
    peak_ = std::size_t(all[1]);
    int renamed = 0;
    std::string rename_error;
    if (rank_ == 0) {
        if (all[0] == 0 && std::rename(temp_.c_str(), path_.c_str()) == 0) renamed = 1;
        else {
            if (all[0] == 0) rename_error = path_ + ": cannot rename into place: " + std::strerror(errno);
            ::unlink(temp_.c_str());
        }
    }
    // After the rename or removal: no rank leaves (and no mpirun ends the job) before it is done.
    MPI_Bcast(&renamed, 1, MPI_INT, 0, comm_);
    if (all[0] == 0 && !renamed) {
        if (rank_ == 0) throw Error(rename_error);
        throw PeerFailure();
    }
    if (all[0] != 0 && ok) throw PeerFailure();
}

}  // namespace isokit
