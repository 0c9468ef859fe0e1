// The sampled volumes: grid values equal the value functions, integer types keep the function's
// units through scale/offset, default sizes and geometry.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "isokit/error.hpp"
#include "isokit/samples/sample.hpp"

using namespace isokit;

namespace {

// Largest |volume value - analytic value| over every voxel.
double max_grid_error(const Sample& s) {
    const Volume& v = s.volume;
    double worst = 0;
    for (std::size_t k = 0; k < v.dims[2]; ++k)
        for (std::size_t j = 0; j < v.dims[1]; ++j)
            for (std::size_t i = 0; i < v.dims[0]; ++i) {
                const Vec3 p = v.position(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
                worst = std::max(worst, std::abs(v.value(i, j, k) - s.truth.value(p)));
            }
    return worst;
}

}  // namespace

TEST_CASE("default sizes, types and geometry", "[samples]") {
    const Sample sphere = make_sample(parse_sample_spec("sample:sphere"));
    CHECK(sphere.volume.dims == Dims{128, 128, 128});
    CHECK(sphere.volume.type() == VoxelType::f32);
    CHECK(sphere.iso == 0.5);
    CHECK(!sphere.description.empty());
    CHECK(sphere.volume.source == "sample:sphere:128x128x128:f32");
    const Sample ml = make_sample(parse_sample_spec("sample:marschner-lobb"));
    CHECK(ml.volume.dims == Dims{41, 41, 41});
    CHECK(ml.volume.position(40, 40, 40)[0] == Approx(1.0));
    const Sample torus = make_sample(parse_sample_spec("sample:torus"));
    CHECK(torus.volume.dims == Dims{256, 256, 128});
    CHECK(torus.iso == 0.0);
    CHECK(torus.volume.spacing == Vec3{1, 1, 1});
}

TEST_CASE("float volumes hold the value function at grid points", "[samples]") {
    for (const char* spec : {"sample:sphere:33x30x28", "sample:torus:128x128x64", "sample:marschner-lobb",
                             "sample:marschner-lobb:20x30x25:f64", "sample:sphere:16x16x16:f64"}) {
        INFO(spec);
        const Sample s = make_sample(parse_sample_spec(spec));
        const bool f64 = s.volume.type() == VoxelType::f64;
        const auto range = value_range(s.volume);
        // f32 rounding: half an ulp of the largest magnitude; f64 exact.
        const double tol = f64 ? 1e-15 : 1e-7 * std::max(std::abs(range[0]), std::abs(range[1]));
        CHECK(max_grid_error(s) <= tol);
        CHECK(s.volume.scale == 1.0);
        CHECK(s.volume.offset == 0.0);
    }
}

TEST_CASE("integer-typed samples keep the function's units via scale and offset", "[samples]") {
    for (const char* type : {"u8", "i8", "u16", "i16", "u32", "i32"}) {
        INFO(type);
        const std::string spec = std::string("sample:torus:64x64x32:") + type;
        const Sample s = make_sample(parse_sample_spec(spec));
        const Sample f = make_sample(parse_sample_spec("sample:torus:64x64x32:f64"));
        REQUIRE(s.volume.type() == parse_voxel_type(type));
        // Quantisation error at most half a step; the range maps onto the whole type.
        CHECK(max_grid_error(s) <= 0.5 * s.volume.scale * (1 + 1e-9) + 1e-12);
        const auto r = value_range(s.volume), rf = value_range(f.volume);
        CHECK(r[0] == Approx(rf[0]).margin(1e-9 * (rf[1] - rf[0])));
        CHECK(r[1] == Approx(rf[1]).margin(1e-9 * (rf[1] - rf[0])));
        const auto [lo, hi] = visit(s.volume, [](auto view) {
            using T = std::remove_cv_t<std::remove_reference_t<decltype(*view.data)>>;
            T mn = std::numeric_limits<T>::max(), mx = std::numeric_limits<T>::min();
            for (std::size_t n = 0; n < view.dims[0] * view.dims[1] * view.dims[2]; ++n) {
                mn = std::min(mn, view.data[n]);
                mx = std::max(mx, view.data[n]);
            }
            return std::array<double, 2>{double(mn) - double(std::numeric_limits<T>::min()),
                                         double(std::numeric_limits<T>::max()) - double(mx)};
        });
        CHECK(lo == 0);
        CHECK(hi == 0);
        // The torus is saturated to (-8, 8) voxels, so even u8 resolves the surface.
        CHECK(s.volume.scale <= 16.0 / 255 + 1e-12);
    }
}

TEST_CASE("make_sample refuses sizes and requests it cannot serve", "[samples][errors]") {
    CHECK_THROWS_AS(make_sample(parse_sample_spec("sample:torus:32x32x32")), Error);
    CHECK_THROWS_WITH(make_sample(parse_sample_spec("sample:torus:32x32x32")), Catch::Contains("too small"));
    CHECK_THROWS_WITH(make_sample(parse_sample_spec("sample:marschner-lobb:1x5x5")), Catch::Contains("at least 2"));
    SampleSpec big = parse_sample_spec("sample:sphere:1024x1024x1024");
    big.max_bytes = 1 << 20;
    CHECK_THROWS_WITH(make_sample(big), Catch::Contains("sample:sphere:1024x1024x1024"));
    SampleSpec noisy = parse_sample_spec("sample:sphere:8x8x8");
    noisy.noise = -0.1;
    CHECK_THROWS_WITH(make_sample(noisy), Catch::Contains("noise"));
    noisy.noise = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(make_sample(noisy), Error);
}
