// The one per-vertex normal error (metrics/normal_error.hpp): analytic angles, vertices without a
// reference normal left out of the statistics, the same numbers for any thread count.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "isokit/error.hpp"
#include "isokit/metrics/normal_error.hpp"

using namespace isokit;

TEST_CASE("normal_errors: angles against -gradient, unmeasured where the gradient has no direction") {
    // Vertex i sits at x = i; the reference gradient there is chosen per vertex.
    const std::vector<Vec3f> positions{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}};
    const std::vector<Vec3f> normals{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}, {0, 0, 1}};
    const double inf = std::numeric_limits<double>::infinity();
    const GradientFunction reference = [&](const Vec3& p) -> Vec3 {
        switch (static_cast<int>(p[0])) {
            case 0:
                return {0, 0, -2};  // normal (0, 0, 1): 0 degrees
            case 1:
                return {0, -3, 0};  // normal (0, 1, 0): 90 degrees
            case 2:
                return {0, 0, 0};  // vanished: no reference normal
            case 3:
                return {1, 0, 0};  // normal (-1, 0, 0): 180 degrees
            default:
                return {inf, 0, 0};  // not finite: no reference normal
        }
    };
    const NormalErrors e = normal_errors(positions, normals, reference, 1);
    REQUIRE(e.degrees.size() == 5);
    CHECK(e.degrees[0] == 0.0f);
    CHECK(e.degrees[1] == Approx(90.0));
    CHECK(e.degrees[2] == 0.0f);
    CHECK(e.degrees[3] == Approx(180.0));
    CHECK(e.degrees[4] == 0.0f);
    CHECK(e.unmeasured == 2);
    CHECK(e.stats.count == 3);
    CHECK(e.stats.mean == Approx(90.0));
    CHECK(e.stats.max == Approx(180.0));
    CHECK(e.stats.rms == Approx(std::sqrt((90.0 * 90 + 180.0 * 180) / 3)));

    CHECK_THROWS_AS(normal_errors(positions, {{0, 0, 1}}, reference), Error);
}

TEST_CASE("normal_errors: the same values for any thread count") {
    std::vector<Vec3f> positions, normals;
    for (int i = 0; i < 20000; ++i) {
        const float t = 0.001f * static_cast<float>(i);
        positions.push_back({std::cos(t), std::sin(t), t});
        normals.push_back({std::cos(3 * t), 0.5f, std::sin(2 * t)});
    }
    const GradientFunction g = [](const Vec3& p) { return Vec3{-p[0], -p[1], 0.25}; };
    const NormalErrors one = normal_errors(positions, normals, g, 1);
    const NormalErrors all = normal_errors(positions, normals, g, 0);
    CHECK(one.degrees == all.degrees);
    CHECK(one.stats.mean == all.stats.mean);
    CHECK(one.stats.p95 == all.stats.p95);
    CHECK(one.stats.count == positions.size());
}
