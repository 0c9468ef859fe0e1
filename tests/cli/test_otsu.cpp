// Otsu's threshold and the value histogram behind `isokit info`'s suggested iso value.
#include <catch2/catch.hpp>

#include <cstdint>

#include "isokit/histogram.hpp"
#include "isokit/otsu_threshold.hpp"

using namespace isokit;

TEST_CASE("histogram: one bin per value for narrow integer data, equal bins otherwise") {
    Volume v = make_volume({4, 1, 1}, VoxelType::u8);
    std::get<std::vector<std::uint8_t>>(v.voxels) = {3, 3, 5, 7};
    const Histogram h = value_histogram(v);
    REQUIRE(h.counts.size() == 5);  // values 3..7
    CHECK(h.counts == std::vector<std::uint64_t>{2, 0, 1, 0, 1});
    CHECK(h.centre(0) == 3.0);

    Volume f = make_volume({3, 1, 1}, VoxelType::f32);
    std::get<std::vector<float>>(f.voxels) = {0.0f, 0.5f, 1.0f};
    const Histogram hf = value_histogram(f, 4);
    REQUIRE(hf.counts.size() == 4);
    CHECK(hf.counts == std::vector<std::uint64_t>{1, 0, 1, 1});  // the maximum lands in the last bin
}

TEST_CASE("Otsu: two classes separated by a gap get the middle of the gap") {
    Volume v = make_volume({10, 1, 1}, VoxelType::u8);
    std::get<std::vector<std::uint8_t>>(v.voxels) = {10, 10, 10, 10, 10, 200, 200, 200, 200, 200};
    // Every split between 10 and 200 has the same variance: the threshold is their midpoint.
    CHECK(otsu_threshold(v) == Approx(105.0));

    // Unequal classes with some spread: the threshold separates them.
    Volume w = make_volume({12, 1, 1}, VoxelType::u16);
    std::get<std::vector<std::uint16_t>>(w.voxels) = {1000, 1010, 1020, 1005, 1015, 1000,
                                                      1010, 1020, 3000, 3010, 2990, 3005};
    const double t = otsu_threshold(w);
    CHECK(t > 1020);
    CHECK(t < 2990);
}

TEST_CASE("Otsu: a scaled float volume and a constant volume") {
    Volume f = make_volume({6, 1, 1}, VoxelType::f32);
    std::get<std::vector<float>>(f.voxels) = {0.0f, 0.05f, 0.1f, 0.9f, 0.95f, 1.0f};
    const double t = otsu_threshold(f);
    CHECK(t > 0.1);
    CHECK(t < 0.9);

    Volume c = make_volume({5, 1, 1}, VoxelType::i16);
    std::get<std::vector<std::int16_t>>(c.voxels) = {7, 7, 7, 7, 7};
    CHECK(otsu_threshold(c) == 7.0);

    // NIfTI-style value map: thresholds are in value units, not stored units.
    Volume s = make_volume({4, 1, 1}, VoxelType::u8);
    std::get<std::vector<std::uint8_t>>(s.voxels) = {0, 0, 10, 10};
    s.scale = 2.0;
    s.offset = 100.0;
    const double ts = otsu_threshold(s);
    CHECK(ts > 100.0);
    CHECK(ts < 120.0);
}

TEST_CASE("Otsu refuses NaN voxels with the volume's name") {
    Volume f = make_volume({2, 1, 1}, VoxelType::f32);
    std::get<std::vector<float>>(f.voxels) = {0.0f, std::numeric_limits<float>::quiet_NaN()};
    CHECK_THROWS_WITH(otsu_threshold(f, 256, "nan.nrrd"), Catch::Contains("nan.nrrd"));
}
