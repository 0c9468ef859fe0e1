// The gradient field: exactness on polynomials, physical units, borders, caches and extreme values.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "isokit/error.hpp"
#include "isokit/gradient/gradient_field.hpp"

using namespace isokit;

namespace {
const char* kAllFilters[] = {"central", "goss",          "goss:0:3", "goss:8:11", "goss:4:33",
                             "sobel",   "zucker-hummel", "farid5",   "farid7",    "goss:4:7+s1"};

template <class T>
Volume filled(Dims dims, Vec3 spacing, const std::function<double(const Vec3&)>& f) {
    Volume v = make_volume(dims, voxel_type_of<T>::value);
    v.spacing = spacing;
    v.origin = {-1.5, 2.0, 0.25};
    auto& data = std::get<std::vector<T>>(v.voxels);
    for (std::size_t k = 0; k < dims[2]; ++k)
        for (std::size_t j = 0; j < dims[1]; ++j)
            for (std::size_t i = 0; i < dims[0]; ++i)
                data[v.index(i, j, k)] = static_cast<T>(f(v.position(double(i), double(j), double(k))));
    return v;
}
}  // namespace

TEST_CASE("every normalised filter is exact on a linear function, in physical units, any spacing") {
    const Vec3 a{0.7, -1.3, 2.1};
    const auto linear = [&](const Vec3& p) { return 5.0 + dot(a, p); };
    for (Vec3 spacing :
         {Vec3{1, 1, 1}, Vec3{1, 1, 4}, Vec3{1e-3, 1e-3, 1e-3}, Vec3{1e3, 1e3, 1e3}, Vec3{0.5, 2, 1e3}}) {
        const Volume v = filled<double>({36, 36, 36}, spacing, linear);
        for (const char* name : kAllFilters) {
            INFO(name << ", spacing " << spacing[0] << " x " << spacing[1] << " x " << spacing[2]);
            const GradientField field(v, make_filter(parse_filter(name)));
            const Vec3 g = field.at_grid(17, 18, 16);  // the 33-tap filter reaches 16 voxels
            for (int c = 0; c < 3; ++c) CHECK(g[c] == Approx(a[c]).epsilon(1e-9));
        }
    }
}

TEST_CASE("symmetric filters are exact on quadratics away from the border") {
    // f = x^2 + 2 y z - 3 z^2 + x y: exact for any odd-symmetric derivative with symmetric smoothing.
    const auto quad = [](const Vec3& p) { return p[0] * p[0] + 2 * p[1] * p[2] - 3 * p[2] * p[2] + p[0] * p[1]; };
    const auto grad = [](const Vec3& p) { return Vec3{2 * p[0] + p[1], 2 * p[2] + p[0], 2 * p[1] - 6 * p[2]}; };
    const Volume v = filled<double>({40, 40, 40}, {0.5, 1.0, 2.0}, quad);
    for (const char* name : kAllFilters) {
        INFO(name);
        const GradientField field(v, make_filter(parse_filter(name)));
        const Vec3 g = field.at_grid(20, 19, 21);
        const Vec3 e = grad(v.position(20, 19, 21));
        for (int c = 0; c < 3; ++c) CHECK(g[c] == Approx(e[c]).epsilon(1e-9).margin(1e-9));
    }
}

TEST_CASE("trilinear interpolation of a linear field's gradient is exact anywhere inside") {
    const Vec3 a{1.0, 2.0, -0.5};
    const Volume v = filled<float>({9, 8, 9}, {1, 1, 4}, [&](const Vec3& p) { return dot(a, p); });
    const GradientField field(v, make_filter(parse_filter("goss")));
    GradientCache cache(field);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int t = 0; t < 200; ++t) {
        // Points at least the filter's reach away from the border, where no clamping happens.
        const Vec3 p = v.position(3 + 2 * u(rng), 3 + 1.0 * u(rng), 3 + 2.0 * u(rng));
        const Vec3 g = field.interpolate(p);
        const Vec3 gc = cache.interpolate(p);
        for (int c = 0; c < 3; ++c) {
            CHECK(g[c] == Approx(a[c]).epsilon(1e-5));
            CHECK(gc[c] == g[c]);
        }
    }
}

TEST_CASE("borders clamp the index: one-sided estimates, finite and of the right sign") {
    // v(i) = i along x. Center difference at i = 0 sees v(-1) = v(0): (v1 - v0) / 2 = 0.5.
    const Volume v = filled<float>({10, 3, 3}, {1, 1, 1}, [](const Vec3& p) { return p[0] + 1.5; });
    const GradientField cd(v, make_filter(parse_filter("central")));
    CHECK(cd.at_grid(0, 1, 1)[0] == Approx(0.5));
    CHECK(cd.at_grid(9, 1, 1)[0] == Approx(0.5));
    CHECK(cd.at_grid(5, 1, 1)[0] == Approx(1.0));
    CHECK(cd.at_grid(5, 0, 0)[1] == 0.0);
    const GradientField g(v, make_filter(parse_filter("goss:4:7")));
    for (std::size_t i = 0; i < 10; ++i) {
        const Vec3 grad = g.at_grid(i, 0, 2);
        INFO("i = " << i);
        CHECK(std::isfinite(grad[0]));
        CHECK(grad[0] > 0);
        CHECK(grad[1] == 0.0);
        CHECK(grad[2] == 0.0);
    }
    CHECK(g.at_grid(4, 1, 1)[0] == Approx(1.0));  // r = 3 fits between the borders at i = 3..6
}

TEST_CASE("volumes shorter than the kernel, and single-voxel axes, still work") {
    const Volume v = filled<std::int16_t>({2, 3, 1}, {1, 1, 1}, [](const Vec3& p) { return 3 * p[0] - p[1]; });
    for (const char* name : {"goss:4:65", "farid7", "zucker-hummel", "central"}) {
        INFO(name);
        const GradientField f(v, make_filter(parse_filter(name)));
        for (std::size_t i = 0; i < 2; ++i)
            for (std::size_t j = 0; j < 3; ++j) {
                const Vec3 g = f.at_grid(i, j, 0);
                for (double c : g) CHECK(std::isfinite(c));
                CHECK(g[0] > 0);
                CHECK(g[1] < 0);
                CHECK(g[2] == 0.0);
            }
        const Vec3 gi = f.interpolate({0.5, 1.2, 0.0});
        for (double c : gi) CHECK(std::isfinite(c));
    }
}

TEST_CASE("a constant region has exactly zero gradient") {
    const Volume v = filled<std::uint8_t>({8, 8, 8}, {1, 1, 1}, [](const Vec3&) { return 200.0; });
    for (const char* name : kAllFilters) {
        const GradientField f(v, make_filter(parse_filter(name)));
        const Vec3 g = f.at_grid(0, 4, 7);
        CHECK(g == Vec3{0, 0, 0});
    }
}

TEST_CASE("values at the type limits do not overflow") {
    SECTION("u16 0 / 65535 step") {
        const Volume v =
            filled<std::uint16_t>({8, 8, 8}, {1, 1, 1}, [](const Vec3& p) { return p[0] > 2 ? 65535.0 : 0.0; });
        for (const char* name : kAllFilters) {
            const Vec3 g = GradientField(v, make_filter(parse_filter(name))).at_grid(4, 4, 4);
            INFO(name);
            CHECK(g[0] > 0);
            CHECK(std::isfinite(g[0]));
        }
    }
    SECTION("float +-1e38 and tiny 1e-38 values, mixed signs") {
        for (double scale : {1e38, 1e-38}) {
            const Volume v = filled<float>({8, 8, 8}, {1e-3, 1, 1e3},
                                           [&](const Vec3& p) { return (p[0] > -1.5 + 0.0035 ? 1.0 : -1.0) * scale; });
            for (const char* name : kAllFilters) {
                INFO(name << " at scale " << scale);
                const Vec3 g = GradientField(v, make_filter(parse_filter(name))).at_grid(4, 4, 4);
                for (double c : g) CHECK(std::isfinite(c));
                CHECK(g[0] > 0);
                const double len = length(g);
                REQUIRE(len > 0);
                CHECK(length((1.0 / len) * g) == Approx(1.0));
            }
        }
    }
}

TEST_CASE("NaN and Inf voxels are reported with the first bad voxel") {
    Volume v = filled<float>({4, 4, 4}, {1, 1, 1}, [](const Vec3& p) { return p[0]; });
    std::get<std::vector<float>>(v.voxels)[v.index(1, 2, 3)] = std::numeric_limits<float>::quiet_NaN();
    std::get<std::vector<float>>(v.voxels)[v.index(3, 3, 3)] = std::numeric_limits<float>::infinity();
    v.source = "bad.nrrd";
    CHECK_THROWS_WITH(check_finite(v, v.source), Catch::Contains("bad.nrrd") && Catch::Contains("(1, 2, 3)"));
}

TEST_CASE("the value scale of the volume enters the gradient") {
    Volume v = filled<std::int16_t>({10, 10, 10}, {2, 2, 2}, [](const Vec3& p) { return 10 * p[2]; });
    v.scale = 0.5;
    v.offset = 100;
    const Vec3 g = GradientField(v, make_filter(parse_filter("goss"))).at_grid(5, 5, 5);
    CHECK(g[2] == Approx(5.0));
}

TEST_CASE("the cache computes each grid point once and frees what a sweep has passed") {
    const Volume v = filled<float>({20, 20, 20}, {1, 1, 1}, [](const Vec3& p) { return p[0] * p[1] + p[2]; });
    const GradientField field(v, make_filter(parse_filter("goss:4:9")));
    GradientCache cache(field);
    for (int rep = 0; rep < 3; ++rep)
        for (std::size_t k = 0; k < 20; ++k)
            for (std::size_t i = 0; i < 20; i += 3) CHECK(cache.at_grid(i, 5, k) == field.at_grid(i, 5, k));
    CHECK(cache.computed_points() == 7 * 20);
    const std::size_t before = cache.bytes();
    cache.release_below(12);
    CHECK(cache.bytes() < before);
    CHECK(cache.at_grid(0, 5, 0) == field.at_grid(0, 5, 0));
    CHECK(cache.computed_points() == 7 * 20 + 1);
}

TEST_CASE("rows give the same gradients as single points, borders included") {
    Volume v = make_volume({23, 9, 8}, VoxelType::u16);
    auto& d = std::get<std::vector<std::uint16_t>>(v.voxels);
    std::mt19937 rng(3);
    for (auto& x : d) x = static_cast<std::uint16_t>(rng() % 65536);
    v.spacing = {0.5, 1, 3};
    for (const char* name : kAllFilters) {
        INFO(name);
        const GradientField f(v, make_filter(parse_filter(name)));
        for (std::size_t k : {0u, 3u, 7u})
            for (std::size_t j : {0u, 4u, 8u}) {
                std::vector<double> gx(23), gy(23), gz(23);
                f.at_row(0, 23, j, k, gx.data(), gy.data(), gz.data());
                for (std::size_t i = 0; i < 23; ++i) {
                    const Vec3 g = f.at_grid(i, j, k);
                    CHECK(gx[i] == Approx(g[0]).epsilon(1e-12).margin(1e-9));
                    CHECK(gy[i] == Approx(g[1]).epsilon(1e-12).margin(1e-9));
                    CHECK(gz[i] == Approx(g[2]).epsilon(1e-12).margin(1e-9));
                }
                std::vector<double> hx(5), hy(5), hz(5);
                f.at_row(9, 5, j, k, hx.data(), hy.data(), hz.data());
                for (std::size_t t = 0; t < 5; ++t) CHECK(hx[t] == Approx(gx[9 + t]).margin(1e-9));
            }
    }
    const GradientField f(v, make_filter(parse_filter("central")));
    double a[4], b[4], c[4];
    CHECK_THROWS_AS(f.at_row(20, 4, 0, 0, a, b, c), Error);
}
