// write_nrrd then read_nrrd: every voxel byte, the geometry and the value map come back exactly.
#include <cmath>
#include <limits>

#include "io_test_support.hpp"

using namespace isokit;
using isokit::test::TempDir;

namespace {

// Values that catch byte-order, sign and truncation mistakes: the extremes, bit patterns with
// distinct bytes, and for floats NaN, infinities, -0 and subnormals.
template <class T>
void fill_pattern(Volume& v) {
    auto& vec = std::get<std::vector<T>>(v.voxels);
    using L = std::numeric_limits<T>;
    std::vector<T> special{L::min(), L::max(), L::lowest(), T(0), T(1)};
    if constexpr (std::is_floating_point_v<T>) {
        special.insert(special.end(), {L::quiet_NaN(), L::infinity(), -L::infinity(), T(-0.0), L::denorm_min(),
                                       T(3.14159265358979), T(-2.5e-7)});
    }
    for (std::size_t i = 0; i < vec.size(); ++i) {
        if (i < special.size()) {
            vec[i] = special[i];
        } else {
            // Distinct bytes in every position: a byte swap or shift cannot go unnoticed.
            std::uint64_t bits = 0x0123456789abcdefull * (i + 1) ^ (i << 7);
            std::memcpy(&vec[i], &bits, sizeof(T));  // NaN payloads included: they must survive too
        }
    }
}

Volume patterned(VoxelType type) {
    Volume v = make_volume({7, 5, 3}, type);
    v.spacing = {0.5, 1.25, 2.6000000000000001};
    v.origin = {-130.42699999999999, 0.1, 1e-300};
    switch (type) {
        case VoxelType::u8:
            fill_pattern<std::uint8_t>(v);
            break;
        case VoxelType::i8:
            fill_pattern<std::int8_t>(v);
            break;
        case VoxelType::u16:
            fill_pattern<std::uint16_t>(v);
            break;
        case VoxelType::i16:
            fill_pattern<std::int16_t>(v);
            break;
        case VoxelType::u32:
            fill_pattern<std::uint32_t>(v);
            break;
        case VoxelType::i32:
            fill_pattern<std::int32_t>(v);
            break;
        case VoxelType::f32:
            fill_pattern<float>(v);
            break;
        case VoxelType::f64:
            fill_pattern<double>(v);
            break;
    }
    return v;
}

}  // namespace

TEST_CASE("write_nrrd then read_nrrd is byte-exact for every voxel type, raw and gzip", "[nrrd][write]") {
    TempDir dir;
    for (int t = 0; t <= static_cast<int>(VoxelType::f64); ++t) {
        const auto type = static_cast<VoxelType>(t);
        for (bool gzip : {false, true}) {
            INFO("type " << type_name(type) << (gzip ? " gzip" : " raw"));
            const Volume v = patterned(type);
            const std::string path = dir.file(std::string(type_name(type)) + (gzip ? ".gz.nrrd" : ".nrrd"));
            write_nrrd(v, path, gzip);
            const Volume back = read_nrrd(path);
            CHECK(back.type() == type);
            CHECK(back.dims == v.dims);
            CHECK(back.spacing == v.spacing);
            CHECK(back.origin == v.origin);
            CHECK(back.scale == 1.0);
            CHECK(back.offset == 0.0);
            CHECK(back.source == path);
            REQUIRE(back.byte_size() == v.byte_size());
            CHECK(std::memcmp(back.data(), v.data(), v.byte_size()) == 0);
        }
    }
}

TEST_CASE("write_nrrd writes a header other tools read: LPS space directions, little endian", "[nrrd][write]") {
    TempDir dir;
    Volume v = make_volume({2, 3, 4}, VoxelType::i16);
    v.spacing = {1, 1, 2.5};
    v.origin = {-1, 2, 3};
    write_nrrd(v, dir.file("h.nrrd"));
    const std::string text = test::read_file(dir.file("h.nrrd"));
    const std::string header = text.substr(0, text.find("\n\n") + 2);
    CHECK(header.rfind("NRRD0004\n", 0) == 0);
    CHECK_THAT(header, Catch::Contains("type: int16\n"));
    CHECK_THAT(header, Catch::Contains("dimension: 3\n"));
    CHECK_THAT(header, Catch::Contains("space: left-posterior-superior\n"));
    CHECK_THAT(header, Catch::Contains("sizes: 2 3 4\n"));
    CHECK_THAT(header, Catch::Contains("space directions: (1,0,0) (0,1,0) (0,0,2.5)\n"));
    CHECK_THAT(header, Catch::Contains("space origin: (-1,2,3)\n"));
    CHECK_THAT(header, Catch::Contains("endian: little\n"));
    CHECK_THAT(header, Catch::Contains("encoding: raw\n"));
    CHECK(text.size() == header.size() + 2 * 3 * 4 * 2);
}

TEST_CASE("write_nrrd keeps the orientation, space and unit of a rotated, flipped volume", "[nrrd][write][world]") {
    TempDir dir;
    Volume v = make_volume({3, 4, 5}, VoxelType::u8);
    v.spacing = {0.5, 1.25, 2};
    v.origin = {10, -20, 30};
    const double c = std::cos(0.6), s = std::sin(0.6);
    v.directions = {{{c, -s, 0}, {s, c, 0}, {0, 0, -1}}};  // rotated about z, k flipped
    v.space = "RAS";
    v.unit = "mm";
    write_nrrd(v, dir.file("rot.nrrd"));
    const std::string text = test::read_file(dir.file("rot.nrrd"));
    CHECK_THAT(text, Catch::Contains("space: right-anterior-superior\n"));
    CHECK_THAT(text, Catch::Contains("space units: \"mm\" \"mm\" \"mm\"\n"));
    CHECK_THAT(text, Catch::Contains("(0,0,-2)"));
    const Volume r = read_nrrd(dir.file("rot.nrrd"));
    CHECK(r.space == "RAS");
    CHECK(r.unit == "mm");
    CHECK(r.origin == v.origin);
    for (int a = 0; a < 3; ++a) {
        CHECK(r.spacing[a] == Approx(v.spacing[a]).epsilon(1e-15));
        for (int w = 0; w < 3; ++w) CHECK(r.directions[w][a] == Approx(v.directions[w][a]).margin(1e-15));
    }
    // Every voxel keeps its world position.
    for (double k : {0.0, 4.0})
        for (double i : {0.0, 2.0}) {
            const Vec3 a = v.world(i, 3, k), b = r.world(i, 3, k);
            for (int w = 0; w < 3; ++w) CHECK(b[w] == Approx(a[w]).margin(1e-12));
        }
}

TEST_CASE("write_nrrd keeps a value map (scale, offset) and reads it back", "[nrrd][write]") {
    TempDir dir;
    Volume v = make_volume({3, 2, 1}, VoxelType::i16);
    v.scale = 0.1;
    v.offset = -1024.5;
    std::get<std::vector<std::int16_t>>(v.voxels) = {-3, -2, -1, 0, 1, 30000};
    write_nrrd(v, dir.file("scaled.nrrd"), true);
    const Volume back = read_nrrd(dir.file("scaled.nrrd"));
    CHECK(back.scale == 0.1);
    CHECK(back.offset == -1024.5);
    CHECK(back.value(2, 1, 0) == 0.1 * 30000 - 1024.5);
}

TEST_CASE("write_nrrd refuses bad volumes and leaves no file behind", "[nrrd][write]") {
    TempDir dir;
    Volume v = make_volume({2, 2, 2}, VoxelType::u8);
    v.spacing = {1, 0, 1};
    test::require_error([&] { write_nrrd(v, dir.file("bad.nrrd")); }, {"bad.nrrd", "spacing"});
    CHECK_FALSE(std::filesystem::exists(dir.file("bad.nrrd")));
    v.spacing = {1, 1, 1};
    test::require_error([&] { write_nrrd(v, dir.file("missing-folder/x.nrrd")); }, {"x.nrrd", "folder"});
    std::get<std::vector<std::uint8_t>>(v.voxels).resize(3);
    test::require_error([&] { write_nrrd(v, dir.file("short.nrrd")); }, {"short.nrrd", "voxels"});
    CHECK(std::distance(std::filesystem::directory_iterator(dir.file("")), {}) == 0);
}
