// The streamed PLY: every record has a fixed size (24 bytes a vertex, 13 a face), so a slab's
// place in the file follows from the scan of the counts before it.
#include <algorithm>
#include <optional>
#include <string>

#include "../export/ply.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"
#include "isokit/stream/stream_extract.hpp"

namespace isokit {

namespace {

constexpr std::size_t kVertexRecord = kPlyVertexRecord, kFaceRecord = kPlyFaceRecord;
constexpr std::size_t kChunk = std::size_t(1) << 20;

}  // namespace

struct PlySink::File {
    File(std::string path, bool durable) : file(std::move(path), durable) {}
    AtomicFile file;
    std::vector<unsigned char> buffer;
};

PlySink::PlySink(std::string path, ExportOptions options, bool points)
    : path_(std::move(path)), options_(std::move(options)), points_(points) {
    if (options_.ascii)
        throw Error(path_ +
                    ": ASCII PLY cannot be written slab by slab (its records have no fixed size); "
                    "write binary PLY, or extract in core");
    if (options_.draco.enabled || options_.meshopt.enabled)
        throw Error(path_ + ": Draco and meshopt need the whole mesh; PLY takes neither");
}

PlySink::~PlySink() = default;

void PlySink::begin(std::uint64_t vertices, std::uint64_t triangles) {
    file_ = std::make_unique<File>(path_, options_.durable);
    if (points_ && triangles > 0) throw Error(path_ + ": a point cloud's PLY has no faces");
    const std::string header = ply_header(std::size_t(vertices),
                                          points_ ? std::nullopt : std::optional<std::size_t>(triangles), options_);
    file_->file.write(header);
    vertex_at_ = header.size();
    face_at_ = vertex_at_ + vertices * kVertexRecord;
    file_->buffer.reserve(kChunk);
}

void PlySink::slab(const TriangleMesh& mesh, std::uint64_t base_vertex, std::uint64_t base_triangle) {
    if (!file_) throw Error(path_ + ": slab before the header");
    auto& buf = file_->buffer;
    std::uint64_t at = vertex_at_ + base_vertex * kVertexRecord;
    auto flush = [&] {
        file_->file.write_at(at, buf.data(), buf.size());
        at += buf.size();
        buf.clear();
    };
    // Encoded a chunk at a time: the buffer stays at kChunk whatever the slab's size.
    const std::size_t nv = mesh.positions.size();
    for (std::size_t first = 0; first < nv; first += kChunk / kVertexRecord) {
        const std::size_t n = std::min(nv - first, kChunk / kVertexRecord);
        buf.resize(n * kVertexRecord);
        pack_ply_vertices(mesh.positions.data() + first, mesh.normals.data() + first, n, buf.data());
        flush();
    }
    at = face_at_ + base_triangle * kFaceRecord;
    const std::size_t nt = mesh.indices.size() / 3;
    for (std::size_t first = 0; first < nt; first += kChunk / kFaceRecord) {
        const std::size_t n = std::min(nt - first, kChunk / kFaceRecord);
        buf.resize(n * kFaceRecord);
        pack_ply_faces(mesh.indices.data() + 3 * first, n, base_vertex, buf.data());
        flush();
    }
}

void PlySink::finish() {
    if (!file_) throw Error(path_ + ": finished before the header");
    file_->file.commit();
}

}  // namespace isokit
