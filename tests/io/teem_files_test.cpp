// NRRD files written by teem (the format's reference implementation) read with the values isokit
// put in before teem re-encoded them (tests/io/fixtures/README.md).
#include <bit>

#include "io_test_support.hpp"

using namespace isokit;

namespace {
std::string fixture(const std::string& name) { return std::string(ISOKIT_SOURCE_DIR) + "/tests/io/fixtures/" + name; }

void check_geometry(const Volume& v, VoxelType type) {
    CHECK(v.type() == type);
    CHECK(v.dims == Dims{5, 4, 3});
    CHECK(v.spacing == Vec3{0.5, 1.25, 2.6});
    CHECK(v.origin == Vec3{-1, 2, 3.5});
}
}  // namespace

TEST_CASE("teem's gzip big-endian float NRRD", "[nrrd][teem]") {
    const Volume v = read_volume(fixture("teem_f32_gz_be.nrrd"));
    check_geometry(v, VoxelType::f32);
    const float* f = view_of<float>(v).data;
    for (std::size_t i = 0; i < v.voxel_count(); ++i) CHECK(f[i] == static_cast<float>(i) * 0.5f - 7);
}

TEST_CASE("teem's detached big-endian uint16 NRRD", "[nrrd][teem]") {
    const Volume v = read_volume(fixture("teem_u16.nhdr"));
    check_geometry(v, VoxelType::u16);
    const auto* bytes = static_cast<const unsigned char*>(v.data());
    for (std::size_t b = 0; b < v.byte_size(); ++b) {
        // isokit's native (little-endian) bytes of each value are back as they were written.
        const std::size_t value_byte = std::endian::native == std::endian::little ? b : (b ^ 1);
        CHECK(bytes[value_byte] == static_cast<unsigned char>(b * 37 + 11));
    }
}

TEST_CASE("teem's attached signed char NRRD without endian field", "[nrrd][teem]") {
    const Volume v = read_volume(fixture("teem_i8_attached.nrrd"));
    check_geometry(v, VoxelType::i8);
    const std::int8_t* c = view_of<std::int8_t>(v).data;
    for (std::size_t i = 0; i < v.voxel_count(); ++i)
        CHECK(static_cast<unsigned char>(c[i]) == static_cast<unsigned char>(i * 37 + 11));
}
