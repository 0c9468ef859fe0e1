// The real volumes in samples/data read with the dims, type, spacing and value range their
// provenance (samples/data/README.md) records.
#include <cmath>

#include "io_test_support.hpp"

using namespace isokit;
using isokit::test::sample;

namespace {
void check_volume(const Volume& v, Dims dims, VoxelType type, Vec3 spacing, double lo, double hi) {
    CHECK(v.dims == dims);
    CHECK(v.type() == type);
    for (int a = 0; a < 3; ++a) CHECK(v.spacing[a] == Approx(spacing[a]).epsilon(1e-12));
    const auto range = value_range(v);
    CHECK(range[0] == lo);
    CHECK(range[1] == hi);
}
}  // namespace

TEST_CASE("nucleon.nrrd: NRRD0001 detached header with datafile ./nucleon.raw", "[samples][nrrd]") {
    const Volume v = read_volume(sample("nucleon.nrrd"));
    check_volume(v, {41, 41, 41}, VoxelType::u8, {1, 1, 1}, 0, 249);
    CHECK(v.source == sample("nucleon.nrrd"));
    RawOptions raw;
    raw.dims = {41, 41, 41};
    const Volume r = read_raw(sample("nucleon.raw"), raw);
    CHECK(std::memcmp(r.data(), v.data(), v.byte_size()) == 0);
}

TEST_CASE("walnut.nhdr: uint16 little endian, isotropic 0.015625", "[samples][nrrd]") {
    const Volume v = read_volume(sample("walnut.nhdr"));
    check_volume(v, {128, 96, 114}, VoxelType::u16, {0.015625, 0.015625, 0.015625}, 0, 22526);
}

TEST_CASE("BaselineVolume.nrrd: attached gzip int16 with space directions and origin", "[samples][nrrd]") {
    const Volume v = read_volume(sample("BaselineVolume.nrrd"));
    check_volume(v, {256, 256, 51}, VoxelType::i16, {1, 1, 2.6}, 0, 18197);
    CHECK(is_identity(v.directions));
    CHECK(v.space == "LPS");
    CHECK(v.origin[0] == Approx(-130.427));
    CHECK(v.origin[1] == Approx(-153.278));
    CHECK(v.origin[2] == Approx(-6.25879));
}

TEST_CASE("MRbrain.nhdr: uint16 big endian 256x256x109, spacing 1 1 2", "[samples][nrrd]") {
    const Volume v = read_volume(sample("MRbrain.nhdr"));
    check_volume(v, {256, 256, 109}, VoxelType::u16, {1, 1, 2}, 1026, 5119);
    // The same file as a raw read, and read with the wrong byte order (the README's check values).
    RawOptions raw;
    raw.dims = {256, 256, 109};
    raw.type = VoxelType::u16;
    raw.endian = Endian::big;
    raw.spacing = {1, 1, 2};
    const Volume r = read_volume(sample("MRbrain_256x256x109_uint16be.raw"), raw);
    CHECK(std::memcmp(r.data(), v.data(), v.byte_size()) == 0);
    raw.endian = Endian::little;
    const auto wrong = value_range(read_raw(sample("MRbrain_256x256x109_uint16be.raw"), raw));
    CHECK(wrong[0] == 5);
    CHECK(wrong[1] == 65299);
}

TEST_CASE("MRbrain_lps.nhdr: the same voxels in their anatomical frame (LPS, mm)", "[samples][nrrd]") {
    const Volume v = read_volume(sample("MRbrain_lps.nhdr"));
    check_volume(v, {256, 256, 109}, VoxelType::u16, {1, 1, 2}, 1026, 5119);
    const Volume plain = read_volume(sample("MRbrain.nhdr"));
    CHECK(std::memcmp(plain.data(), v.data(), v.byte_size()) == 0);
    CHECK(v.space == "LPS");
    CHECK(v.unit == "mm");
    // Sagittal slices: i runs to posterior, j to inferior, k to the right; a right-handed frame
    // centred on the volume.
    const Vec3 first = v.world(0, 0, 0), last = v.world(255, 255, 108);
    CHECK(first == Vec3{108, -127.5, 127.5});
    CHECK(last == Vec3{-108, 127.5, -127.5});
    CHECK(v.world(1, 0, 0) - first == Vec3{0, 1, 0});
    CHECK(v.world(0, 1, 0) - first == Vec3{0, 0, -1});
    CHECK(v.world(0, 0, 1) - first == Vec3{-2, 0, 0});
}

TEST_CASE("BrainProtonDensity3Slices.mha: MetaImage with a separate data file", "[samples][metaimage]") {
    const Volume v = read_volume(sample("BrainProtonDensity3Slices.mha"));
    check_volume(v, {181, 217, 3}, VoxelType::u8, {1, 1, 1}, 0, 250);
}

TEST_CASE("KmeansTest_T1UCharRaw.nii.gz: gzip NIfTI-1, int16, coronal sform", "[samples][nifti]") {
    std::vector<std::string> notes;
    ReadOptions options;
    options.notes = &notes;
    const Volume v = read_volume(sample("KmeansTest_T1UCharRaw.nii.gz"), std::nullopt, options);
    check_volume(v, {128, 128, 62}, VoxelType::i16, {2, 2, 3}, 0, 255);
    CHECK(v.scale == 1.0);
    CHECK(v.offset == 0.0);
    // j maps to z and k to y, i to -x (nibabel's affine: [[-2,0,0,0],[0,0,3,-254],[0,2,0,0]]).
    CHECK(notes.empty());
    CHECK(v.directions == Mat3{{{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}}});
    CHECK(v.origin == Vec3{0, -254, 0});
    CHECK(v.space == "RAS");
    CHECK(v.unit == "mm");
}

TEST_CASE("anatomical.nii: big-endian NIfTI-1, int16", "[samples][nifti]") {
    const Volume v = read_volume(sample("anatomical.nii"));
    check_volume(v, {33, 41, 25}, VoxelType::i16, {2, 2, 2}, -610, 30393);
    // LAS-flipped: nibabel's affine is diag(-2, 2, 2) with offset (32, -40, -16).
    CHECK(v.directions == Mat3{{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}});
    CHECK(v.origin == Vec3{32, -40, -16});
    CHECK(v.world(32, 40, 24) == Vec3{32 - 64, -40 + 80, -16 + 48});
}
