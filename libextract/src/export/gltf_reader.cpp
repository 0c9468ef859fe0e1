// glTF 2.0 / GLB reader for meshes and points: plain float or KHR_mesh_quantization attributes,
// KHR_draco_mesh_compression (draco's decoder) and EXT_meshopt_compression (meshoptimizer's). Built
// on nlohmann::json rather than tinygltf::TinyGLTF: tinygltf 2.7 cannot load a meshopt fallback
// buffer (a buffer without uri is an error in .gltf and is taken to be the BIN chunk in GLB), and
// its Draco path indexes bufferViews and attributes unchecked, which a malformed file must not reach.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "../io/input_file.hpp"
#include "draco_encoder.hpp"
#include "gltf.hpp"
#include "isokit/error.hpp"
#include "meshopt_encoder.hpp"

namespace isokit {

namespace {

using json = nlohmann::json;
using Matrix = std::array<double, 16>;  // column-major, as glTF
constexpr Matrix identity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

Matrix multiply(const Matrix& a, const Matrix& b) {
    Matrix c{};
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row)
            for (int k = 0; k < 4; ++k) c[col * 4 + row] += a[k * 4 + row] * b[col * 4 + k];
    return c;
}

std::uint32_t get_u32(const std::vector<char>& d, std::size_t at) {
    const auto* b = reinterpret_cast<const unsigned char*>(d.data() + at);
    return b[0] | (b[1] << 8) | (b[2] << 16) | (std::uint32_t(b[3]) << 24);
}

int base64_value(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}

std::string percent_decode(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
            out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

class Reader {
public:
    explicit Reader(std::string path) : path_(std::move(path)) {}

    MeshFile read() {
        file_ = io::read_whole_file(path_);
        std::string text;
        if (file_.size() >= 4 && std::memcmp(file_.data(), "glTF", 4) == 0) {
            parse_glb(text);
        } else {
            text.assign(file_.begin(), file_.end());
        }
        try {
            doc_ = json::parse(text);
        } catch (const json::exception& e) {
            fail(std::string("the JSON does not parse: ") + e.what());
        }
        try {
            return read_document();
        } catch (const json::exception& e) {
            fail(std::string("unexpected JSON content: ") + e.what());
        }
    }

private:
    struct View {
        const std::uint8_t* data = nullptr;
        std::size_t size = 0, stride = 0;
    };

    [[noreturn]] void fail(const std::string& what) const { throw Error(path_ + ": glTF: " + what); }

    void parse_glb(std::string& text) {
        if (file_.size() < 20) fail("GLB shorter than its header");
        if (get_u32(file_, 4) != 2) fail("GLB version " + std::to_string(get_u32(file_, 4)) + " (only 2 is supported)");
        const std::uint32_t length = get_u32(file_, 8);
        if (length > file_.size())
            fail("GLB header says " + std::to_string(length) + " bytes, the file has " + std::to_string(file_.size()));
        std::size_t at = 12;
        bool first = true;
        while (at + 8 <= length) {
            const std::uint32_t size = get_u32(file_, at), type = get_u32(file_, at + 4);
            if (size > length - at - 8) fail("GLB chunk runs past the end of the file");
            if (first && type != 0x4E4F534A) fail("GLB's first chunk is not JSON");
            if (first) text.assign(file_.data() + at + 8, size);
            else if (type == 0x004E4942 && !has_bin_) {
                bin_ = reinterpret_cast<const std::uint8_t*>(file_.data() + at + 8);
                bin_size_ = size;
                has_bin_ = true;
            }
            first = false;
            at += 8 + std::size_t(size);
        }
        if (first) fail("GLB has no JSON chunk");
        glb_ = true;
    }

    const json& array_item(const char* name, std::size_t i) const {
        if (!doc_.contains(name) || !doc_[name].is_array() || i >= doc_[name].size())
            fail(std::string(name) + "[" + std::to_string(i) + "] does not exist");
        return doc_[name][i];
    }

    // Integers are read through these three only: nlohmann's get<int>() of a float such as 5e68
    // is an out-of-range conversion (undefined behaviour), so the type is checked first.
    std::size_t index_value(const json& v, const std::string& what) const {
        if (!v.is_number_unsigned()) fail("'" + what + "' is not a non-negative integer");
        return v.get<std::size_t>();
    }
    std::size_t index_of(const json& j, const char* key) const { return index_value(j.at(key), key); }
    // A small integer (componentType, mode, attribute ids), `fallback` when `key` is absent.
    int int_of(const json& j, const char* key, std::optional<int> fallback = std::nullopt) const {
        if (!j.contains(key)) {
            if (fallback) return *fallback;
            fail(std::string("'") + key + "' is missing");
        }
        const json& v = j.at(key);
        constexpr std::int64_t limit = 1 << 24;
        std::int64_t x = 0;
        bool ok = false;
        if (v.is_number_unsigned()) {
            const auto u = v.get<std::uint64_t>();
            ok = u <= static_cast<std::uint64_t>(limit);
            x = ok ? static_cast<std::int64_t>(u) : 0;
        } else if (v.is_number_integer()) {
            x = v.get<std::int64_t>();
            ok = x >= -limit && x <= limit;
        }
        if (!ok) fail(std::string("'") + key + "' is not an integer of a sensible size");
        return static_cast<int>(x);
    }

    // The bytes a uri names: a base64 data URI, or a file beside the glTF (percent-decoded).
    std::vector<std::uint8_t> uri_data(const std::string& uri, const std::string& what) const {
        std::vector<std::uint8_t> out;
        if (uri.rfind("data:", 0) == 0) {
            const std::size_t comma = uri.find(',');
            if (comma == std::string::npos || uri.substr(0, comma).find(";base64") == std::string::npos)
                fail(what + ": only base64 data URIs are supported");
            std::uint32_t acc = 0;
            int bits = 0;
            for (std::size_t k = comma + 1; k < uri.size() && uri[k] != '='; ++k) {
                const int v = base64_value(uri[k]);
                if (v < 0) fail(what + ": bad base64 data");
                acc = (acc << 6) | static_cast<std::uint32_t>(v);
                bits += 6;
                if (bits >= 8) {
                    bits -= 8;
                    out.push_back(static_cast<std::uint8_t>(acc >> bits));
                }
            }
            return out;
        }
        const auto file = std::filesystem::path(path_).parent_path() / percent_decode(uri);
        try {
            const std::vector<char> data = io::read_whole_file(file.string());
            out.assign(data.begin(), data.end());
        } catch (const Error& e) {
            fail(what + ": " + e.what());
        }
        return out;
    }

    void load_buffers() {
        if (!doc_.contains("buffers")) return;
        const json& bs = doc_.at("buffers");
        if (!bs.is_array()) fail("'buffers' is not an array");
        buffers_.resize(bs.size());
        for (std::size_t i = 0; i < bs.size(); ++i) {
            const json& b = bs[i];
            const std::size_t length = index_of(b, "byteLength");
            auto& out = buffers_[i];
            if (b.contains("uri")) {
                out = uri_data(b.at("uri").get<std::string>(), "buffer " + std::to_string(i));
            } else if (glb_ && i == 0 && has_bin_) {
                out.assign(bin_, bin_ + bin_size_);
            } else if (b.contains("extensions") && b["extensions"].contains("EXT_meshopt_compression")) {
                fallback_.insert(i);  // data-less: every view on it is compressed elsewhere
                continue;
            } else {
                fail("buffer " + std::to_string(i) + " has no data (no uri and no GLB BIN chunk)");
            }
            if (out.size() < length)
                fail("buffer " + std::to_string(i) + " holds " + std::to_string(out.size()) +
                     " bytes, byteLength says " + std::to_string(length));
            out.resize(length);
        }
    }

    const std::vector<std::uint8_t>& buffer(std::size_t i) const {
        if (i >= buffers_.size()) fail("buffer " + std::to_string(i) + " does not exist");
        if (fallback_.count(i)) fail("buffer " + std::to_string(i) + " is a meshopt fallback without data");
        return buffers_[i];
    }

    View view(std::size_t i) {
        const json& v = array_item("bufferViews", i);
        const std::size_t length = index_of(v, "byteLength");
        const std::size_t offset = v.contains("byteOffset") ? index_of(v, "byteOffset") : 0;
        const std::size_t stride = v.contains("byteStride") ? index_of(v, "byteStride") : 0;
        if (v.contains("extensions") && v["extensions"].contains("EXT_meshopt_compression")) {
            auto it = decoded_.find(i);
            if (it == decoded_.end()) {
                const json& e = v["extensions"]["EXT_meshopt_compression"];
                const auto& src = buffer(index_of(e, "buffer"));
                const std::size_t eo = e.contains("byteOffset") ? index_of(e, "byteOffset") : 0;
                const std::size_t el = index_of(e, "byteLength");
                if (eo > src.size() || el > src.size() - eo)
                    fail("bufferView " + std::to_string(i) + ": compressed range outside its buffer");
                const std::string mode = e.at("mode").get<std::string>();
                const std::string filter = e.contains("filter") ? e.at("filter").get<std::string>() : "NONE";
                auto bytes = meshopt_decode_view(path_, src.data() + eo, el, index_of(e, "count"),
                                                 index_of(e, "byteStride"), mode, filter);
                if (bytes.size() < length)
                    fail("bufferView " + std::to_string(i) + ": decoded data shorter than byteLength");
                it = decoded_.emplace(i, std::move(bytes)).first;
            }
            return {it->second.data(), length, stride};
        }
        const auto& b = buffer(index_of(v, "buffer"));
        if (offset > b.size() || length > b.size() - offset)
            fail("bufferView " + std::to_string(i) + " runs past its buffer");
        return {b.data() + offset, length, stride};
    }

    // An accessor as doubles, `components` per element; normalized integers mapped to [-1, 1] / [0, 1].
    std::vector<double> accessor(std::size_t i, const char* type, std::size_t components) {
        const json& a = array_item("accessors", i);
        if (a.at("type").get<std::string>() != type) fail("accessor " + std::to_string(i) + " is not " + type);
        if (a.contains("sparse")) fail("accessor " + std::to_string(i) + ": sparse accessors are not supported");
        const std::size_t count = index_of(a, "count");
        const int ct = int_of(a, "componentType");
        const bool normalized = a.value("normalized", false);
        std::size_t csize = 0;
        switch (ct) {
            case 5120:
            case 5121:
                csize = 1;
                break;
            case 5122:
            case 5123:
                csize = 2;
                break;
            case 5125:
            case 5126:
                csize = 4;
                break;
            default:
                fail("accessor " + std::to_string(i) + ": componentType " + std::to_string(ct));
        }
        if (!a.contains("bufferView")) fail("accessor " + std::to_string(i) + " has no bufferView");
        const View v = view(index_of(a, "bufferView"));
        const std::size_t offset = a.contains("byteOffset") ? index_of(a, "byteOffset") : 0;
        const std::size_t element = csize * components;
        const std::size_t stride = v.stride ? v.stride : element;
        if (count > 0 && (offset > v.size || (count - 1) > (v.size - offset) / stride ||
                          (count - 1) * stride + element > v.size - offset))
            fail("accessor " + std::to_string(i) + " runs past its bufferView");
        std::vector<double> out(count * components);
        for (std::size_t k = 0; k < count; ++k) {
            const std::uint8_t* e = v.data + offset + k * stride;
            for (std::size_t c = 0; c < components; ++c) {
                const std::uint8_t* p = e + c * csize;
                double x = 0;
                switch (ct) {
                    case 5120: {
                        std::int8_t t;
                        std::memcpy(&t, p, 1);
                        x = normalized ? std::max(t / 127.0, -1.0) : t;
                        break;
                    }
                    case 5121: {
                        std::uint8_t t = *p;
                        x = normalized ? t / 255.0 : t;
                        break;
                    }
                    case 5122: {
                        std::int16_t t;
                        std::memcpy(&t, p, 2);
                        x = normalized ? std::max(t / 32767.0, -1.0) : t;
                        break;
                    }
                    case 5123: {
                        std::uint16_t t;
                        std::memcpy(&t, p, 2);
                        x = normalized ? t / 65535.0 : t;
                        break;
                    }
                    case 5125: {
                        std::uint32_t t;
                        std::memcpy(&t, p, 4);
                        x = t;
                        break;
                    }
                    case 5126: {
                        float t;
                        std::memcpy(&t, p, 4);
                        x = t;
                        break;
                    }
                }
                out[k * components + c] = x;
            }
        }
        return out;
    }

    int component_type(std::size_t accessor) const {
        return int_of(array_item("accessors", accessor), "componentType");
    }

    Matrix local(const json& node) const {
        if (node.contains("matrix")) {
            Matrix m{};
            const json& j = node["matrix"];
            if (!j.is_array() || j.size() != 16) fail("a node matrix is not 16 numbers");
            for (int k = 0; k < 16; ++k) m[k] = j[k].get<double>();
            return m;
        }
        Matrix t = identity, r = identity, s = identity;
        if (node.contains("translation"))
            for (int k = 0; k < 3; ++k) t[12 + k] = node["translation"].at(k).get<double>();
        if (node.contains("scale"))
            for (int k = 0; k < 3; ++k) s[k * 5] = node["scale"].at(k).get<double>();
        if (node.contains("rotation")) {
            const json& q = node["rotation"];
            const double x = q.at(0).get<double>(), y = q.at(1).get<double>(), z = q.at(2).get<double>(),
                         w = q.at(3).get<double>();
            r = {1 - 2 * (y * y + z * z),
                 2 * (x * y + z * w),
                 2 * (x * z - y * w),
                 0,
                 2 * (x * y - z * w),
                 1 - 2 * (x * x + z * z),
                 2 * (y * z + x * w),
                 0,
                 2 * (x * z + y * w),
                 2 * (y * z - x * w),
                 1 - 2 * (x * x + y * y),
                 0,
                 0,
                 0,
                 0,
                 1};
        }
        return multiply(t, multiply(r, s));
    }

    // `root` is the matrix of the top-level node above this one, `below` the product of the
    // transforms from there down to (and including) this node; for a top-level node, below is the
    // identity and root its own matrix.
    void visit(std::size_t node_index, const Matrix& root, const Matrix& below, int depth, MeshFile& out) {
        if (depth > 64) fail("the node hierarchy is deeper than 64 (a cycle?)");
        const json& node = array_item("nodes", node_index);
        const Matrix here = depth == 0 ? identity : multiply(below, local(node));
        const Matrix top = depth == 0 ? local(node) : root;
        if (node.contains("mesh")) {
            const json& mesh = array_item("meshes", index_of(node, "mesh"));
            const std::string name =
                mesh.contains("name") && mesh["name"].is_string() ? mesh["name"].get<std::string>() : "";
            for (const json& prim : mesh.at("primitives")) add_primitive(prim, name, top, here, out);
        }
        if (node.contains("children"))
            for (const json& c : node["children"]) visit(index_value(c, "children"), top, here, depth + 1, out);
    }

    // materials[index]: base colour, sidedness and the normal map's image bytes (the texture's
    // source image, from a bufferView in GLB or a uri). The sampler is not read: the renderer
    // samples normal maps bilinearly with clamp-to-edge, as isokit writes them.
    MeshFileMaterial material(std::size_t index) {
        const json& m = array_item("materials", index);
        const std::string where = "material " + std::to_string(index);
        MeshFileMaterial out;
        if (m.contains("name") && m["name"].is_string()) out.name = m["name"].get<std::string>();
        out.double_sided = m.value("doubleSided", false);
        if (m.contains("pbrMetallicRoughness") && m["pbrMetallicRoughness"].contains("baseColorFactor")) {
            const json& f = m["pbrMetallicRoughness"]["baseColorFactor"];
            if (!f.is_array() || f.size() != 4) fail(where + ": baseColorFactor is not 4 numbers");
            for (int k = 0; k < 4; ++k) {
                const double c = f[k].get<double>();
                if (!(c >= 0 && c <= 1)) fail(where + ": baseColorFactor component outside 0..1");
                out.base_color[k] = static_cast<float>(c);
            }
        }
        if (!m.contains("normalTexture")) return out;
        const json& nt = m["normalTexture"];
        out.normal_scale = static_cast<float>(nt.value("scale", 1.0));
        if (!std::isfinite(out.normal_scale)) fail(where + ": normalTexture.scale is not finite");
        out.normal_texcoord = int_of(nt, "texCoord", 0);
        const json& texture = array_item("textures", index_of(nt, "index"));
        if (!texture.contains("source")) fail(where + ": the normal map's texture has no source image");
        const std::size_t si = index_of(texture, "source");
        const json& image = array_item("images", si);
        const std::string what = where + ": normal map image " + std::to_string(si);
        if (image.contains("bufferView")) {
            const std::size_t vi = index_of(image, "bufferView");
            const View v = view(vi);
            out.normal_texture.assign(v.data, v.data + v.size);
            out.normal_texture_name = "image " + std::to_string(si) + " (bufferView " + std::to_string(vi) + ")";
        } else if (image.contains("uri")) {
            const std::string uri = image.at("uri").get<std::string>();
            out.normal_texture = uri_data(uri, what);
            out.normal_texture_name = uri.rfind("data:", 0) == 0 ? "image " + std::to_string(si) + " (data URI)" : uri;
        } else {
            fail(what + " has neither a bufferView nor a uri");
        }
        if (out.normal_texture.empty()) fail(what + " is empty");
        return out;
    }

    void add_primitive(const json& prim, const std::string& name, const Matrix& root, const Matrix& below,
                       MeshFile& out) {
        const int mode = int_of(prim, "mode", 4);
        if (mode != 0 && mode != 4)
            fail("primitive mode " + std::to_string(mode) + " (only POINTS and TRIANGLES are read)");
        const bool points = mode == 0;
        if (seen_primitive_ && points != out.points) fail("the file mixes points and triangles");
        seen_primitive_ = true;
        out.points = points;
        const json& attrs = prim.at("attributes");
        MeshFilePart piece;
        piece.name = name;
        TriangleMesh& part = piece.mesh;
        bool unit_normals = true;  // float normals are used as stored
        const std::size_t expected_texcoords = attrs.contains("TEXCOORD_0"),
                          expected_tangents = attrs.contains("TANGENT");
        if (prim.contains("extensions") && prim["extensions"].contains("KHR_draco_mesh_compression")) {
            const json& e = prim["extensions"]["KHR_draco_mesh_compression"];
            const View v = view(index_of(e, "bufferView"));
            const json& ids = e.at("attributes");
            DracoAttributeIds di;
            di.position = int_of(ids, "POSITION");
            di.normal = int_of(ids, "NORMAL", -1);
            di.texcoord = int_of(ids, "TEXCOORD_0", -1);
            di.tangent = int_of(ids, "TANGENT", -1);
            DracoMesh dm = decode_draco(path_, v.data, v.size, di);
            part = std::move(dm.mesh);
            piece.texcoords = std::move(dm.texcoords);
            piece.tangents = std::move(dm.tangents);
            if (points) part.indices.clear();
        } else {
            if (expected_texcoords) {
                const auto t = accessor(index_of(attrs, "TEXCOORD_0"), "VEC2", 2);
                piece.texcoords.resize(t.size() / 2);
                for (std::size_t k = 0; k < piece.texcoords.size(); ++k)
                    piece.texcoords[k] = {float(t[2 * k]), float(t[2 * k + 1])};
            }
            if (expected_tangents) {
                const auto t = accessor(index_of(attrs, "TANGENT"), "VEC4", 4);
                piece.tangents.resize(t.size() / 4);
                for (std::size_t k = 0; k < piece.tangents.size(); ++k)
                    piece.tangents[k] = {float(t[4 * k]), float(t[4 * k + 1]), float(t[4 * k + 2]),
                                         float(t[4 * k + 3])};
            }
            const auto p = accessor(index_of(attrs, "POSITION"), "VEC3", 3);
            part.positions.resize(p.size() / 3);
            for (std::size_t k = 0; k < part.positions.size(); ++k)
                part.positions[k] = {float(p[3 * k]), float(p[3 * k + 1]), float(p[3 * k + 2])};
            if (attrs.contains("NORMAL")) {
                const std::size_t na = index_of(attrs, "NORMAL");
                unit_normals = component_type(na) == 5126;
                const auto n = accessor(na, "VEC3", 3);
                if (n.size() != p.size()) fail("NORMAL and POSITION counts differ");
                part.normals.resize(n.size() / 3);
                for (std::size_t k = 0; k < part.normals.size(); ++k)
                    part.normals[k] = {float(n[3 * k]), float(n[3 * k + 1]), float(n[3 * k + 2])};
            }
            if (!points) {
                if (prim.contains("indices")) {
                    const std::size_t ia = index_of(prim, "indices");
                    // The spec allows unsigned bytes, shorts and ints only: signed or float indices
                    // would turn negative or fractional on the way to u32.
                    const int ct = component_type(ia);
                    if (ct != 5121 && ct != 5123 && ct != 5125)
                        fail("accessor " + std::to_string(ia) + ": indices of componentType " + std::to_string(ct) +
                             " (expected 5121, 5123 or 5125: unsigned byte, short or int)");
                    if (array_item("accessors", ia).value("normalized", false))
                        fail("accessor " + std::to_string(ia) + ": indices must not be normalized");
                    const auto idx = accessor(ia, "SCALAR", 1);
                    part.indices.assign(idx.begin(), idx.end());
                } else {
                    part.indices.resize(part.positions.size());
                    for (std::size_t k = 0; k < part.indices.size(); ++k)
                        part.indices[k] = static_cast<std::uint32_t>(k);
                }
            }
        }
        if (part.indices.size() % 3) fail("the triangle indices are not a multiple of 3");
        for (auto i : part.indices)
            if (i >= part.positions.size())
                fail("an index refers to vertex " + std::to_string(i) + " of " + std::to_string(part.positions.size()));
        if (part.normals.empty()) {
            if (points) fail("points without NORMAL");
            part.normals = area_weighted_normals(part.positions, part.indices);
        }
        if (!piece.texcoords.empty() && piece.texcoords.size() != part.positions.size())
            fail("TEXCOORD_0 and POSITION counts differ");
        if (!piece.tangents.empty() && piece.tangents.size() != part.positions.size())
            fail("TANGENT and POSITION counts differ");
        if (prim.contains("material")) piece.material = material(index_of(prim, "material"));
        transform(part, below, unit_normals);
        transform_tangents(piece.tangents, below);
        piece.root = root;
        TriangleMesh scene = part;
        transform(scene, root, true);
        const auto base = static_cast<std::uint32_t>(out.mesh.positions.size());
        out.mesh.positions.insert(out.mesh.positions.end(), scene.positions.begin(), scene.positions.end());
        out.mesh.normals.insert(out.mesh.normals.end(), scene.normals.begin(), scene.normals.end());
        for (auto i : scene.indices) out.mesh.indices.push_back(base + i);
        out.parts.push_back(std::move(piece));
    }

public:
    // transformed() applies these to a part outside any file.
    // Tangents are directions on the surface: the linear part of the transform, renormalised; w
    // flips with a mirroring transform so that the bitangent keeps its side.
    static void transform_tangents(std::vector<Vec4f>& tangents, const Matrix& w) {
        if (w == identity) return;
        const double det = w[0] * (w[5] * w[10] - w[9] * w[6]) - w[4] * (w[1] * w[10] - w[9] * w[2]) +
                           w[8] * (w[1] * w[6] - w[5] * w[2]);
        for (Vec4f& t : tangents) {
            Vec3 v{0, 0, 0};
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) v[r] += w[c * 4 + r] * t[c];
            const double l = length(v);
            const Vec3f u = l > 0 ? to_float((1 / l) * v) : Vec3f{1, 0, 0};
            t = {u[0], u[1], u[2], det < 0 ? -t[3] : t[3]};
        }
    }

    // Scene coordinates. An identity transform leaves float data untouched (exact round trips);
    // normals go through the inverse transpose, which for a uniform scale is just renormalising.
    static void transform(TriangleMesh& m, const Matrix& w, bool unit_normals) {
        if (w != identity) {
            for (auto& p : m.positions) {
                Vec3 q{w[12], w[13], w[14]};
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c) q[r] += w[c * 4 + r] * p[c];
                p = to_float(q);
            }
        }
        const double a = w[0], b = w[4], c = w[8], d = w[1], e = w[5], f = w[9], g = w[2], h = w[6], i = w[10];
        const bool uniform = b == 0 && c == 0 && d == 0 && f == 0 && g == 0 && h == 0 && a == e && e == i && a > 0;
        if (uniform && unit_normals) return;
        // Cofactor matrix = det * inverse transpose; the det factor vanishes in the normalisation.
        const double cof[9] = {e * i - f * h, f * g - d * i, d * h - e * g, c * h - b * i, a * i - c * g,
                               b * g - a * h, b * f - c * e, c * d - a * f, a * e - b * d};
        for (auto& n : m.normals) {
            Vec3 v = to_double(n);
            if (!uniform) {
                // cof is row-major; a mirroring transform (det < 0) must not flip the normals.
                const double sign = a * cof[0] + b * cof[1] + c * cof[2] < 0 ? -1.0 : 1.0;
                for (int r = 0; r < 3; ++r)
                    v[r] = sign * (cof[3 * r] * n[0] + cof[3 * r + 1] * n[1] + cof[3 * r + 2] * n[2]);
            }
            const Vec3 u = normalized_or_zero(v);
            n = u == Vec3{0, 0, 0} ? Vec3f{0, 0, 1} : to_float(u);
        }
    }

private:
    MeshFile read_document() {
        if (!doc_.is_object() || !doc_.contains("asset")) fail("no 'asset' object");
        const std::string version = doc_["asset"].value("version", "");
        if (version.rfind("2.", 0) != 0) fail("asset.version '" + version + "' (only 2.x is read)");
        static const std::set<std::string> known = {"KHR_draco_mesh_compression", "EXT_meshopt_compression",
                                                    "KHR_mesh_quantization"};
        if (doc_.contains("extensionsRequired"))
            for (const json& e : doc_["extensionsRequired"])
                if (!known.count(e.get<std::string>()))
                    fail("requires extension " + e.get<std::string>() + ", which isokit does not read");
        MeshFile out;
        out.generator = doc_["asset"].value("generator", "");
        load_buffers();
        std::vector<std::size_t> roots;
        if (doc_.contains("scenes") && !doc_["scenes"].empty()) {
            const std::size_t s = doc_.contains("scene") ? index_of(doc_, "scene") : 0;
            const json& scene = array_item("scenes", s);
            if (scene.contains("nodes"))
                for (const json& n : scene["nodes"]) roots.push_back(index_value(n, "nodes"));
        } else if (doc_.contains("nodes")) {
            std::set<std::size_t> children;
            for (const json& n : doc_["nodes"])
                if (n.contains("children"))
                    for (const json& c : n["children"]) children.insert(index_value(c, "children"));
            for (std::size_t k = 0; k < doc_["nodes"].size(); ++k)
                if (!children.count(k)) roots.push_back(k);
        }
        for (std::size_t r : roots) visit(r, identity, identity, 0, out);
        for (std::size_t k = 0; k < out.mesh.positions.size(); ++k)
            for (int a = 0; a < 3; ++a)
                if (!std::isfinite(out.mesh.positions[k][a]) || !std::isfinite(out.mesh.normals[k][a]))
                    fail("vertex " + std::to_string(k) + " is not finite");
        // An empty isokit file says in its extras what it would have held.
        if (!seen_primitive_ && doc_["asset"].contains("extras") && doc_["asset"]["extras"].is_object())
            out.points = doc_["asset"]["extras"].value("kind", "") == "points";
        return out;
    }

    std::string path_;
    std::vector<char> file_;
    json doc_;
    bool glb_ = false, has_bin_ = false, seen_primitive_ = false;
    const std::uint8_t* bin_ = nullptr;
    std::size_t bin_size_ = 0;
    std::vector<std::vector<std::uint8_t>> buffers_;
    std::set<std::size_t> fallback_;
    std::map<std::size_t, std::vector<std::uint8_t>> decoded_;
};

}  // namespace

MeshFile read_gltf(const std::string& path) { return Reader(path).read(); }

MeshFilePart transformed(MeshFilePart part, const std::array<double, 16>& m) {
    Reader::transform(part.mesh, m, true);
    Reader::transform_tangents(part.tangents, m);
    return part;
}

}  // namespace isokit
