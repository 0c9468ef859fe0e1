// PlaneSource against the voxels it reads: the planes of a slab hold the file's values whichever
// way they came in (mapped for native, aligned voxels; read and byte-swapped otherwise), and the
// extraction streamed from each file gives the in-core bytes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/stream/plane_source.hpp"
#include "isokit/stream/stream_extract.hpp"
#include "isokit/surface/marching_cubes.hpp"

using namespace isokit;

namespace {

// A u16 volume whose every voxel differs from its neighbours (so a plane off by one shows), with
// a closed surface at 2000 (a ball).
Volume test_volume() {
    Volume v = make_volume({37, 29, 23}, VoxelType::u16);
    auto& d = std::get<std::vector<std::uint16_t>>(v.voxels);
    for (std::size_t k = 0; k < 23; ++k)
        for (std::size_t j = 0; j < 29; ++j)
            for (std::size_t i = 0; i < 37; ++i) {
                const double r2 = (i - 18.0) * (i - 18.0) + (j - 14.0) * (j - 14.0) + (k - 11.0) * (k - 11.0);
                const double f = 4000 - 20 * r2 + double((i * 7 + j * 13 + k * 29) % 17);
                d[v.index(i, j, k)] = std::uint16_t(std::clamp(f, 0.0, 65535.0));
            }
    return v;
}

// Writes v's voxels after `header` bytes of zeros, in `endian` byte order.
std::string write_raw(const Volume& v, const std::string& name, std::size_t header, Endian endian) {
    const std::string path = (std::filesystem::temp_directory_path() / name).string();
    std::ofstream out(path, std::ios::binary);
    const std::vector<char> zeros(header, 0);
    out.write(zeros.data(), std::streamsize(header));
    for (std::uint16_t x : std::get<std::vector<std::uint16_t>>(v.voxels)) {
        const unsigned char lo = x & 0xff, hi = x >> 8;
        const unsigned char b[2] = {endian == Endian::little ? lo : hi, endian == Endian::little ? hi : lo};
        out.write(reinterpret_cast<const char*>(b), 2);
    }
    return path;
}

RawOptions raw_of(const Volume& v, std::size_t header, Endian endian) {
    RawOptions o;
    o.dims = v.dims;
    o.type = VoxelType::u16;
    o.endian = endian;
    o.header_bytes = header;
    return o;
}

}  // namespace

TEST_CASE("plane source: mapped and read planes hold the file's voxels", "[stream]") {
    const Volume v = test_volume();
    const auto& ref = std::get<std::vector<std::uint16_t>>(v.voxels);
    const std::size_t plane = v.dims[0] * v.dims[1];
    struct Case {
        const char* name;
        std::size_t header;
        Endian endian;
        bool mapped;
    };
    for (const Case& c : {Case{"isokit-ps-aligned.raw", 64, Endian::little, true},
                          Case{"isokit-ps-odd.raw", 3, Endian::little, false},
                          Case{"isokit-ps-big.raw", 64, Endian::big, false}}) {
        INFO(c.name);
        const std::string path = write_raw(v, c.name, c.header, c.endian);
        PlaneSource source(path, raw_of(v, c.header, c.endian));
        Volume held;
        ZRange held_range;
        std::size_t new_planes = 0, all_planes = 0;
        for (ZRange r : {ZRange{0, 5}, ZRange{3, 11}, ZRange{11, 23}, ZRange{2, 4}}) {
            new_planes += r.size() - (held_range.size() > 0 && held_range.begin <= r.begin && held_range.end > r.begin
                                          ? std::min(held_range.end, r.end) - r.begin
                                          : 0);
            all_planes += r.size();
            held = source.read(r, std::move(held), held_range);
            held_range = r;
            REQUIRE(held.dims == Dims{v.dims[0], v.dims[1], r.size()});
            CHECK(bool(held.external) == c.mapped);
            const auto view = view_of<std::uint16_t>(held);
            CHECK(std::memcmp(view.data, ref.data() + r.begin * plane, r.size() * plane * 2) == 0);
        }
        // Mapped, a plane shared with the slab before counts once; read, it is read again when the
        // old buffer has no room for the new slab (never grown: that would hold two buffers).
        if (c.mapped) CHECK(source.bytes_read() == new_planes * plane * 2);
        CHECK(source.bytes_read() >= new_planes * plane * 2);
        CHECK(source.bytes_read() <= all_planes * plane * 2);
        held = Volume{};
        std::filesystem::remove(path);
    }
}

TEST_CASE("plane source: streamed from a mapped, a misaligned and a big-endian file, the in-core bytes", "[stream]") {
    const Volume v = test_volume();
    const GradientFilter filter = make_filter(parse_filter("goss:4:7"));
    const TriangleMesh ref = marching_cubes(v, 2000, GradientField(v, filter));
    REQUIRE(ref.triangle_count() > 500);
    for (auto [header, endian] : {std::pair{std::size_t(0), Endian::little}, std::pair{std::size_t(1), Endian::little},
                                  std::pair{std::size_t(0), Endian::big}}) {
        const std::string path = write_raw(v, "isokit-ps-stream.raw", header, endian);
        PlaneSource source(path, raw_of(v, header, endian));
        MeshSink sink;
        const StreamStats st = stream_extract(source, StreamJob{filter, 2000}, sink);
        INFO("header " << header << (endian == Endian::big ? " big-endian" : " little-endian") << ", " << st.slabs
                       << " slabs");
        CHECK(sink.mesh.positions == ref.positions);
        CHECK(sink.mesh.normals == ref.normals);
        CHECK(sink.mesh.indices == ref.indices);
        std::filesystem::remove(path);
    }
}
