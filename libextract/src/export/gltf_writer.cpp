// glTF 2.0 writer. The document is built as JSON (nlohmann::json, the library tinygltf itself uses)
// rather than through tinygltf::Model: tinygltf 2.7's serializer drops buffer `extensions` (needed
// for EXT_meshopt_compression's fallback buffer) and writes .bin files itself, bypassing the atomic
// writes every isokit output goes through.
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "draco_encoder.hpp"
#include "gltf.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"
#include "meshopt_encoder.hpp"

namespace isokit {

namespace {

using json = nlohmann::json;

constexpr int GL_BYTE = 5120, GL_SHORT = 5122, GL_UNSIGNED_SHORT = 5123, GL_UNSIGNED_INT = 5125, GL_FLOAT = 5126;
constexpr int ARRAY_BUFFER = 34962, ELEMENT_ARRAY_BUFFER = 34963;

// Binary data of one glTF buffer; every piece starts 4-byte aligned as vertex attributes require.
struct Blob {
    std::vector<std::uint8_t> bytes;
    std::size_t add(const void* data, std::size_t size) {
        const std::size_t at = bytes.size();
        bytes.insert(bytes.end(), static_cast<const std::uint8_t*>(data), static_cast<const std::uint8_t*>(data) + size);
        while (bytes.size() % 4) bytes.push_back(0);
        return at;
    }
};

json vec3(const Vec3f& v) { return json::array({v[0], v[1], v[2]}); }

std::array<double, 16> multiply(const std::array<double, 16>& a, const std::array<double, 16>& b) {
    std::array<double, 16> c{};
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row)
            for (int k = 0; k < 4; ++k) c[col * 4 + row] += a[k * 4 + row] * b[col * 4 + k];
    return c;
}

json extras(const GeometryView& g, const ExportOptions& o) {
    json e = json::object();
    const auto& m = o.metadata;
    if (!m.volume.empty()) e["volume"] = m.volume;
    if (m.iso && std::isfinite(*m.iso)) e["iso"] = *m.iso;
    if (!m.filter.empty()) e["filter"] = m.filter;
    if (m.alpha && std::isfinite(*m.alpha)) e["alpha"] = *m.alpha;
    if (m.taps) e["taps"] = *m.taps;
    e["kind"] = g.points() ? "points" : "mesh";
    e["vertices"] = g.vertex_count();
    if (!g.points()) e["triangles"] = g.triangle_count();
    if (o.draco.enabled) {
        e["compression"] = "draco";
        e["draco_position_bits"] = o.draco.position_bits;
        e["draco_normal_bits"] = o.draco.normal_bits;
        e["draco_speed"] = o.draco.speed;
    } else if (o.meshopt.enabled) {
        e["compression"] = "meshopt";
        e["meshopt_position_bits"] = o.meshopt.position_bits;
        e["meshopt_normal_bits"] = o.meshopt.normal_bits;
    }
    return e;
}

// The spec requires unit NORMALs; isokit's are unit to float precision already, anything else is
// renormalised (not exact, but what every consumer would do) and a zero normal is refused.
std::vector<Vec3f> unit_normals(const std::string& path, const std::vector<Vec3f>& normals) {
    std::vector<Vec3f> out(normals);
    for (std::size_t i = 0; i < out.size(); ++i) {
        const Vec3 n = to_double(out[i]);
        const double l = length(n);
        if (!(l > 0)) throw Error(path + ": vertex " + std::to_string(i) + " has a zero normal; glTF requires unit normals");
        if (std::abs(l - 1) > 1e-5) out[i] = to_float((1 / l) * n);
    }
    return out;
}

void bounds(const std::vector<Vec3f>& p, json& accessor) {
    const Bounds b = bounds_of(p);
    accessor["min"] = vec3(to_float(b.lo));
    accessor["max"] = vec3(to_float(b.hi));
}

std::string percent_encode(const std::string& name) {
    std::string out;
    for (unsigned char c : name) {
        if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
            out += static_cast<char>(c);
        } else {
            char buf[4];
            std::snprintf(buf, sizeof buf, "%%%02X", c);
            out += buf;
        }
    }
    return out;
}

std::string base64(const std::vector<std::uint8_t>& data) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((data.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < data.size(); i += 3) {
        const std::uint32_t v = (std::uint32_t(data[i]) << 16) | (i + 1 < data.size() ? std::uint32_t(data[i + 1]) << 8 : 0) |
                                (i + 2 < data.size() ? data[i + 2] : 0);
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += i + 1 < data.size() ? table[(v >> 6) & 63] : '=';
        out += i + 2 < data.size() ? table[v & 63] : '=';
    }
    return out;
}

struct Document {
    json doc;
    Blob blob;
};

void add_indices_accessor(json& doc, int view, std::size_t count, bool u16) {
    doc["accessors"].push_back({{"bufferView", view},
                                {"componentType", u16 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT},
                                {"count", count},
                                {"type", "SCALAR"}});
}

// Plain float attributes and u16/u32 indices.
void build_plain(const std::string& path, const GeometryView& g, Document& d, json& primitive) {
    const auto normals = unit_normals(path, *g.normals);
    const std::size_t n = g.vertex_count();
    json& doc = d.doc;
    const std::size_t pos_at = d.blob.add(g.positions->data(), n * sizeof(Vec3f));
    const std::size_t nor_at = d.blob.add(normals.data(), n * sizeof(Vec3f));
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", pos_at}, {"byteLength", n * sizeof(Vec3f)}, {"target", ARRAY_BUFFER}});
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", nor_at}, {"byteLength", n * sizeof(Vec3f)}, {"target", ARRAY_BUFFER}});
    json pos = {{"bufferView", 0}, {"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC3"}};
    bounds(*g.positions, pos);
    doc["accessors"].push_back(pos);
    doc["accessors"].push_back({{"bufferView", 1}, {"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC3"}});
    primitive["attributes"] = {{"POSITION", 0}, {"NORMAL", 1}};
    if (g.points()) return;
    // 65535 (0xFFFF) is the primitive-restart value glTF forbids in u16 index data.
    const bool u16 = n <= 0xFFFF;
    const auto& idx = *g.indices;
    std::size_t at;
    if (u16) {
        std::vector<std::uint16_t> small(idx.begin(), idx.end());
        at = d.blob.add(small.data(), small.size() * 2);
    } else {
        at = d.blob.add(idx.data(), idx.size() * 4);
    }
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", idx.size() * (u16 ? 2 : 4)},
                                  {"target", ELEMENT_ARRAY_BUFFER}});
    add_indices_accessor(doc, 2, idx.size(), u16);
    primitive["indices"] = 2;
}

void build_draco(const std::string& path, const GeometryView& g, const DracoOptions& o, Document& d, json& primitive) {
    const DracoPayload dp = encode_draco(path, g, o);
    json& doc = d.doc;
    const std::size_t at = d.blob.add(dp.bytes.data(), dp.bytes.size());
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", dp.bytes.size()}});
    const std::size_t n = dp.decoded.positions.size();
    // The accessors describe the decoded data, which is what a loader sees.
    json pos = {{"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC3"}};
    bounds(dp.decoded.positions, pos);
    doc["accessors"].push_back(pos);
    doc["accessors"].push_back({{"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC3"}});
    const bool u16 = n <= 0xFFFF;
    doc["accessors"].push_back({{"componentType", u16 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT},
                                {"count", dp.decoded.indices.size()},
                                {"type", "SCALAR"}});
    primitive["attributes"] = {{"POSITION", 0}, {"NORMAL", 1}};
    primitive["indices"] = 2;
    primitive["extensions"]["KHR_draco_mesh_compression"] = {
        {"bufferView", 0}, {"attributes", {{"POSITION", dp.position_id}, {"NORMAL", dp.normal_id}}}};
    doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
}

// Returns the dequantisation the node must apply.
std::array<double, 16> build_meshopt(const std::string& path, const GeometryView& g, const MeshoptOptions& o,
                                     Document& d, json& primitive) {
    json& doc = d.doc;
    const std::size_t n = g.vertex_count();
    const QuantizedPositions q = quantize_positions(*g.positions, o.position_bits);
    std::size_t nstride = 0;
    const auto oct = encode_octahedral_normals(unit_normals(path, *g.normals), o.normal_bits, nstride);
    std::size_t fallback = 0;  // layout of the uncompressed data in the (data-less) fallback buffer
    auto view = [&](const std::vector<std::uint8_t>& packed, std::size_t count, std::size_t stride, const char* mode,
                    const char* filter, int target) {
        const std::size_t at = d.blob.add(packed.data(), packed.size());
        json ext = {{"buffer", 0}, {"byteOffset", at}, {"byteLength", packed.size()}, {"byteStride", stride},
                    {"count", count}, {"mode", mode}};
        if (filter) ext["filter"] = filter;
        json v = {{"buffer", 1}, {"byteOffset", fallback}, {"byteLength", count * stride}, {"target", target},
                  {"extensions", {{"EXT_meshopt_compression", ext}}}};
        if (target == ARRAY_BUFFER) v["byteStride"] = stride;
        fallback += (count * stride + 3) / 4 * 4;
        doc["bufferViews"].push_back(v);
        return static_cast<int>(doc["bufferViews"].size() - 1);
    };
    const int pv = view(meshopt_encode_attributes(q.xyzw.data(), n, 8), n, 8, "ATTRIBUTES", nullptr, ARRAY_BUFFER);
    const int nv = view(meshopt_encode_attributes(oct.data(), n, nstride), n, nstride, "ATTRIBUTES", "OCTAHEDRAL", ARRAY_BUFFER);
    doc["accessors"].push_back({{"bufferView", pv}, {"componentType", GL_UNSIGNED_SHORT}, {"count", n}, {"type", "VEC3"},
                                {"min", q.min}, {"max", q.max}});
    doc["accessors"].push_back({{"bufferView", nv}, {"componentType", nstride == 4 ? GL_BYTE : GL_SHORT},
                                {"normalized", true}, {"count", n}, {"type", "VEC3"}});
    primitive["attributes"] = {{"POSITION", 0}, {"NORMAL", 1}};
    if (!g.points()) {
        const bool u16 = n <= 0xFFFF;
        const auto& idx = *g.indices;
        const int iv = view(meshopt_encode_triangles(idx, n), idx.size(), u16 ? 2 : 4, "TRIANGLES", nullptr, ELEMENT_ARRAY_BUFFER);
        add_indices_accessor(doc, iv, idx.size(), u16);
        primitive["indices"] = 2;
    }
    doc["buffers"].push_back(json::object());  // buffer 0, filled in by the caller
    doc["buffers"].push_back({{"byteLength", fallback}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    // The fallback buffer holds no data, so a loader without the extension cannot show anything:
    // both extensions are required.
    doc["extensionsUsed"] = {"EXT_meshopt_compression", "KHR_mesh_quantization"};
    doc["extensionsRequired"] = {"EXT_meshopt_compression", "KHR_mesh_quantization"};
    std::array<double, 16> dq{q.scale, 0, 0, 0, 0, q.scale, 0, 0, 0, 0, q.scale, 0,
                              q.translation[0], q.translation[1], q.translation[2], 1};
    return dq;
}

bool is_device(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
}

std::string padded(std::string s, char pad) {
    while (s.size() % 4) s += pad;
    return s;
}

void put_u32(std::string& out, std::uint32_t v) {
    const unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                                static_cast<unsigned char>(v >> 16), static_cast<unsigned char>(v >> 24)};
    out.append(reinterpret_cast<const char*>(b), 4);
}

}  // namespace

void write_gltf(const std::string& path, const GeometryView& g, const ExportOptions& o, bool binary) {
    check_geometry(path, g);
    if (binary && !o.draco.enabled && !o.meshopt.enabled) {
        // Refuse before building a buffer of that size: the plain layout's size is known.
        const std::uint64_t n = g.vertex_count(), idx = g.points() ? 0 : g.indices->size();
        check_glb_size(path, 28 + 24 * n + (n <= 0xFFFF ? 2 : 4) * idx);
    }
    Document d;
    json& doc = d.doc;
    doc["asset"] = {{"version", "2.0"}, {"generator", o.generator.empty() ? "isokit" : o.generator}};
    doc["asset"]["extras"] = extras(g, o);
    json node = {{"name", g.points() ? "isokit points" : "isokit surface"}};
    std::array<double, 16> transform = o.placement;
    // glTF forbids zero-count accessors, so an empty result is a node without a mesh (and no
    // compression extensions, which would then be unused).
    const bool empty = g.vertex_count() == 0 || (!g.points() && g.triangle_count() == 0);
    if (!empty) {
        doc["accessors"] = json::array();
        doc["bufferViews"] = json::array();
        json primitive = {{"mode", g.points() ? 0 : 4}};
        if (o.draco.enabled) {
            build_draco(path, g, o.draco, d, primitive);
        } else if (o.meshopt.enabled) {
            transform = multiply(o.placement, build_meshopt(path, g, o.meshopt, d, primitive));
        } else {
            build_plain(path, g, d, primitive);
        }
        doc["meshes"] = json::array({{{"primitives", json::array({primitive})}}});
        node["mesh"] = 0;
        if (!doc.contains("buffers")) doc["buffers"] = json::array({json::object()});
        doc["buffers"][0]["byteLength"] = d.blob.bytes.size();
    }
    if (!is_identity(transform)) {
        // Uniform scale + translation (the meshopt dequantisation) reads best as TRS.
        const auto& t = transform;
        const bool trs = o.meshopt.enabled && !empty && is_identity(o.placement);
        if (trs) {
            node["translation"] = {t[12], t[13], t[14]};
            node["scale"] = {t[0], t[5], t[10]};
        } else {
            node["matrix"] = t;
        }
    }
    doc["nodes"] = json::array({node});
    doc["scenes"] = json::array({{{"nodes", {0}}}});
    doc["scene"] = 0;

    const bool has_bin = !d.blob.bytes.empty();
    if (binary) {
        std::string head;
        const std::string text = padded(doc.dump(), ' ');
        const std::uint64_t total = 12 + 8 + text.size() + (has_bin ? 8 + d.blob.bytes.size() : 0);
        check_glb_size(path, total);
        put_u32(head, 0x46546C67);  // "glTF"
        put_u32(head, 2);
        put_u32(head, static_cast<std::uint32_t>(total));
        put_u32(head, static_cast<std::uint32_t>(text.size()));
        put_u32(head, 0x4E4F534A);  // "JSON"
        AtomicFile file(path);
        file.write(head);
        file.write(text);
        if (has_bin) {
            std::string chunk;
            put_u32(chunk, static_cast<std::uint32_t>(d.blob.bytes.size()));
            put_u32(chunk, 0x004E4942);  // "BIN\0"
            file.write(chunk);
            file.write(d.blob.bytes.data(), d.blob.bytes.size());
        }
        file.commit();
        return;
    }
    if (!has_bin) {
        write_file_atomically(path, doc.dump(2) + "\n");
        return;
    }
    if (is_device(path)) {
        // No folder to put a .bin in beside a device: embed the buffer.
        doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(d.blob.bytes);
        write_file_atomically(path, doc.dump(2) + "\n");
        return;
    }
    const std::filesystem::path target(path);
    std::filesystem::path bin = target;
    bin.replace_extension(".bin");
    doc["buffers"][0]["uri"] = percent_encode(bin.filename().string());
    AtomicFile bin_file(bin.string());
    AtomicFile gltf_file(path);
    bin_file.write(d.blob.bytes.data(), d.blob.bytes.size());
    gltf_file.write(doc.dump(2) + "\n");
    // Meet every write error (disk full, size limit) before renaming either file.
    bin_file.sync();
    gltf_file.sync();
    bin_file.commit();
    gltf_file.commit();
}

}  // namespace isokit
