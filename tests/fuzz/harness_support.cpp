#include "harness_support.hpp"

#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

namespace isokit::fuzz {

namespace {

// Data files that detached headers in the corpus point at ("data file: data.raw",
// "ElementDataFile = data.gz"): 4 KiB of varied bytes, and the same bytes gzip- and zlib-compressed.
std::vector<unsigned char> fixture_bytes() {
    std::vector<unsigned char> bytes(4096);
    std::uint32_t x = 12345;
    for (auto& b : bytes) {
        x = x * 1103515245u + 12345u;
        b = static_cast<unsigned char>(x >> 16);
    }
    return bytes;
}

std::vector<unsigned char> deflate_bytes(const std::vector<unsigned char>& in, int window_bits) {
    z_stream z{};
    if (deflateInit2(&z, 6, Z_DEFLATED, window_bits, 8, Z_DEFAULT_STRATEGY) != Z_OK) fail("deflateInit2");
    std::vector<unsigned char> out(deflateBound(&z, in.size()) + 32);
    z.next_in = const_cast<unsigned char*>(in.data());
    z.avail_in = static_cast<uInt>(in.size());
    z.next_out = out.data();
    z.avail_out = static_cast<uInt>(out.size());
    if (deflate(&z, Z_FINISH) != Z_STREAM_END) fail("deflate");
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

}  // namespace

Scratch::Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/isokit-fuzz-XXXXXX";
    if (!::mkdtemp(pattern.data())) fail("cannot create a scratch folder in " + pattern);
    dir_ = pattern;
    const auto raw = fixture_bytes();
    write("data.raw", raw.data(), raw.size());
    const auto gz = deflate_bytes(raw, 15 + 16);
    write("data.gz", gz.data(), gz.size());
    const auto zl = deflate_bytes(raw, 15);
    write("data.zlib", zl.data(), zl.size());
}

Scratch::~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
}

std::string Scratch::write(const std::string& name, const void* data, std::size_t size) const {
    const std::string path = dir_ + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) fail("cannot write " + path);
    if (size && std::fwrite(data, 1, size, f) != size) fail("short write to " + path);
    std::fclose(f);
    return path;
}

void Scratch::remove(const std::string& name) const {
    std::error_code ec;
    std::filesystem::remove(dir_ + "/" + name, ec);
}

Scratch& scratch() {
    static Scratch folder;
    return folder;
}

void check_volume(const Volume& v) {
    for (std::size_t a = 0; a < 3; ++a) {
        if (v.dims[a] < 1) fail("volume with a zero dimension");
        if (!(std::isfinite(v.spacing[a]) && v.spacing[a] > 0)) fail("volume with non-positive or non-finite spacing");
        if (!std::isfinite(v.origin[a])) fail("volume with a non-finite origin");
    }
    // Readers hand out volumes over their own buffer or a mapping of the file (Volume::external),
    // samples own a vector.
    const std::size_t stored =
        v.external ? v.voxel_count() : std::visit([](const auto& vec) { return vec.size(); }, v.voxels);
    if (stored != v.dims[0] * v.dims[1] * v.dims[2]) fail("voxel storage does not match the dims");
    if (stored * type_size(v.type()) > max_bytes) fail("reader allocated beyond ReadOptions::max_bytes");
    if (!std::isfinite(v.scale) || !std::isfinite(v.offset)) fail("non-finite value scale/offset");
    try {
        const auto range = value_range(v, v.source);
        if (!(range[0] <= range[1])) fail("value_range min > max");
    } catch (const Error&) {
        // NaN/Inf voxels in a float volume: refused by value_range, which is the contract.
    }
}

}  // namespace isokit::fuzz
