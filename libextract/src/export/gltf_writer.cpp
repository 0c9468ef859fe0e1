// glTF 2.0 writer: one document builder for scenes of meshes (write_scene, and write_mesh as its
// one-mesh case) and for point clouds. The document is built as JSON (nlohmann::json, the library
// tinygltf itself uses) rather than through tinygltf::Model: tinygltf 2.7's serializer drops buffer
// `extensions` (needed for EXT_meshopt_compression's fallback buffer) and writes .bin files itself,
// bypassing the atomic writes every isokit output goes through.
//
// Layout: scene 0 holds one root node (Scene::root as its matrix unless it is the identity) whose
// children are one node per mesh (with the meshopt dequantisation as TRS). Buffer 0 holds every
// mesh's data and, in GLB, the normal-map PNGs; meshopt adds one data-less fallback buffer.
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "draco_encoder.hpp"
#include "gltf.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"
#include "isokit/export/scene.hpp"
#include "meshopt_encoder.hpp"

namespace isokit {

namespace {

using json = nlohmann::json;

constexpr int GL_BYTE = 5120, GL_SHORT = 5122, GL_UNSIGNED_SHORT = 5123, GL_UNSIGNED_INT = 5125, GL_FLOAT = 5126;
constexpr int ARRAY_BUFFER = 34962, ELEMENT_ARRAY_BUFFER = 34963;
constexpr int GL_LINEAR = 9729, GL_LINEAR_MIPMAP_LINEAR = 9987, GL_CLAMP_TO_EDGE = 33071;

// Binary data of one glTF buffer; every piece starts 4-byte aligned as vertex attributes require.
// Pieces are borrowed where the caller's arrays outlive the write (the mesh's positions and
// indices) and kept alive here where they are made for the file (u16 indices, renormalised
// vectors, compressed streams), so the arrays go to the file as they are, without a copy into
// one big buffer: large writes, no fresh pages to fault in.
struct Blob {
    struct Piece {
        const std::uint8_t* data;
        std::size_t size;
    };
    std::vector<Piece> pieces;
    std::vector<std::shared_ptr<const void>> kept;
    std::size_t size = 0;  // bytes with padding

    // Borrows `data`: it must stay valid until the document is written.
    std::size_t add(const void* data, std::size_t n) {
        const std::size_t at = size;
        pieces.push_back({static_cast<const std::uint8_t*>(data), n});
        size += (n + 3) / 4 * 4;
        return at;
    }
    template <class T>
    std::size_t keep(std::vector<T> v) {
        auto owned = std::make_shared<const std::vector<T>>(std::move(v));
        const std::size_t at = add(owned->data(), owned->size() * sizeof(T));
        kept.push_back(std::move(owned));
        return at;
    }
    bool empty() const { return size == 0; }
    // Calls sink(data, n) for every piece and its zero padding, in order.
    template <class Sink>
    void each(Sink&& sink) const {
        static const std::uint8_t zeros[4] = {};
        for (const Piece& p : pieces) {
            sink(p.data, p.size);
            if (p.size % 4) sink(zeros, 4 - p.size % 4);
        }
    }
    std::vector<std::uint8_t> flatten() const {
        std::vector<std::uint8_t> out;
        out.reserve(size);
        each([&](const std::uint8_t* d, std::size_t n) { out.insert(out.end(), d, d + n); });
        return out;
    }
    void write_to(AtomicFile& file) const {
        each([&](const std::uint8_t* d, std::size_t n) { file.write(d, n); });
    }
};

json vec3(const Vec3f& v) { return json::array({v[0], v[1], v[2]}); }

// One mesh or point set of the document, borrowed from the caller.
struct Part {
    std::string name;
    GeometryView geometry;
    const std::vector<Vec2f>* texcoords = nullptr;
    const std::vector<Vec4f>* tangents = nullptr;
    const SceneMaterial* material = nullptr;  // null: no material (points)
    std::optional<double> iso;
};

json extras(const std::vector<Part>& parts, const ExportOptions& o) {
    json e = json::object();
    const auto& m = o.metadata;
    if (!m.volume.empty()) e["volume"] = m.volume;
    if (m.iso && std::isfinite(*m.iso)) e["iso"] = *m.iso;
    if (!m.filter.empty()) e["filter"] = m.filter;
    if (m.alpha && std::isfinite(*m.alpha)) e["alpha"] = *m.alpha;
    if (m.taps) e["taps"] = *m.taps;
    if (!m.unit.empty()) e["world_unit"] = m.unit;
    if (!m.space.empty()) e["world_space"] = m.space;
    for (const auto& [name, value] : m.figures)
        if (std::isfinite(value)) e[name] = value;
    const bool points = !parts.empty() && parts[0].geometry.points();
    e["kind"] = points ? "points" : "mesh";
    std::size_t vertices = 0, triangles = 0;
    for (const Part& p : parts) vertices += p.geometry.vertex_count(), triangles += p.geometry.triangle_count();
    e["vertices"] = vertices;
    if (!points) e["triangles"] = triangles;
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

// The spec requires unit NORMALs and unit TANGENT xyz; isokit's are unit to float precision
// already, so they are written as they are, and only a set holding another length is copied and
// renormalised (not exact, but what every consumer would do); a zero vector is refused. Returns
// the copy, or nothing when `vectors` can be written as they are.
template <class V>
std::optional<std::vector<V>> renormalized(const std::string& path, const std::vector<V>& vectors, const char* what) {
    std::optional<std::vector<V>> out;
    for (std::size_t i = 0; i < vectors.size(); ++i) {
        const Vec3 n{vectors[i][0], vectors[i][1], vectors[i][2]};
        const double l = length(n);
        if (!(l > 0))
            throw Error(path + ": vertex " + std::to_string(i) + " has a zero " + what + "; glTF requires unit " +
                        what + "s");
        if (std::abs(l - 1) > 1e-5) {
            if (!out) out = vectors;
            for (int a = 0; a < 3; ++a) (*out)[i][a] = static_cast<float>(n[a] / l);
        }
    }
    return out;
}

// The vectors as written: renormalised where needed (kept by the caller in `copy`).
template <class V>
const std::vector<V>& unit_vectors(const std::string& path, const std::vector<V>& vectors, const char* what,
                                   std::optional<std::vector<V>>& copy) {
    copy = renormalized(path, vectors, what);
    return copy ? *copy : vectors;
}

// The vectors as a copy to encode (meshopt quantises them anyway).
template <class V>
std::vector<V> unit_vectors(const std::string& path, const std::vector<V>& vectors, const char* what) {
    auto copy = renormalized(path, vectors, what);
    return copy ? std::move(*copy) : vectors;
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
        const std::uint32_t v = (std::uint32_t(data[i]) << 16) |
                                (i + 1 < data.size() ? std::uint32_t(data[i + 1]) << 8 : 0) |
                                (i + 2 < data.size() ? data[i + 2] : 0);
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += i + 1 < data.size() ? table[(v >> 6) & 63] : '=';
        out += i + 2 < data.size() ? table[v & 63] : '=';
    }
    return out;
}

// The document under construction: JSON arrays grow as parts are added, indices are their sizes.
struct Document {
    json doc = json::object();
    Blob blob;
    std::size_t fallback = 0;  // bytes of the meshopt fallback buffer (layout of the decoded views)
    std::vector<std::string> extensions;

    int push(const char* array, json item) {
        if (!doc.contains(array)) doc[array] = json::array();
        doc[array].push_back(std::move(item));
        return static_cast<int>(doc[array].size() - 1);
    }
    // A view of `data` (borrowed: valid until the document is written).
    int view(const void* data, std::size_t size, std::optional<int> target) {
        return view_at(blob.add(data, size), size, target);
    }
    // A view of a vector made for the file (kept by the blob).
    template <class T>
    int view_kept(std::vector<T> v, std::optional<int> target) {
        const std::size_t size = v.size() * sizeof(T);
        return view_at(blob.keep(std::move(v)), size, target);
    }
    int view_at(std::size_t at, std::size_t size, std::optional<int> target) {
        json v = {{"buffer", 0}, {"byteOffset", at}, {"byteLength", size}};
        if (target) v["target"] = *target;
        return push("bufferViews", v);
    }
    void use(const char* extension) {
        if (std::find(extensions.begin(), extensions.end(), extension) == extensions.end())
            extensions.push_back(extension);
    }
};

// Plain float attributes and u16/u32 indices.
void build_plain(const std::string& path, const Part& part, Document& d, json& primitive) {
    const GeometryView& g = part.geometry;
    const std::size_t n = g.vertex_count();
    json& attrs = primitive["attributes"];
    json pos = {{"bufferView", d.view(g.positions->data(), n * sizeof(Vec3f), ARRAY_BUFFER)},
                {"componentType", GL_FLOAT},
                {"count", n},
                {"type", "VEC3"}};
    bounds(*g.positions, pos);
    attrs["POSITION"] = d.push("accessors", pos);
    std::optional<std::vector<Vec3f>> renormed;
    const auto& normals = unit_vectors(path, *g.normals, "normal", renormed);
    const int normal_view = renormed ? d.view_kept(std::move(*renormed), ARRAY_BUFFER)
                                     : d.view(normals.data(), n * sizeof(Vec3f), ARRAY_BUFFER);
    attrs["NORMAL"] =
        d.push("accessors", {{"bufferView", normal_view}, {"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC3"}});
    if (part.texcoords)
        attrs["TEXCOORD_0"] =
            d.push("accessors", {{"bufferView", d.view(part.texcoords->data(), n * sizeof(Vec2f), ARRAY_BUFFER)},
                                 {"componentType", GL_FLOAT},
                                 {"count", n},
                                 {"type", "VEC2"}});
    if (part.tangents) {
        std::optional<std::vector<Vec4f>> renormed_t;
        const auto& tangents = unit_vectors(path, *part.tangents, "tangent", renormed_t);
        const int tangent_view = renormed_t ? d.view_kept(std::move(*renormed_t), ARRAY_BUFFER)
                                            : d.view(tangents.data(), n * sizeof(Vec4f), ARRAY_BUFFER);
        attrs["TANGENT"] = d.push(
            "accessors", {{"bufferView", tangent_view}, {"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC4"}});
    }
    if (g.points()) return;
    // 65535 (0xFFFF) is the primitive-restart value glTF forbids in u16 index data.
    const bool u16 = n <= 0xFFFF;
    const auto& idx = *g.indices;
    int view;
    if (u16) {
        view = d.view_kept(std::vector<std::uint16_t>(idx.begin(), idx.end()), ELEMENT_ARRAY_BUFFER);
    } else {
        view = d.view(idx.data(), idx.size() * 4, ELEMENT_ARRAY_BUFFER);
    }
    primitive["indices"] = d.push("accessors", {{"bufferView", view},
                                                {"componentType", u16 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT},
                                                {"count", idx.size()},
                                                {"type", "SCALAR"}});
}

void build_draco(const std::string& path, const Part& part, const DracoOptions& o, Document& d, json& primitive) {
    std::optional<std::vector<Vec3f>> renormed;
    std::optional<std::vector<Vec4f>> renormed_t;
    GeometryView g = part.geometry;
    g.normals = &unit_vectors(path, *part.geometry.normals, "normal", renormed);
    const std::vector<Vec4f>* tangents =
        part.tangents ? &unit_vectors(path, *part.tangents, "tangent", renormed_t) : nullptr;
    DracoPayload dp = encode_draco(path, g, part.texcoords, tangents, o);
    const int view = d.view_kept(std::move(dp.bytes), std::nullopt);
    const std::size_t n = dp.decoded.mesh.positions.size();
    // The accessors describe the decoded data, which is what a loader sees.
    json& attrs = primitive["attributes"];
    json ids = {{"POSITION", dp.ids.position}, {"NORMAL", dp.ids.normal}};
    json pos = {{"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC3"}};
    bounds(dp.decoded.mesh.positions, pos);
    attrs["POSITION"] = d.push("accessors", pos);
    attrs["NORMAL"] = d.push("accessors", {{"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC3"}});
    if (part.texcoords) {
        attrs["TEXCOORD_0"] = d.push("accessors", {{"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC2"}});
        ids["TEXCOORD_0"] = dp.ids.texcoord;
    }
    if (part.tangents) {
        attrs["TANGENT"] = d.push("accessors", {{"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC4"}});
        ids["TANGENT"] = dp.ids.tangent;
    }
    const bool u16 = n <= 0xFFFF;
    primitive["indices"] = d.push("accessors", {{"componentType", u16 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT},
                                                {"count", dp.decoded.mesh.indices.size()},
                                                {"type", "SCALAR"}});
    primitive["extensions"]["KHR_draco_mesh_compression"] = {{"bufferView", view}, {"attributes", ids}};
    d.use("KHR_draco_mesh_compression");
}

// One EXT_meshopt_compression view: the compressed bytes in buffer 0, the decoded layout in the
// fallback buffer (1).
int meshopt_view(Document& d, const std::vector<std::uint8_t>& packed, std::size_t count, std::size_t stride,
                 const char* mode, const char* filter, int target) {
    const std::size_t at = d.blob.keep(packed);
    json ext = {{"buffer", 0},          {"byteOffset", at}, {"byteLength", packed.size()},
                {"byteStride", stride}, {"count", count},   {"mode", mode}};
    if (filter) ext["filter"] = filter;
    json v = {{"buffer", 1},
              {"byteOffset", d.fallback},
              {"byteLength", count * stride},
              {"target", target},
              {"extensions", {{"EXT_meshopt_compression", ext}}}};
    if (target == ARRAY_BUFFER) v["byteStride"] = stride;
    d.fallback += (count * stride + 3) / 4 * 4;
    return d.push("bufferViews", v);
}

// Octahedral vectors (meshopt's OCTAHEDRAL filter) as normalized int8 (bits <= 8) or int16. A
// tangent's w is stored at the container's full scale, so that it decodes to exactly +-1.
int meshopt_octahedral(const std::string& path, Document& d, const std::vector<Vec4f>& xyzw, int bits, bool keep_w,
                       std::size_t& stride) {
    (void)path;
    std::vector<Vec3f> xyz(xyzw.size());
    for (std::size_t i = 0; i < xyzw.size(); ++i) xyz[i] = {xyzw[i][0], xyzw[i][1], xyzw[i][2]};
    auto oct = encode_octahedral_normals(xyz, bits, stride);
    if (keep_w) {
        for (std::size_t i = 0; i < xyzw.size(); ++i) {
            if (stride == 4) {
                oct[4 * i + 3] = static_cast<std::uint8_t>(static_cast<std::int8_t>(xyzw[i][3] < 0 ? -127 : 127));
            } else {
                const std::int16_t w = xyzw[i][3] < 0 ? -32767 : 32767;
                std::memcpy(&oct[8 * i + 6], &w, 2);
            }
        }
    }
    return meshopt_view(d, meshopt_encode_attributes(oct.data(), xyzw.size(), stride), xyzw.size(), stride,
                        "ATTRIBUTES", "OCTAHEDRAL", ARRAY_BUFFER);
}

// Returns the dequantisation the mesh's node must apply.
std::array<double, 16> build_meshopt(const std::string& path, const Part& part, const MeshoptOptions& o, Document& d,
                                     json& primitive) {
    const GeometryView& g = part.geometry;
    const std::size_t n = g.vertex_count();
    json& attrs = primitive["attributes"];
    const QuantizedPositions q = quantize_positions(*g.positions, o.position_bits);
    const int pv =
        meshopt_view(d, meshopt_encode_attributes(q.xyzw.data(), n, 8), n, 8, "ATTRIBUTES", nullptr, ARRAY_BUFFER);
    attrs["POSITION"] = d.push("accessors", {{"bufferView", pv},
                                             {"componentType", GL_UNSIGNED_SHORT},
                                             {"count", n},
                                             {"type", "VEC3"},
                                             {"min", q.min},
                                             {"max", q.max}});
    std::vector<Vec4f> normals(n);
    const auto unit = unit_vectors(path, *g.normals, "normal");
    for (std::size_t i = 0; i < n; ++i) normals[i] = {unit[i][0], unit[i][1], unit[i][2], 0.f};
    std::size_t stride = 0;
    const int nv = meshopt_octahedral(path, d, normals, o.normal_bits, false, stride);
    attrs["NORMAL"] = d.push("accessors", {{"bufferView", nv},
                                           {"componentType", stride == 4 ? GL_BYTE : GL_SHORT},
                                           {"normalized", true},
                                           {"count", n},
                                           {"type", "VEC3"}});
    if (part.texcoords) {
        // Atlas coordinates lie in [0, 1]: normalized u16 (16 bits). Others keep their floats.
        bool unit_square = true;
        for (const Vec2f& t : *part.texcoords)
            unit_square = unit_square && t[0] >= 0 && t[0] <= 1 && t[1] >= 0 && t[1] <= 1;
        if (unit_square) {
            std::vector<std::uint16_t> uv(2 * n);
            for (std::size_t i = 0; i < n; ++i)
                for (int a = 0; a < 2; ++a)
                    uv[2 * i + a] = static_cast<std::uint16_t>(std::lround((*part.texcoords)[i][a] * 65535.0));
            const int tv =
                meshopt_view(d, meshopt_encode_attributes(uv.data(), n, 4), n, 4, "ATTRIBUTES", nullptr, ARRAY_BUFFER);
            attrs["TEXCOORD_0"] = d.push("accessors", {{"bufferView", tv},
                                                       {"componentType", GL_UNSIGNED_SHORT},
                                                       {"normalized", true},
                                                       {"count", n},
                                                       {"type", "VEC2"}});
        } else {
            const int tv = meshopt_view(d, meshopt_encode_attributes(part.texcoords->data(), n, 8), n, 8, "ATTRIBUTES",
                                        nullptr, ARRAY_BUFFER);
            attrs["TEXCOORD_0"] =
                d.push("accessors", {{"bufferView", tv}, {"componentType", GL_FLOAT}, {"count", n}, {"type", "VEC2"}});
        }
    }
    if (part.tangents) {
        const int tv =
            meshopt_octahedral(path, d, unit_vectors(path, *part.tangents, "tangent"), o.normal_bits, true, stride);
        attrs["TANGENT"] = d.push("accessors", {{"bufferView", tv},
                                                {"componentType", stride == 4 ? GL_BYTE : GL_SHORT},
                                                {"normalized", true},
                                                {"count", n},
                                                {"type", "VEC4"}});
    }
    if (!g.points()) {
        const bool u16 = n <= 0xFFFF;
        const auto& idx = *g.indices;
        const int iv = meshopt_view(d, meshopt_encode_triangles(idx, n), idx.size(), u16 ? 2 : 4, "TRIANGLES", nullptr,
                                    ELEMENT_ARRAY_BUFFER);
        primitive["indices"] = d.push("accessors", {{"bufferView", iv},
                                                    {"componentType", u16 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT},
                                                    {"count", idx.size()},
                                                    {"type", "SCALAR"}});
    }
    // The fallback buffer holds no data, so a loader without the extension cannot show anything:
    // both extensions are required.
    d.use("EXT_meshopt_compression");
    d.use("KHR_mesh_quantization");
    return {q.scale,          0, 0, 0, 0, q.scale, 0, 0, 0, 0, q.scale, 0, q.translation[0], q.translation[1],
            q.translation[2], 1};
}

bool is_png(const std::vector<std::uint8_t>& b) {
    static const std::uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    return b.size() > 8 && std::memcmp(b.data(), sig, 8) == 0;
}

void check_part(const std::string& path, const Part& p) {
    check_geometry(path, p.geometry);
    const std::size_t n = p.geometry.vertex_count();
    const std::string who = path + ": mesh '" + p.name + "'";
    if (p.texcoords) {
        if (p.texcoords->size() != n)
            throw Error(who + ": " + std::to_string(p.texcoords->size()) + " texture coordinates for " +
                        std::to_string(n) + " vertices");
        for (const Vec2f& t : *p.texcoords)
            if (!std::isfinite(t[0]) || !std::isfinite(t[1])) throw Error(who + ": a texture coordinate is not finite");
    }
    if (p.tangents) {
        if (p.tangents->size() != n)
            throw Error(who + ": " + std::to_string(p.tangents->size()) + " tangents for " + std::to_string(n) +
                        " vertices");
        for (const Vec4f& t : *p.tangents) {
            for (float c : t)
                if (!std::isfinite(c)) throw Error(who + ": a tangent is not finite");
            if (t[3] != 1.f && t[3] != -1.f)
                throw Error(who + ": a tangent's w is " + std::to_string(t[3]) + ", not +1 or -1");
        }
    }
    if (p.material && !p.material->normal_texture_png.empty()) {
        if (!is_png(p.material->normal_texture_png)) throw Error(who + ": the normal map is not a PNG");
        if (!p.texcoords || !p.tangents) throw Error(who + ": a normal map needs texture coordinates and tangents");
    }
    if (p.material) {
        for (float c : p.material->base_color)
            if (!(c >= 0 && c <= 1)) throw Error(who + ": base colour components must lie in [0, 1]");
        if (!(p.material->metallic >= 0 && p.material->metallic <= 1) ||
            !(p.material->roughness >= 0 && p.material->roughness <= 1))
            throw Error(who + ": metallic and roughness must lie in [0, 1]");
    }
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

void write_document(const std::string& path, const std::vector<Part>& parts, const std::array<double, 16>& root,
                    const ExportOptions& o, bool binary) {
    for (const Part& p : parts) check_part(path, p);
    for (double v : root)
        if (!std::isfinite(v)) throw Error(path + ": the root node matrix holds a non-finite value");
    if (binary && !o.draco.enabled && !o.meshopt.enabled) {
        // Refuse before building a buffer of that size: the plain layout's size is known.
        std::uint64_t total = 28;
        for (const Part& p : parts) {
            const std::uint64_t n = p.geometry.vertex_count(),
                                idx = p.geometry.points() ? 0 : p.geometry.indices->size();
            total += 24 * n + (n <= 0xFFFF ? 2 : 4) * idx + (p.texcoords ? 8 * n : 0) + (p.tangents ? 16 * n : 0);
            if (p.material) total += p.material->normal_texture_png.size();
        }
        check_glb_size(path, total);
    }
    Document d;
    json& doc = d.doc;
    doc["asset"] = {{"version", "2.0"}, {"generator", o.generator.empty() ? "isokit" : o.generator}};
    doc["asset"]["extras"] = extras(parts, o);
    // glTF forbids zero-count accessors and the validator flags empty nodes, so empty parts are
    // left out, and a scene with nothing to show has no nodes at all.
    bool any = false;
    for (const Part& p : parts)
        any = any || !(p.geometry.vertex_count() == 0 || (!p.geometry.points() && p.geometry.triangle_count() == 0));
    if (any) {
        json root_node = {{"name", "isokit"}};
        if (!is_identity(root)) root_node["matrix"] = root;
        d.push("nodes", root_node);
    }
    std::vector<std::pair<std::size_t, std::vector<std::uint8_t>>> images;  // (image index, PNG) written beside a .gltf
    const bool embed_images = binary || is_device(path);
    for (const Part& p : parts) {
        const GeometryView& g = p.geometry;
        json node = {{"name", p.name}};
        const bool empty = g.vertex_count() == 0 || (!g.points() && g.triangle_count() == 0);
        if (empty) continue;
        {
            json primitive = {{"attributes", json::object()}, {"mode", g.points() ? 0 : 4}};
            if (o.draco.enabled && !g.points()) {
                build_draco(path, p, o.draco, d, primitive);
            } else if (o.meshopt.enabled) {
                const auto t = build_meshopt(path, p, o.meshopt, d, primitive);
                node["translation"] = {t[12], t[13], t[14]};
                node["scale"] = {t[0], t[5], t[10]};
            } else {
                build_plain(path, p, d, primitive);
            }
            if (p.material) {
                const SceneMaterial& m = *p.material;
                json mat = {{"name", m.name.empty() ? p.name : m.name},
                            {"pbrMetallicRoughness",
                             {{"baseColorFactor", m.base_color},
                              {"metallicFactor", m.metallic},
                              {"roughnessFactor", m.roughness}}}};
                if (m.double_sided) mat["doubleSided"] = true;
                if (!m.normal_texture_png.empty()) {
                    if (!doc.contains("samplers"))
                        d.push("samplers", {{"magFilter", GL_LINEAR},
                                            {"minFilter", GL_LINEAR_MIPMAP_LINEAR},
                                            {"wrapS", GL_CLAMP_TO_EDGE},
                                            {"wrapT", GL_CLAMP_TO_EDGE}});
                    json image = {{"name", p.name + " normal map"}};
                    if (binary) {
                        image["bufferView"] =
                            d.view(m.normal_texture_png.data(), m.normal_texture_png.size(), std::nullopt);
                        image["mimeType"] = "image/png";
                    } else if (embed_images) {
                        image["uri"] = "data:image/png;base64," + base64(m.normal_texture_png);
                    }
                    const int im = d.push("images", image);
                    if (!embed_images) images.emplace_back(im, m.normal_texture_png);
                    const int tex = d.push("textures", {{"sampler", 0}, {"source", im}});
                    mat["normalTexture"] = {{"index", tex}, {"texCoord", 0}, {"scale", 1}};
                }
                primitive["material"] = d.push("materials", mat);
            }
            json mesh = {{"name", p.name}, {"primitives", json::array({primitive})}};
            mesh["extras"] = {{"vertices", g.vertex_count()}};
            if (!g.points()) mesh["extras"]["triangles"] = g.triangle_count();
            if (p.iso && std::isfinite(*p.iso)) mesh["extras"]["iso"] = *p.iso;
            node["mesh"] = d.push("meshes", mesh);
        }
        doc["nodes"][0]["children"].push_back(d.push("nodes", node));
    }
    doc["scenes"] = json::array({any ? json({{"nodes", {0}}}) : json::object()});
    doc["scene"] = 0;
    if (!d.extensions.empty()) {
        doc["extensionsUsed"] = d.extensions;
        doc["extensionsRequired"] = d.extensions;
    }
    const bool has_bin = !d.blob.empty();
    if (has_bin) {
        doc["buffers"] = json::array({{{"byteLength", d.blob.size}}});
        if (o.meshopt.enabled && d.fallback > 0)
            doc["buffers"].push_back(
                {{"byteLength", d.fallback}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    }

    if (binary) {
        std::string head;
        const std::string text = padded(doc.dump(), ' ');
        const std::uint64_t total = 12 + 8 + text.size() + (has_bin ? 8 + d.blob.size : 0);
        check_glb_size(path, total);
        put_u32(head, 0x46546C67);  // "glTF"
        put_u32(head, 2);
        put_u32(head, static_cast<std::uint32_t>(total));
        put_u32(head, static_cast<std::uint32_t>(text.size()));
        put_u32(head, 0x4E4F534A);  // "JSON"
        AtomicFile file(path, o.durable);
        file.write(head);
        file.write(text);
        if (has_bin) {
            std::string chunk;
            put_u32(chunk, static_cast<std::uint32_t>(d.blob.size));
            put_u32(chunk, 0x004E4942);  // "BIN\0"
            file.write(chunk);
            d.blob.write_to(file);
        }
        file.commit();
        return;
    }
    if (is_device(path)) {
        // No folder to put a .bin in beside a device: embed the buffer.
        if (has_bin) doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(d.blob.flatten());
        write_file_atomically(path, doc.dump(2) + "\n", o.durable);
        return;
    }
    // The .gltf, its .bin and its PNGs: every write error is met before any of them is renamed.
    const std::filesystem::path target(path);
    std::vector<std::unique_ptr<AtomicFile>> files;
    if (has_bin) {
        std::filesystem::path bin = target;
        bin.replace_extension(".bin");
        doc["buffers"][0]["uri"] = percent_encode(bin.filename().string());
        files.push_back(std::make_unique<AtomicFile>(bin.string(), o.durable));
        d.blob.write_to(*files.back());
    }
    for (std::size_t k = 0; k < images.size(); ++k) {
        std::filesystem::path png = target;
        png.replace_extension();
        png += "_normal" + std::to_string(k) + ".png";
        doc["images"][images[k].first]["uri"] = percent_encode(png.filename().string());
        files.push_back(std::make_unique<AtomicFile>(png.string(), o.durable));
        files.back()->write(images[k].second.data(), images[k].second.size());
    }
    files.push_back(std::make_unique<AtomicFile>(path, o.durable));
    files.back()->write(doc.dump(2) + "\n");
    for (auto& f : files) f->sync();
    for (auto& f : files) f->commit();
}

}  // namespace

void write_gltf_scene(const std::string& path, const Scene& scene, const ExportOptions& o, bool binary) {
    std::vector<Part> parts;
    for (const SceneMesh& m : scene.meshes) {
        if (!m.mesh) throw Error(path + ": scene mesh '" + m.name + "' has no mesh");
        parts.push_back({m.name, view_of(*m.mesh), m.texcoords, m.tangents, &m.material, m.iso});
    }
    write_document(path, parts, scene.root, o, binary);
}

void write_gltf_points(const std::string& path, const GeometryView& points, const ExportOptions& o, bool binary) {
    write_document(path, {Part{"isokit points", points, nullptr, nullptr, nullptr, std::nullopt}}, o.placement, o,
                   binary);
}

}  // namespace isokit
