// PLY as Blender, MeshLab and OpenMesh read it: `float x y z nx ny nz` per vertex and
// `list uchar uint vertex_indices` per face (Turk's original property names).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "isokit/atomic_file.hpp"
#include "isokit/uninitialized_buffer.hpp"
#include "ply.hpp"

namespace isokit {

namespace {

// One line, so that a newline in a name cannot end the comment early and corrupt the header.
std::string comment_line(const std::string& key, const std::string& value) {
    std::string v = value;
    for (char& c : v)
        if (c == '\n' || c == '\r') c = ' ';
    return "comment " + key + " " + v + "\n";
}

std::string number(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

}  // namespace

std::string ply_header(std::size_t vertices, std::optional<std::size_t> triangles, const ExportOptions& o) {
    std::string h = "ply\n";
    h += o.ascii ? "format ascii 1.0\n" : "format binary_little_endian 1.0\n";
    if (!o.generator.empty()) h += comment_line("generator", o.generator);
    const auto& m = o.metadata;
    if (!m.volume.empty()) h += comment_line("volume", m.volume);
    if (m.iso) h += comment_line("iso", number(*m.iso));
    if (!m.filter.empty()) h += comment_line("filter", m.filter);
    if (m.alpha) h += comment_line("alpha", number(*m.alpha));
    if (m.taps) h += comment_line("taps", std::to_string(*m.taps));
    if (!m.unit.empty() || !m.space.empty())
        h += comment_line("frame", "world coordinates" + (m.unit.empty() ? std::string() : ", unit " + m.unit) +
                                       (m.space.empty() ? std::string() : ", space " + m.space));
    h += "element vertex " + std::to_string(vertices) + "\n";
    for (const char* p : {"x", "y", "z", "nx", "ny", "nz"}) h += std::string("property float ") + p + "\n";
    if (triangles) {
        h += "element face " + std::to_string(*triangles) + "\n";
        h += "property list uchar uint vertex_indices\n";
    }
    h += "end_header\n";
    return h;
}

namespace {

// Little-endian copy of n 4-byte values.
void put_words(unsigned char* out, const void* src, std::size_t n) {
    std::memcpy(out, src, 4 * n);
    if constexpr (std::endian::native == std::endian::big)
        for (std::size_t k = 0; k < 4 * n; k += 4) std::reverse(out + k, out + k + 4);
}

}  // namespace

void pack_ply_vertices(const Vec3f* positions, const Vec3f* normals, std::size_t count, unsigned char* out) {
    for (std::size_t i = 0; i < count; ++i, out += kPlyVertexRecord) {
        put_words(out, &positions[i], 3);
        put_words(out + 12, &normals[i], 3);
    }
}

void pack_ply_faces(const std::uint32_t* indices, std::size_t count, std::uint64_t base, unsigned char* out) {
    for (std::size_t t = 0; t < count; ++t, out += kPlyFaceRecord) {
        out[0] = 3;
        if (base == 0) {
            put_words(out + 1, indices + 3 * t, 3);
        } else {
            const std::uint32_t shifted[3] = {std::uint32_t(indices[3 * t] + base),
                                              std::uint32_t(indices[3 * t + 1] + base),
                                              std::uint32_t(indices[3 * t + 2] + base)};
            put_words(out + 1, shifted, 3);
        }
    }
}

namespace {

std::string header(const GeometryView& g, const ExportOptions& o) {
    return ply_header(g.vertex_count(), g.points() ? std::nullopt : std::optional<std::size_t>(g.triangle_count()), o);
}

void put_text(std::string& out, float f) {
    char buf[32];
    // Shortest representation that reads back to the same float: ASCII round trips are exact.
    const auto r = std::to_chars(buf, buf + sizeof buf, f);
    out.append(buf, r.ptr);
}

// The binary body: vertex records (x y z nx ny nz, 24 bytes) then face records (count byte 3 and
// three u32 indices, 13 bytes), little-endian. Records are interleaved, so the arrays cannot go to
// the file as they are; they are packed block by block into two reused buffers, each block filled
// on all cores while the previous one is being written: large writes, no per-record appends, and
// a few huge-page faults for the buffers. The bytes depend on the record layout only.
void write_binary_body(AtomicFile& file, const GeometryView& g) {
    constexpr std::size_t kVertex = kPlyVertexRecord, kFace = kPlyFaceRecord, kBlockBytes = std::size_t(1) << 20,
                          kTask = 1 << 12;
    const std::size_t nv = g.vertex_count(), nt = g.triangle_count();
    const std::size_t vblock = kBlockBytes / kVertex, fblock = kBlockBytes / kFace;
    const std::size_t vblocks = (nv + vblock - 1) / vblock, blocks = vblocks + (nt + fblock - 1) / fblock;
    if (blocks == 0) return;
    const std::shared_ptr<void> memory = uninitialized_buffer(2 * kBlockBytes);
    unsigned char* buffers[2] = {static_cast<unsigned char*>(memory.get()),
                                 static_cast<unsigned char*>(memory.get()) + kBlockBytes};
    const Vec3f* pos = g.positions->data();
    const Vec3f* nor = g.normals->data();
    const std::uint32_t* idx = g.points() ? nullptr : g.indices->data();
    // Fills block b into `out`; returns its bytes.
    auto fill = [&](std::size_t b, unsigned char* out) {
        const bool faces = b >= vblocks;
        const std::size_t first = faces ? (b - vblocks) * fblock : b * vblock;
        const std::size_t count = faces ? std::min(nt - first, fblock) : std::min(nv - first, vblock);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, kTask), [&](const auto& r) {
            const std::size_t i = first + r.begin(), n = r.size();
            if (faces) pack_ply_faces(idx + 3 * i, n, 0, out + r.begin() * kFace);
            else pack_ply_vertices(pos + i, nor + i, n, out + r.begin() * kVertex);
        });
        return count * (faces ? kFace : kVertex);
    };
    std::size_t ready = fill(0, buffers[0]);
    for (std::size_t b = 1; b < blocks; ++b) {
        std::size_t next = 0;
        tbb::parallel_invoke([&] { file.write(buffers[(b - 1) % 2], ready); }, [&] { next = fill(b, buffers[b % 2]); });
        ready = next;
    }
    file.write(buffers[(blocks - 1) % 2], ready);
}

}  // namespace

void write_ply(const std::string& path, const GeometryView& g, const ExportOptions& o) {
    check_geometry(path, g);
    AtomicFile file(path, o.durable);
    file.write(header(g, o));
    if (!o.ascii) {
        write_binary_body(file, g);
        file.commit();
        return;
    }
    // Chunks keep memory flat for any mesh size.
    constexpr std::size_t flush_at = 1 << 20;
    std::string chunk;
    chunk.reserve(flush_at + 256);
    const auto& p = *g.positions;
    const auto& n = *g.normals;
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (int a = 0; a < 3; ++a) put_text(chunk, p[i][a]), chunk += ' ';
        for (int a = 0; a < 3; ++a) put_text(chunk, n[i][a]), chunk += a < 2 ? ' ' : '\n';
        if (chunk.size() >= flush_at) file.write(chunk), chunk.clear();
    }
    if (!g.points()) {
        const auto& idx = *g.indices;
        for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
            chunk += '3';
            for (int k = 0; k < 3; ++k) chunk += ' ', chunk += std::to_string(idx[t + k]);
            chunk += '\n';
            if (chunk.size() >= flush_at) file.write(chunk), chunk.clear();
        }
    }
    file.write(chunk);
    file.commit();
}

}  // namespace isokit
