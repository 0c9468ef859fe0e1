#include "isokit/stream/part_file.hpp"

#include <zlib.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>

#include "../io/input_file.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"

namespace isokit {

namespace {

constexpr std::size_t kVertexRecord = 24, kIndexRecord = 12;
constexpr std::size_t kChunkRecords = std::size_t(1) << 16;
constexpr const char* kMagic = "isokit-part 1 ";

std::string hex8(std::uint32_t v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%08x", v);
    return buf;
}

std::uint32_t crc_of(std::uint32_t crc, const void* data, std::size_t n) {
    const auto* p = static_cast<const Bytef*>(data);
    while (n > 0) {  // zlib's crc32 takes a uInt length
        const uInt step = uInt(std::min<std::size_t>(n, 1u << 30));
        crc = std::uint32_t(crc32(crc, p, step));
        p += step;
        n -= step;
    }
    return crc;
}

void put32(unsigned char* out, std::uint32_t v) {
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
    std::memcpy(out, &v, 4);
}
std::uint32_t get32(const unsigned char* in) {
    std::uint32_t v;
    std::memcpy(&v, in, 4);
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
    return v;
}

// The header bytes: the first line and the JSON. Checksums as fixed-width hex, so that the header
// written before the data (zeros) and after it (the real sums) have the same length.
std::string header_bytes(const PartHeader& h) {
    nlohmann::ordered_json j;
    j["block"] = h.block;
    j["blocks"] = h.blocks;
    j["cells"] = {h.cells.begin, h.cells.end};
    j["vertices"] = h.vertices;
    j["triangles"] = h.triangles;
    j["params_hash"] = std::to_string(h.params_hash);
    j["vertex_crc32"] = hex8(h.vertex_crc);
    j["index_crc32"] = hex8(h.index_crc);
    j["params"] = h.params;
    const std::string text = j.dump();
    return kMagic + std::to_string(text.size()) + " " + hex8(crc_of(0, text.data(), text.size())) + "\n" + text;
}

std::uint32_t parse_hex8(const std::string& s, const std::string& what) {
    if (s.size() != 8 || s.find_first_not_of("0123456789abcdef") != std::string::npos)
        throw Error(what + " is not 8 hex digits");
    return std::uint32_t(std::stoul(s, nullptr, 16));
}

// Reads the header; `data_at` receives the offset of the first vertex record.
PartHeader parse_header(io::InputFile& file, std::uint64_t& data_at) {
    const std::string& path = file.where();
    char line[64] = {};
    const std::size_t got = file.read_some(line, sizeof line);
    const std::size_t magic = std::strlen(kMagic);
    if (got < magic || std::memcmp(line, kMagic, magic) != 0)
        throw Error(path + ": not an isokit part file (no 'isokit-part 1' line)");
    const char* nl = static_cast<const char*>(std::memchr(line, '\n', got));
    if (!nl) throw Error(path + ": part header line is malformed");
    const std::string first(line + magic, std::size_t(nl - (line + magic)));
    const auto space = first.find(' ');
    std::uint64_t length = 0;
    std::uint32_t crc = 0;
    try {
        if (space == std::string::npos) throw Error("");
        length = std::stoull(first.substr(0, space));
        crc = parse_hex8(first.substr(space + 1), "crc");
    } catch (const std::exception&) {
        throw Error(path + ": part header line is malformed");
    }
    const std::uint64_t json_at = std::uint64_t(nl - line) + 1;
    if (length > (std::uint64_t(1) << 24) || json_at + length > file.size())
        throw Error(path + ": part file is truncated inside its header");
    std::string text(length, '\0');
    file.seek(json_at);
    file.read_exact(text.data(), text.size(), "part header");
    if (crc_of(0, text.data(), text.size()) != crc)
        throw Error(path + ": part header is corrupt (its checksum does not match)");
    PartHeader h;
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        h.block = j.at("block").get<std::size_t>();
        h.blocks = j.at("blocks").get<std::size_t>();
        h.cells = {j.at("cells").at(0).get<std::size_t>(), j.at("cells").at(1).get<std::size_t>()};
        h.vertices = j.at("vertices").get<std::uint64_t>();
        h.triangles = j.at("triangles").get<std::uint64_t>();
        h.params = j.at("params").get<std::string>();
        h.params_hash = std::stoull(j.at("params_hash").get<std::string>());
        h.vertex_crc = parse_hex8(j.at("vertex_crc32").get<std::string>(), "vertex_crc32");
        h.index_crc = parse_hex8(j.at("index_crc32").get<std::string>(), "index_crc32");
    } catch (const std::exception& e) {
        throw Error(path + ": part header is malformed: " + e.what());
    }
    if (params_hash(h.params) != h.params_hash) throw Error(path + ": part header's params_hash does not match params");
    if (h.blocks == 0 || h.block >= h.blocks || h.cells.begin >= h.cells.end)
        throw Error(path + ": part header has an impossible block " + std::to_string(h.block) + " of " +
                    std::to_string(h.blocks));
    data_at = json_at + length;
    const std::uint64_t want = data_at + h.vertices * kVertexRecord + h.triangles * kIndexRecord;
    if (file.size() != want)
        throw Error(path + ": part file holds " + std::to_string(file.size()) + " bytes, its header promises " +
                    std::to_string(want) + (file.size() < want ? " (truncated)" : " (bytes appended)"));
    return h;
}

}  // namespace

std::string part_file_name(std::size_t block, std::size_t blocks) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "part-%05zu-of-%05zu.isopart", block, blocks);
    return buf;
}

std::uint64_t params_hash(const std::string& text) {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    return h;
}

struct PartSink::File {
    explicit File(std::string path) : file(std::move(path)) {}
    AtomicFile file;
    std::uint64_t vertex_at = 0, index_at = 0;
    std::vector<unsigned char> buffer;
};

PartSink::PartSink(std::string path, PartHeader header) : path_(std::move(path)), header_(std::move(header)) {
    header_.params_hash = params_hash(header_.params);
}
PartSink::~PartSink() = default;

void PartSink::begin(std::uint64_t vertices, std::uint64_t triangles) {
    header_.vertices = vertices;
    header_.triangles = triangles;
    header_.vertex_crc = header_.index_crc = 0;
    file_ = std::make_unique<File>(path_);
    const std::string h = header_bytes(header_);
    file_->file.write(h);
    file_->vertex_at = h.size();
    file_->index_at = h.size() + vertices * kVertexRecord;
}

void PartSink::slab(const TriangleMesh& mesh, std::uint64_t base_vertex, std::uint64_t base_triangle) {
    if (!file_) throw Error(path_ + ": slab before the header");
    auto& buf = file_->buffer;
    buf.resize(mesh.positions.size() * kVertexRecord);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        unsigned char* rec = buf.data() + i * kVertexRecord;
        for (int a = 0; a < 3; ++a) put32(rec + 4 * a, std::bit_cast<std::uint32_t>(mesh.positions[i][a]));
        for (int a = 0; a < 3; ++a) put32(rec + 12 + 4 * a, std::bit_cast<std::uint32_t>(mesh.normals[i][a]));
    }
    // Slabs arrive in order, so the running checksums cover the records in file order.
    header_.vertex_crc = crc_of(header_.vertex_crc, buf.data(), buf.size());
    file_->file.write_at(file_->vertex_at + base_vertex * kVertexRecord, buf.data(), buf.size());
    buf.resize(mesh.indices.size() * 4);
    for (std::size_t k = 0; k < mesh.indices.size(); ++k)
        put32(buf.data() + 4 * k, std::uint32_t(mesh.indices[k] + base_vertex));
    header_.index_crc = crc_of(header_.index_crc, buf.data(), buf.size());
    file_->file.write_at(file_->index_at + base_triangle * kIndexRecord, buf.data(), buf.size());
    buf.clear();
    buf.shrink_to_fit();
}

void PartSink::finish() {
    if (!file_) throw Error(path_ + ": finished before the header");
    const std::string h = header_bytes(header_);
    file_->file.write_at(0, h.data(), h.size());
    file_->file.commit();
}

PartHeader read_part_header(const std::string& path) {
    io::InputFile file(path);
    std::uint64_t data_at = 0;
    return parse_header(file, data_at);
}

MergePlan plan_merge(const std::string& dir) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw Error(dir + ": parts folder does not exist");
    std::vector<std::string> found;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
        if (e.path().extension() == ".isopart") found.push_back(e.path().string());
    if (ec) throw Error(dir + ": cannot list the parts folder: " + ec.message());
    if (found.empty()) throw Error(dir + ": holds no part files (*.isopart)");
    std::sort(found.begin(), found.end());
    std::map<std::size_t, std::pair<std::string, PartHeader>> by_block;
    const PartHeader* first = nullptr;
    std::string first_file;
    for (const std::string& f : found) {
        PartHeader h = read_part_header(f);
        if (!first) {
            first_file = f;
        } else {
            if (h.blocks != first->blocks)
                throw Error(f + ": part of " + std::to_string(h.blocks) + " blocks, but " + first_file + " is of " +
                            std::to_string(first->blocks) + "; the folder mixes two runs");
            if (h.params_hash != first->params_hash)
                throw Error(f + ": made with other parameters than " + first_file +
                            " (volume, iso, filter or frame differ); re-run it or remove it");
        }
        const auto [it, inserted] = by_block.emplace(h.block, std::make_pair(f, h));
        if (!inserted)
            throw Error(f + ": block " + std::to_string(h.block) + " again (also in " + it->second.first + ")");
        if (!first) first = &it->second.second;
    }
    MergePlan plan;
    std::size_t next_cell = 0;
    for (std::size_t b = 0; b < first->blocks; ++b) {
        const auto it = by_block.find(b);
        if (it == by_block.end())
            throw Error(dir + ": " + part_file_name(b, first->blocks) + " (block " + std::to_string(b) + " of " +
                        std::to_string(first->blocks) + ") is missing; run that block again");
        const PartHeader& h = it->second.second;
        if (h.cells.begin != next_cell)
            throw Error(it->second.first + ": cell rows " + std::to_string(h.cells.begin) + ".." +
                        std::to_string(h.cells.end) + " do not follow the previous block's (ending at " +
                        std::to_string(next_cell) + ")");
        next_cell = h.cells.end;
        plan.files.push_back(it->second.first);
        plan.headers.push_back(h);
        plan.vertices += h.vertices;
        plan.triangles += h.triangles;
    }
    if (plan.vertices > std::numeric_limits<std::uint32_t>::max())
        throw Error(dir + ": the parts hold " + std::to_string(plan.vertices) +
                    " vertices, more than 32-bit indices can address");
    return plan;
}

void merge_parts(const MergePlan& plan, SlabSink& sink) {
    sink.begin(plan.vertices, plan.triangles);
    std::uint64_t base_v = 0, base_t = 0;
    std::vector<unsigned char> buf;
    for (std::size_t p = 0; p < plan.files.size(); ++p) {
        io::InputFile file(plan.files[p]);
        std::uint64_t data_at = 0;
        const PartHeader h = parse_header(file, data_at);
        if (h.params_hash != plan.headers[p].params_hash || h.vertices != plan.headers[p].vertices)
            throw Error(plan.files[p] + ": changed while merging");
        file.seek(data_at);
        std::uint32_t crc = 0;
        for (std::uint64_t done = 0; done < h.vertices;) {
            const std::size_t n = std::size_t(std::min<std::uint64_t>(kChunkRecords, h.vertices - done));
            buf.resize(n * kVertexRecord);
            file.read_exact(buf.data(), buf.size(), "vertex records");
            crc = crc_of(crc, buf.data(), buf.size());
            TriangleMesh chunk;
            chunk.positions.resize(n);
            chunk.normals.resize(n);
            for (std::size_t i = 0; i < n; ++i)
                for (int a = 0; a < 3; ++a) {
                    chunk.positions[i][a] = std::bit_cast<float>(get32(buf.data() + i * kVertexRecord + 4 * a));
                    chunk.normals[i][a] = std::bit_cast<float>(get32(buf.data() + i * kVertexRecord + 12 + 4 * a));
                }
            sink.slab(chunk, base_v + done, base_t);
            done += n;
        }
        if (crc != h.vertex_crc) throw Error(plan.files[p] + ": vertex data is corrupt (checksum mismatch)");
        crc = 0;
        const std::uint64_t next_base = base_v + h.vertices;
        for (std::uint64_t done = 0; done < h.triangles;) {
            const std::size_t n = std::size_t(std::min<std::uint64_t>(kChunkRecords, h.triangles - done));
            buf.resize(n * kIndexRecord);
            file.read_exact(buf.data(), buf.size(), "triangle records");
            crc = crc_of(crc, buf.data(), buf.size());
            TriangleMesh chunk;
            chunk.indices.resize(3 * n);
            for (std::size_t k = 0; k < 3 * n; ++k) {
                const std::uint32_t rel = get32(buf.data() + 4 * k);
                if (base_v + rel >= plan.vertices)
                    throw Error(plan.files[p] + ": triangle data is corrupt (index " + std::to_string(rel) +
                                " points past the merged " + std::to_string(plan.vertices) + " vertices)");
                chunk.indices[k] = rel;
            }
            sink.slab(chunk, base_v, base_t + done);
            done += n;
        }
        if (crc != h.index_crc) throw Error(plan.files[p] + ": triangle data is corrupt (checksum mismatch)");
        base_v = next_base;
        base_t += h.triangles;
    }
    sink.finish();
}

}  // namespace isokit
