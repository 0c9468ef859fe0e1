// The samples' analytic gradients against central finite differences of their own value functions.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "isokit/samples/sample.hpp"

using namespace isokit;

namespace {

// Uniform in [0, 1) from raw engine bits (std::uniform_real_distribution is implementation-defined).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

Vec3 finite_difference(const AnalyticField& f, const Vec3& p, double h) {
    Vec3 g{};
    for (int a = 0; a < 3; ++a) {
        Vec3 lo = p, hi = p;
        lo[a] -= h;
        hi[a] += h;
        g[a] = (f.value(hi) - f.value(lo)) / (2 * h);
    }
    return g;
}

// Worst relative disagreement |analytic - fd| / max(|analytic|, floor) over the points, where
// floor is 1e-3 of the largest gradient seen (so that near-zero gradients are not divided by 0).
double worst_relative_error(const AnalyticField& f, const std::vector<Vec3>& points, double h) {
    double typical = 0;
    for (const Vec3& p : points) typical = std::max(typical, length(f.gradient(p)));
    REQUIRE(typical > 0);
    double worst = 0;
    for (const Vec3& p : points) {
        const Vec3 g = f.gradient(p);
        const Vec3 fd = finite_difference(f, p, h);
        for (double c : g) REQUIRE(std::isfinite(c));
        worst = std::max(worst, length(g - fd) / std::max(length(g), 1e-3 * typical));
    }
    return worst;
}

std::vector<Vec3> random_points_in(const Volume& v, int count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<Vec3> pts;
    for (int n = 0; n < count; ++n)
        pts.push_back(v.position(unit(rng) * static_cast<double>(v.dims[0] - 1),
                                 unit(rng) * static_cast<double>(v.dims[1] - 1),
                                 unit(rng) * static_cast<double>(v.dims[2] - 1)));
    return pts;
}

}  // namespace

TEST_CASE("sphere gradient matches finite differences", "[samples][gradient]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:32x32x32"));
    auto pts = random_points_in(s.volume, 2000, 11);
    CHECK(worst_relative_error(s.truth, pts, 1e-4) < 1e-6);
}

TEST_CASE("marschner-lobb gradient matches finite differences", "[samples][gradient]") {
    const Sample s = make_sample(parse_sample_spec("sample:marschner-lobb:9x9x9"));
    auto pts = random_points_in(s.volume, 2000, 12);
    pts.push_back({0, 0, 0.3});  // on the axis r = 0, where the gradient uses the limit
    pts.push_back({1e-12, 0, -0.5});
    CHECK(worst_relative_error(s.truth, pts, 1e-6) < 1e-5);
}

TEST_CASE("torus gradient matches finite differences near and away from the surface", "[samples][gradient]") {
    const Dims dims{128, 128, 64};
    const Sample s = make_sample(parse_sample_spec("sample:torus:128x128x64"));
    const TorusParameters t = torus_parameters(dims);
    std::mt19937_64 rng(13);
    std::vector<Vec3> pts;
    // Where the waves are: within 4 voxels of the smooth surface, all around.
    for (int n = 0; n < 3000; ++n) {
        const double phi = 2 * std::numbers::pi * unit(rng), theta = 2 * std::numbers::pi * unit(rng);
        const double q = t.minor_radius + 8 * (unit(rng) - 0.5);
        const double rho = t.major_radius + q * std::cos(theta);
        pts.push_back(
            {t.centre[0] + rho * std::cos(phi), t.centre[1] + rho * std::sin(phi), t.centre[2] + q * std::sin(theta)});
    }
    for (const Vec3& p : random_points_in(s.volume, 1000, 14)) pts.push_back(p);
    CHECK(worst_relative_error(s.truth, pts, 1e-5) < 1e-5);
}

TEST_CASE("value convention: inside is above iso, -grad points outward", "[samples]") {
    SECTION("sphere") {
        const Sample s = make_sample(parse_sample_spec("sample:sphere:40x40x40"));
        const Vec3 c{19.5 + 0.31, 19.5 + 0.17, 19.5 + 0.43};
        CHECK(s.truth.value(c) > s.iso);
        CHECK(s.truth.value({0, 0, 0}) < s.iso);
        // The iso-surface is at 0.35 of the size from the centre, and -grad points away from c.
        const Vec3 on{c[0] + 0.35 * 40, c[1], c[2]};
        CHECK(s.truth.value(on) == Approx(s.iso).epsilon(1e-12));
        CHECK(dot(-1.0 * s.truth.gradient(on), on - c) > 0);
    }
    SECTION("torus") {
        const Dims dims{128, 128, 64};
        const Sample s = make_sample(parse_sample_spec("sample:torus:128x128x64"));
        const TorusParameters t = torus_parameters(dims);
        const Vec3 tube{t.centre[0] + t.major_radius, t.centre[1], t.centre[2]};
        CHECK(s.truth.value(tube) > s.iso);
        CHECK(s.truth.value(t.centre) < s.iso);
        const Vec3 outer{t.centre[0] + t.major_radius + t.minor_radius + 2, t.centre[1], t.centre[2]};
        CHECK(s.truth.value(outer) < s.iso);
        CHECK(-s.truth.gradient(outer)[0] > 0);
    }
    SECTION("marschner-lobb") {
        const Sample s = make_sample(parse_sample_spec("sample:marschner-lobb"));
        CHECK(s.iso == 0.5);
        CHECK(s.truth.value({0, 0, -1}) > s.iso);  // 1 - sin(-pi/2) = 2: the bottom is inside
        CHECK(s.truth.value({0, 0, 1}) < s.iso);
        CHECK(s.volume.origin == Vec3{-1, -1, -1});
        CHECK(s.volume.spacing[0] == Approx(0.05));
    }
}
