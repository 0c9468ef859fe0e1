// A PLY reader general enough for files from other tools (any scalar types, either byte order,
// ASCII, polygons, extra elements), strict about everything that could make it read out of bounds.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "isokit/error.hpp"
#include "isokit/export/ply.hpp"
#include "read_whole_file.hpp"
#include "vertex_normals.hpp"

namespace isokit {

namespace {

enum class Scalar { i8, u8, i16, u16, i32, u32, f32, f64 };

std::size_t size_of(Scalar s) {
    switch (s) {
        case Scalar::i8: case Scalar::u8: return 1;
        case Scalar::i16: case Scalar::u16: return 2;
        case Scalar::i32: case Scalar::u32: case Scalar::f32: return 4;
        case Scalar::f64: return 8;
    }
    return 0;
}

bool parse_scalar(const std::string& t, Scalar& s) {
    static const std::pair<const char*, Scalar> names[] = {
        {"char", Scalar::i8},    {"int8", Scalar::i8},    {"uchar", Scalar::u8},    {"uint8", Scalar::u8},
        {"short", Scalar::i16},  {"int16", Scalar::i16},  {"ushort", Scalar::u16},  {"uint16", Scalar::u16},
        {"int", Scalar::i32},    {"int32", Scalar::i32},  {"uint", Scalar::u32},    {"uint32", Scalar::u32},
        {"float", Scalar::f32},  {"float32", Scalar::f32}, {"double", Scalar::f64}, {"float64", Scalar::f64}};
    for (const auto& [n, v] : names)
        if (t == n) { s = v; return true; }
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
    if (swap)
        for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (s) {
        case Scalar::i8: return static_cast<std::int8_t>(b[0]);
        case Scalar::u8: return b[0];
        case Scalar::i16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
        case Scalar::u16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
        case Scalar::i32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
        case Scalar::u32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
        case Scalar::f32: { float v; std::memcpy(&v, b, 4); return v; }
        case Scalar::f64: { double v; std::memcpy(&v, b, 8); return v; }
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
    bool swap() const { return (enc_ == Encoding::big) != (std::endian::native == std::endian::big); }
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

}  // namespace

MeshFile read_ply(const std::string& path) {
    const std::vector<char> data = read_whole_file(path);
    auto fail = [&](const std::string& what) -> void { throw Error(path + ": PLY: " + what); };

    // Header: lines up to end_header.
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
    if (!next_line(line) || line != "ply") fail("not a PLY file (no 'ply' magic line)");
    Encoding enc = Encoding::ascii;
    bool have_format = false;
    std::vector<Element> elements;
    MeshFile out;
    for (;;) {
        if (!next_line(line)) fail("the header has no end_header line");
        std::istringstream ls(line);
        std::string word;
        ls >> word;
        if (word == "end_header") break;
        if (word == "comment") {
            std::string key;
            ls >> key;
            if (key == "generator") {
                std::getline(ls >> std::ws, out.generator);
            }
            continue;
        }
        if (word == "obj_info" || word.empty()) continue;
        if (word == "format") {
            std::string f, v;
            ls >> f >> v;
            if (f == "ascii") enc = Encoding::ascii;
            else if (f == "binary_little_endian") enc = Encoding::little;
            else if (f == "binary_big_endian") enc = Encoding::big;
            else fail("unknown format '" + f + "'");
            if (v != "1.0") fail("unsupported format version '" + v + "'");
            have_format = true;
        } else if (word == "element") {
            Element e;
            std::string count;
            ls >> e.name >> count;
            const auto r = std::from_chars(count.data(), count.data() + count.size(), e.count);
            if (e.name.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size())
                fail("bad element line '" + line + "'");
            elements.push_back(e);
        } else if (word == "property") {
            if (elements.empty()) fail("property before any element: '" + line + "'");
            Property p;
            std::string t;
            ls >> t;
            if (t == "list") {
                std::string ct, it;
                ls >> ct >> it >> p.name;
                p.list = true;
                if (!parse_scalar(ct, p.count_type) || !parse_scalar(it, p.type) || p.name.empty() ||
                    p.count_type == Scalar::f32 || p.count_type == Scalar::f64)
                    fail("bad list property '" + line + "'");
            } else {
                ls >> p.name;
                if (!parse_scalar(t, p.type) || p.name.empty()) fail("bad property '" + line + "'");
            }
            elements.back().properties.push_back(p);
        } else {
            fail("unknown header line '" + line + "'");
        }
    }
    if (!have_format) fail("the header has no format line");

    Body body(path, data, pos, enc);
    bool have_faces = false;
    bool have_normals = false;
    for (const Element& e : elements) {
        // Refuse counts the file cannot hold before allocating for them.
        const std::size_t item = std::max<std::size_t>(1, min_item_bytes(e, enc));
        if (e.count > (body.remaining() + (enc == Encoding::ascii ? 1 : 0)) / item)
            fail("element '" + e.name + "' declares " + std::to_string(e.count) + " items but the file has only " +
                 std::to_string(body.remaining()) + " bytes left");
        if (e.name == "vertex") {
            int slot[6] = {-1, -1, -1, -1, -1, -1};
            const char* names[6] = {"x", "y", "z", "nx", "ny", "nz"};
            for (std::size_t k = 0; k < e.properties.size(); ++k)
                for (int s = 0; s < 6; ++s)
                    if (e.properties[k].name == names[s] && !e.properties[k].list) slot[s] = static_cast<int>(k);
            if (slot[0] < 0 || slot[1] < 0 || slot[2] < 0) fail("vertex element lacks x, y or z");
            have_normals = slot[3] >= 0 && slot[4] >= 0 && slot[5] >= 0;
            if (e.count > 0xFFFFFFFFull) fail("more vertices than u32 indices can address");
            out.mesh.positions.resize(e.count);
            out.mesh.normals.assign(have_normals ? e.count : 0, Vec3f{0, 0, 0});
            const bool fixed_records = body.binary() && std::none_of(e.properties.begin(), e.properties.end(),
                                                                     [](const Property& p) { return p.list; });
            if (fixed_records) {
                // Binary vertices without lists have one record size: decode the wanted fields at
                // their offsets (a 1M-vertex file must not cost a call per property).
                std::size_t record = 0, offset[6] = {0, 0, 0, 0, 0, 0};
                Scalar type[6] = {};
                for (std::size_t k = 0; k < e.properties.size(); ++k) {
                    for (int s = 0; s < 6; ++s)
                        if (slot[s] == static_cast<int>(k)) offset[s] = record, type[s] = e.properties[k].type;
                    record += size_of(e.properties[k].type);
                }
                const int fields = have_normals ? 6 : 3;
                const bool swap = body.swap();
                const char* base = body.take(record * e.count);  // the count check above bounds this
                for (std::uint64_t i = 0; i < e.count; ++i) {
                    const char* rec = base + i * record;
                    float v[6] = {0, 0, 0, 0, 0, 0};
                    for (int s = 0; s < fields; ++s) {
                        v[s] = static_cast<float>(decode(rec + offset[s], type[s], swap));
                        if (!std::isfinite(v[s])) fail("vertex " + std::to_string(i) + " is not finite");
                    }
                    out.mesh.positions[i] = {v[0], v[1], v[2]};
                    if (have_normals) out.mesh.normals[i] = {v[3], v[4], v[5]};
                }
                continue;
            }
            for (std::uint64_t i = 0; i < e.count; ++i) {
                double v[6] = {0, 0, 0, 0, 0, 0};
                for (std::size_t k = 0; k < e.properties.size(); ++k) {
                    const Property& p = e.properties[k];
                    double value = 0;
                    if (p.list) {
                        const std::uint64_t n = list_length(body.next(p.count_type), body, "vertex " + std::to_string(i));
                        for (std::uint64_t j = 0; j < n; ++j) body.next(p.type);
                        continue;
                    }
                    value = body.next(p.type);
                    for (int s = 0; s < 6; ++s)
                        if (slot[s] == static_cast<int>(k)) v[s] = value;
                }
                for (int s = 0; s < 6; ++s)
                    if (!std::isfinite(static_cast<float>(v[s]))) fail("vertex " + std::to_string(i) + " is not finite");
                out.mesh.positions[i] = {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
                if (have_normals)
                    out.mesh.normals[i] = {static_cast<float>(v[3]), static_cast<float>(v[4]), static_cast<float>(v[5])};
            }
        } else if (e.name == "face") {
            have_faces = true;
            int slot = -1;
            for (std::size_t k = 0; k < e.properties.size(); ++k)
                if (e.properties[k].list && (e.properties[k].name == "vertex_indices" || e.properties[k].name == "vertex_index"))
                    slot = static_cast<int>(k);
            if (slot < 0) fail("face element lacks a vertex_indices list");
            const Scalar it = e.properties[slot].type;
            if (it == Scalar::f32 || it == Scalar::f64) fail("vertex_indices must be integers");
            out.mesh.indices.reserve(std::min<std::uint64_t>(e.count, 1u << 26) * 3);
            const std::uint64_t nv = out.mesh.positions.size();
            if (body.binary() && e.properties.size() == 1) {
                // Only the index list (what isokit and most tools write): decode it directly.
                const Property& p = e.properties[0];
                const std::size_t cs = size_of(p.count_type), is = size_of(p.type);
                const bool swap = body.swap();
                for (std::uint64_t f = 0; f < e.count; ++f) {
                    const std::uint64_t n = list_length(decode(body.take(cs), p.count_type, swap), body, "face " + std::to_string(f));
                    if (n < 3) fail("face " + std::to_string(f) + " has " + std::to_string(n) + " vertices");
                    if (n > body.remaining() / is) fail("the file ends early (truncated data)");
                    const char* q = body.take(n * is);
                    std::uint32_t first = 0, prev = 0;
                    for (std::uint64_t j = 0; j < n; ++j) {
                        const double v = decode(q + j * is, p.type, swap);
                        if (!(v >= 0 && v < static_cast<double>(nv)))
                            fail("face " + std::to_string(f) + " refers to vertex " +
                                 number_text(v) + " of " + std::to_string(nv));
                        const auto id = static_cast<std::uint32_t>(v);
                        // Fan triangulation keeps a convex polygon's orientation.
                        if (j == 0) first = id;
                        else if (j >= 2) out.mesh.indices.insert(out.mesh.indices.end(), {first, prev, id});
                        prev = id;
                    }
                }
                continue;
            }
            std::vector<std::uint32_t> poly;
            for (std::uint64_t f = 0; f < e.count; ++f) {
                for (std::size_t k = 0; k < e.properties.size(); ++k) {
                    const Property& p = e.properties[k];
                    if (!p.list) { body.next(p.type); continue; }
                    const std::uint64_t n = list_length(body.next(p.count_type), body, "face " + std::to_string(f));
                    if (static_cast<int>(k) != slot) {
                        for (std::uint64_t j = 0; j < n; ++j) body.next(p.type);
                        continue;
                    }
                    if (n < 3) fail("face " + std::to_string(f) + " has " + std::to_string(n) + " vertices");
                    poly.clear();
                    for (std::uint64_t j = 0; j < n; ++j) {
                        const double v = body.next(p.type);
                        if (!(v >= 0 && v < static_cast<double>(out.mesh.positions.size())))
                            fail("face " + std::to_string(f) + " refers to vertex " + number_text(v) +
                                 " of " + std::to_string(out.mesh.positions.size()));
                        poly.push_back(static_cast<std::uint32_t>(v));
                    }
                    // Fan triangulation keeps a convex polygon's orientation.
                    for (std::size_t j = 1; j + 1 < poly.size(); ++j)
                        out.mesh.indices.insert(out.mesh.indices.end(), {poly[0], poly[j], poly[j + 1]});
                }
            }
        } else {
            for (std::uint64_t i = 0; i < e.count; ++i)
                for (const Property& p : e.properties) {
                    if (!p.list) { body.next(p.type); continue; }
                    const std::uint64_t n = list_length(body.next(p.count_type), body, "element '" + e.name + "'");
                    for (std::uint64_t j = 0; j < n; ++j) body.next(p.type);
                }
        }
    }
    out.points = !have_faces;
    if (!have_normals) {
        if (out.points && !out.mesh.positions.empty()) fail("a point cloud without normals (nx ny nz)");
        out.mesh.normals = area_weighted_normals(out.mesh.positions, out.mesh.indices);
    }
    return out;
}

}  // namespace isokit
