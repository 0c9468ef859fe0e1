// PLY as Blender, MeshLab and OpenMesh read it: `float x y z nx ny nz` per vertex and
// `list uchar uint vertex_indices` per face (Turk's original property names).
#include <bit>
#include <charconv>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "isokit/atomic_file.hpp"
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

std::string header(const GeometryView& g, const ExportOptions& o) {
    return ply_header(g.vertex_count(), g.points() ? std::nullopt : std::optional<std::size_t>(g.triangle_count()), o);
}

// Little-endian bytes of a 32-bit value whatever the host order.
void put32(std::string& out, std::uint32_t v) {
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
    char b[4];
    std::memcpy(b, &v, 4);
    out.append(b, 4);
}
void put_float(std::string& out, float f) { put32(out, std::bit_cast<std::uint32_t>(f)); }

void put_text(std::string& out, float f) {
    char buf[32];
    // Shortest representation that reads back to the same float: ASCII round trips are exact.
    const auto r = std::to_chars(buf, buf + sizeof buf, f);
    out.append(buf, r.ptr);
}

}  // namespace

void write_ply(const std::string& path, const GeometryView& g, const ExportOptions& o) {
    check_geometry(path, g);
    AtomicFile file(path);
    file.write(header(g, o));
    // Chunks keep memory flat for any mesh size.
    constexpr std::size_t flush_at = 1 << 20;
    std::string chunk;
    chunk.reserve(flush_at + 256);
    const auto& p = *g.positions;
    const auto& n = *g.normals;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (o.ascii) {
            for (int a = 0; a < 3; ++a) put_text(chunk, p[i][a]), chunk += ' ';
            for (int a = 0; a < 3; ++a) put_text(chunk, n[i][a]), chunk += a < 2 ? ' ' : '\n';
        } else {
            for (int a = 0; a < 3; ++a) put_float(chunk, p[i][a]);
            for (int a = 0; a < 3; ++a) put_float(chunk, n[i][a]);
        }
        if (chunk.size() >= flush_at) file.write(chunk), chunk.clear();
    }
    if (!g.points()) {
        const auto& idx = *g.indices;
        for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
            if (o.ascii) {
                chunk += '3';
                for (int k = 0; k < 3; ++k) chunk += ' ', chunk += std::to_string(idx[t + k]);
                chunk += '\n';
            } else {
                chunk += static_cast<char>(3);
                for (int k = 0; k < 3; ++k) put32(chunk, idx[t + k]);
            }
            if (chunk.size() >= flush_at) file.write(chunk), chunk.clear();
        }
    }
    file.write(chunk);
    file.commit();
}

}  // namespace isokit
