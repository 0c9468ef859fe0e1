// A PLY reader general enough for files from other tools (any scalar types, either byte order,
// ASCII, polygons, extra elements), strict about everything that could make it read out of bounds.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../io/byte_swap.hpp"
#include "../io/input_file.hpp"
#include "isokit/error.hpp"
#include "isokit/mesh.hpp"
#include "ply.hpp"

namespace isokit {

namespace {

enum class Scalar { i8, u8, i16, u16, i32, u32, f32, f64 };

std::size_t size_of(Scalar s) {
    switch (s) {
        case Scalar::i8:
        case Scalar::u8:
            return 1;
        case Scalar::i16:
        case Scalar::u16:
            return 2;
        case Scalar::i32:
        case Scalar::u32:
        case Scalar::f32:
            return 4;
        case Scalar::f64:
            return 8;
    }
    return 0;
}

bool parse_scalar(const std::string& t, Scalar& s) {
    static const std::pair<const char*, Scalar> names[] = {
        {"char", Scalar::i8},   {"int8", Scalar::i8},     {"uchar", Scalar::u8},   {"uint8", Scalar::u8},
        {"short", Scalar::i16}, {"int16", Scalar::i16},   {"ushort", Scalar::u16}, {"uint16", Scalar::u16},
        {"int", Scalar::i32},   {"int32", Scalar::i32},   {"uint", Scalar::u32},   {"uint32", Scalar::u32},
        {"float", Scalar::f32}, {"float32", Scalar::f32}, {"double", Scalar::f64}, {"float64", Scalar::f64}};
    for (const auto& [n, v] : names)
        if (t == n) {
            s = v;
            return true;
        }
    return false;
}

struct Property {
    std::string name;
    Scalar type = Scalar::f32;
    bool list = false;
    Scalar count_type = Scalar::u8;
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
};

enum class Encoding { ascii, little, big };

// One binary scalar at `p`, byte-swapped when the file's order is not the machine's.
double decode(const char* p, Scalar s, bool swap) {
    const std::size_t n = size_of(s);
    unsigned char b[8];
    std::memcpy(b, p, n);
    if (swap) io::swap_bytes(b, 1, n);
    switch (s) {
        case Scalar::i8:
            return static_cast<std::int8_t>(b[0]);
        case Scalar::u8:
            return b[0];
        case Scalar::i16: {
            std::int16_t v;
            std::memcpy(&v, b, 2);
            return v;
        }
        case Scalar::u16: {
            std::uint16_t v;
            std::memcpy(&v, b, 2);
            return v;
        }
        case Scalar::i32: {
            std::int32_t v;
            std::memcpy(&v, b, 4);
            return v;
        }
        case Scalar::u32: {
            std::uint32_t v;
            std::memcpy(&v, b, 4);
            return v;
        }
        case Scalar::f32: {
            float v;
            std::memcpy(&v, b, 4);
            return v;
        }
        case Scalar::f64: {
            double v;
            std::memcpy(&v, b, 8);
            return v;
        }
    }
    return 0;
}

// Reads values one at a time from the body, whatever the encoding.
class Body {
public:
    Body(const std::string& path, const std::vector<char>& data, std::size_t pos, Encoding enc)
        : path_(path), data_(data), pos_(pos), enc_(enc) {}

    double next(Scalar s) {
        if (enc_ == Encoding::ascii) return next_text(s);
        const std::size_t n = size_of(s);
        if (data_.size() - pos_ < n) fail("the file ends early (truncated data)");
        const double v = decode(data_.data() + pos_, s, swap());
        pos_ += n;
        return v;
    }

    bool binary() const { return enc_ != Encoding::ascii; }
    bool swap() const {
        return binary() && (enc_ == Encoding::big ? Endian::big : Endian::little) != io::native_endian();
    }
    // Binary only: the next `n` bytes, which the caller decodes itself; Error if the file is shorter.
    const char* take(std::size_t n) {
        if (data_.size() - pos_ < n) fail("the file ends early (truncated data)");
        const char* p = data_.data() + pos_;
        pos_ += n;
        return p;
    }
    std::size_t remaining() const { return data_.size() - pos_; }
    [[noreturn]] void fail(const std::string& what) const { throw Error(path_ + ": PLY: " + what); }

private:
    double next_text(Scalar s) {
        while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
        if (pos_ >= data_.size()) fail("the file ends early (truncated data)");
        const char* first = data_.data() + pos_;
        const char* last = data_.data() + data_.size();
        double v = 0;
        std::from_chars_result r;
        if (s == Scalar::f32) {
            float f = 0;  // parse as float so that ASCII round trips are bit-exact
            r = std::from_chars(first, last, f);
            v = f;
        } else {
            r = std::from_chars(first, last, v);
        }
        if (r.ec != std::errc() || (r.ptr < last && !std::isspace(static_cast<unsigned char>(*r.ptr))))
            fail("bad number '" + std::string(first, std::min<std::size_t>(20, last - first)) + "'");
        pos_ = r.ptr - data_.data();
        return v;
    }

    const std::string& path_;
    const std::vector<char>& data_;
    std::size_t pos_;
    Encoding enc_;
};

// A value from the file as text for a message, whatever its size (1e124 or NaN included).
std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

// A list length read from the file, checked before it drives a loop: whole, not negative, and
// no more items than the bytes left could hold (ASCII lengths are parsed as numbers of any size).
std::uint64_t list_length(double c, const Body& body, const std::string& where) {
    if (!(c >= 0) || std::floor(c) != c || c > static_cast<double>(body.remaining()))
        body.fail("bad list length " + std::to_string(c) + " in " + where);
    return static_cast<std::uint64_t>(c);
}

std::size_t min_item_bytes(const Element& e, Encoding enc) {
    std::size_t n = 0;
    for (const auto& p : e.properties) n += enc == Encoding::ascii ? 2 : size_of(p.list ? p.count_type : p.type);
    return n;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw Error(path + ": PLY: " + what); }

struct Header {
    Encoding encoding = Encoding::ascii;
    std::vector<Element> elements;
    std::string generator;  // the "comment generator ..." line, if any
    std::size_t body = 0;   // offset of the first byte after end_header
};

// The header: lines from the "ply" magic up to end_header.
Header read_header(const std::string& path, const std::vector<char>& data) {
    Header h;
    std::size_t pos = 0;
    auto next_line = [&](std::string& line) {
        const std::size_t end = std::find(data.begin() + pos, data.end(), '\n') - data.begin();
        if (end >= data.size()) return false;
        line.assign(data.data() + pos, end - pos);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        pos = end + 1;
        return true;
    };
    std::string line;
    if (!next_line(line) || line != "ply") fail(path, "not a PLY file (no 'ply' magic line)");
    bool have_format = false;
    for (;;) {
        if (!next_line(line)) fail(path, "the header has no end_header line");
        std::istringstream ls(line);
        std::string word;
        ls >> word;
        if (word == "end_header") break;
        if (word == "comment") {
            std::string key;
            ls >> key;
            if (key == "generator") std::getline(ls >> std::ws, h.generator);
            continue;
        }
        if (word == "obj_info" || word.empty()) continue;
        if (word == "format") {
            std::string f, v;
            ls >> f >> v;
            if (f == "ascii") h.encoding = Encoding::ascii;
            else if (f == "binary_little_endian") h.encoding = Encoding::little;
            else if (f == "binary_big_endian") h.encoding = Encoding::big;
            else fail(path, "unknown format '" + f + "'");
            if (v != "1.0") fail(path, "unsupported format version '" + v + "'");
            have_format = true;
        } else if (word == "element") {
            Element e;
            std::string count;
            ls >> e.name >> count;
            const auto r = std::from_chars(count.data(), count.data() + count.size(), e.count);
            if (e.name.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size())
                fail(path, "bad element line '" + line + "'");
            h.elements.push_back(e);
        } else if (word == "property") {
            if (h.elements.empty()) fail(path, "property before any element: '" + line + "'");
            Property p;
            std::string t;
            ls >> t;
            if (t == "list") {
                std::string ct, it;
                ls >> ct >> it >> p.name;
                p.list = true;
                if (!parse_scalar(ct, p.count_type) || !parse_scalar(it, p.type) || p.name.empty() ||
                    p.count_type == Scalar::f32 || p.count_type == Scalar::f64)
                    fail(path, "bad list property '" + line + "'");
            } else {
                ls >> p.name;
                if (!parse_scalar(t, p.type) || p.name.empty()) fail(path, "bad property '" + line + "'");
            }
            h.elements.back().properties.push_back(p);
        } else {
            fail(path, "unknown header line '" + line + "'");
        }
    }
    if (!have_format) fail(path, "the header has no format line");
    h.body = pos;
    return h;
}

// Refuses counts the file cannot hold before anything is allocated for them.
void check_count(const Element& e, const Body& body, Encoding enc) {
    const std::size_t item = std::max<std::size_t>(1, min_item_bytes(e, enc));
    if (e.count > (body.remaining() + (enc == Encoding::ascii ? 1 : 0)) / item)
        body.fail("element '" + e.name + "' declares " + std::to_string(e.count) + " items but the file has only " +
                  std::to_string(body.remaining()) + " bytes left");
}

// Skips one item's properties (lists included).
void skip_item(const Element& e, Body& body, const std::string& where) {
    for (const Property& p : e.properties) {
        if (!p.list) {
            body.next(p.type);
            continue;
        }
        const std::uint64_t n = list_length(body.next(p.count_type), body, where);
        for (std::uint64_t j = 0; j < n; ++j) body.next(p.type);
    }
}

// Where x y z nx ny nz sit among the vertex properties (-1: absent).
struct VertexSlots {
    int slot[6] = {-1, -1, -1, -1, -1, -1};
    bool normals() const { return slot[3] >= 0 && slot[4] >= 0 && slot[5] >= 0; }
};

// Binary vertices without lists have one record size: decode the wanted fields at their offsets
// (a 1M-vertex file must not cost a call per property).
void read_vertex_records(const Element& e, const VertexSlots& vs, Body& body, TriangleMesh& mesh) {
    std::size_t record = 0, offset[6] = {0, 0, 0, 0, 0, 0};
    Scalar type[6] = {};
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
        for (int s = 0; s < 6; ++s)
            if (vs.slot[s] == static_cast<int>(k)) offset[s] = record, type[s] = e.properties[k].type;
        record += size_of(e.properties[k].type);
    }
    const bool normals = vs.normals();
    const int fields = normals ? 6 : 3;
    const bool swap = body.swap();
    const char* base = body.take(record * e.count);  // check_count bounds this
    for (std::uint64_t i = 0; i < e.count; ++i) {
        const char* rec = base + i * record;
        float v[6] = {0, 0, 0, 0, 0, 0};
        for (int s = 0; s < fields; ++s) {
            v[s] = static_cast<float>(decode(rec + offset[s], type[s], swap));
            if (!std::isfinite(v[s])) body.fail("vertex " + std::to_string(i) + " is not finite");
        }
        mesh.positions[i] = {v[0], v[1], v[2]};
        if (normals) mesh.normals[i] = {v[3], v[4], v[5]};
    }
}

// Any vertex layout, one value at a time (ASCII, or binary with list properties).
void read_vertex_values(const Element& e, const VertexSlots& vs, Body& body, TriangleMesh& mesh) {
    for (std::uint64_t i = 0; i < e.count; ++i) {
        double v[6] = {0, 0, 0, 0, 0, 0};
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
            const Property& p = e.properties[k];
            if (p.list) {
                const std::uint64_t n = list_length(body.next(p.count_type), body, "vertex " + std::to_string(i));
                for (std::uint64_t j = 0; j < n; ++j) body.next(p.type);
                continue;
            }
            const double value = body.next(p.type);
            for (int s = 0; s < 6; ++s)
                if (vs.slot[s] == static_cast<int>(k)) v[s] = value;
        }
        for (int s = 0; s < 6; ++s)
            if (!std::isfinite(static_cast<float>(v[s]))) body.fail("vertex " + std::to_string(i) + " is not finite");
        mesh.positions[i] = {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
        if (vs.normals())
            mesh.normals[i] = {static_cast<float>(v[3]), static_cast<float>(v[4]), static_cast<float>(v[5])};
    }
}

// The vertex element: positions, and normals when it has all of nx ny nz. Returns whether it had.
bool read_vertices(const Element& e, Body& body, TriangleMesh& mesh) {
    VertexSlots vs;
    const char* names[6] = {"x", "y", "z", "nx", "ny", "nz"};
    for (std::size_t k = 0; k < e.properties.size(); ++k)
        for (int s = 0; s < 6; ++s)
            if (e.properties[k].name == names[s] && !e.properties[k].list) vs.slot[s] = static_cast<int>(k);
    if (vs.slot[0] < 0 || vs.slot[1] < 0 || vs.slot[2] < 0) body.fail("vertex element lacks x, y or z");
    if (e.count > 0xFFFFFFFFull) body.fail("more vertices than u32 indices can address");
    mesh.positions.resize(e.count);
    mesh.normals.assign(vs.normals() ? e.count : 0, Vec3f{0, 0, 0});
    const bool fixed_records = body.binary() && std::none_of(e.properties.begin(), e.properties.end(),
                                                             [](const Property& p) { return p.list; });
    if (fixed_records) read_vertex_records(e, vs, body, mesh);
    else read_vertex_values(e, vs, body, mesh);
    return vs.normals();
}

// Appends the fan triangulation of one polygon (it keeps a convex polygon's orientation).
void add_fan(const std::vector<std::uint32_t>& poly, std::vector<std::uint32_t>& indices) {
    for (std::size_t j = 1; j + 1 < poly.size(); ++j) indices.insert(indices.end(), {poly[0], poly[j], poly[j + 1]});
}

// A vertex index read from the file, checked against the vertex count.
std::uint32_t vertex_index(double v, std::uint64_t vertices, std::uint64_t face, const Body& body) {
    if (!(v >= 0 && v < static_cast<double>(vertices)))
        body.fail("face " + std::to_string(face) + " refers to vertex " + number_text(v) + " of " +
                  std::to_string(vertices));
    return static_cast<std::uint32_t>(v);
}

// Binary faces holding only the index list (what isokit and most tools write): decoded directly.
void read_index_lists(const Element& e, Body& body, TriangleMesh& mesh, std::vector<std::uint32_t>& poly) {
    const Property& p = e.properties[0];
    const std::size_t cs = size_of(p.count_type), is = size_of(p.type);
    const bool swap = body.swap();
    const std::uint64_t nv = mesh.positions.size();
    for (std::uint64_t f = 0; f < e.count; ++f) {
        const std::uint64_t n =
            list_length(decode(body.take(cs), p.count_type, swap), body, "face " + std::to_string(f));
        if (n < 3) body.fail("face " + std::to_string(f) + " has " + std::to_string(n) + " vertices");
        if (n > body.remaining() / is) body.fail("the file ends early (truncated data)");
        const char* q = body.take(n * is);
        poly.clear();
        for (std::uint64_t j = 0; j < n; ++j)
            poly.push_back(vertex_index(decode(q + j * is, p.type, swap), nv, f, body));
        add_fan(poly, mesh.indices);
    }
}

// Any face layout, one value at a time; properties other than the index list are skipped.
void read_face_values(const Element& e, std::size_t slot, Body& body, TriangleMesh& mesh,
                      std::vector<std::uint32_t>& poly) {
    const std::uint64_t nv = mesh.positions.size();
    for (std::uint64_t f = 0; f < e.count; ++f) {
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
            const Property& p = e.properties[k];
            if (!p.list) {
                body.next(p.type);
                continue;
            }
            const std::uint64_t n = list_length(body.next(p.count_type), body, "face " + std::to_string(f));
            if (k != slot) {
                for (std::uint64_t j = 0; j < n; ++j) body.next(p.type);
                continue;
            }
            if (n < 3) body.fail("face " + std::to_string(f) + " has " + std::to_string(n) + " vertices");
            poly.clear();
            for (std::uint64_t j = 0; j < n; ++j) poly.push_back(vertex_index(body.next(p.type), nv, f, body));
            add_fan(poly, mesh.indices);
        }
    }
}

// The face element: polygons fan-triangulated into mesh.indices.
void read_faces(const Element& e, Body& body, TriangleMesh& mesh) {
    int slot = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k)
        if (e.properties[k].list &&
            (e.properties[k].name == "vertex_indices" || e.properties[k].name == "vertex_index"))
            slot = static_cast<int>(k);
    if (slot < 0) body.fail("face element lacks a vertex_indices list");
    const Scalar it = e.properties[static_cast<std::size_t>(slot)].type;
    if (it == Scalar::f32 || it == Scalar::f64) body.fail("vertex_indices must be integers");
    mesh.indices.reserve(std::min<std::uint64_t>(e.count, 1u << 26) * 3);
    std::vector<std::uint32_t> poly;
    if (body.binary() && e.properties.size() == 1) read_index_lists(e, body, mesh, poly);
    else read_face_values(e, static_cast<std::size_t>(slot), body, mesh, poly);
}

}  // namespace

MeshFile read_ply(const std::string& path) {
    const std::vector<char> data = io::read_whole_file(path);
    const Header header = read_header(path, data);
    MeshFile out;
    out.generator = header.generator;
    Body body(path, data, header.body, header.encoding);
    bool have_faces = false, have_normals = false;
    for (const Element& e : header.elements) {
        check_count(e, body, header.encoding);
        if (e.name == "vertex") {
            have_normals = read_vertices(e, body, out.mesh);
        } else if (e.name == "face") {
            have_faces = true;
            read_faces(e, body, out.mesh);
        } else {
            for (std::uint64_t i = 0; i < e.count; ++i) skip_item(e, body, "element '" + e.name + "'");
        }
    }
    out.points = !have_faces;
    if (!have_normals) {
        if (out.points && !out.mesh.positions.empty()) fail(path, "a point cloud without normals (nx ny nz)");
        out.mesh.normals = area_weighted_normals(out.mesh.positions, out.mesh.indices);
    }
    return out;
}

}  // namespace isokit
