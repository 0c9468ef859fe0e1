// The renderer on what isokit extracts: marching-cubes meshes and dividing-cubes points of the same
// sample must show the same outline.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/render/render.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/dividing_cubes.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "test_geometry.hpp"

using namespace isokit;
using namespace isokit::render;

TEST_CASE("silhouettes of a marching-cubes mesh and of its dividing-cubes points match within a few pixels") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:48x48x48"));
    const GradientField field(s.volume, make_filter(parse_filter("goss:4")));
    const TriangleMesh mesh = marching_cubes(s.volume, s.iso, field);
    DividingCubesOptions dc;
    dc.image_size = 300;
    const PointCloud points = dividing_cubes(s.volume, s.iso, field, dc);
    REQUIRE(mesh.triangle_count() > 1000);
    REQUIRE(points.size() > 1000);

    const test::MeshAndPoints r = test::render_mesh_and_points(mesh, points, 20, 35);
    const Image& a = r.mesh;
    const Image& b = r.points;

    // The same rows are covered (give or take the extreme top and bottom ones, where the outline
    // is a short chord), and the covered areas agree within 2 %.
    const test::SilhouetteMatch m = test::compare_silhouettes(a, b, r.background);
    INFO("areas " << m.area_a << " and " << m.area_b << ", rows covered by one only " << m.lonely_rows);
    CHECK(m.lonely_rows <= 2);
    CHECK(std::abs(double(m.area_a) - double(m.area_b)) < double(m.area_a) / 50);
    // Every pixel covered by one and not the other lies within 3 pixels of the mesh's outline.
    std::size_t area = 0, mismatched = 0, far = 0;
    auto covered = [&](const Image& im, int x, int y) { return pixel(im, x, y) != r.background; };
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            area += covered(a, x, y);
            if (covered(a, x, y) == covered(b, x, y)) continue;
            ++mismatched;
            bool near_outline = false;
            for (int dy = -3; dy <= 3 && !near_outline; ++dy)
                for (int dx = -3; dx <= 3 && !near_outline; ++dx) {
                    const int xx = std::clamp(x + dx, 0, a.width - 1), yy = std::clamp(y + dy, 0, a.height - 1);
                    near_outline = covered(a, xx, yy) != covered(a, x, y);
                }
            far += !near_outline;
        }
    }
    REQUIRE(area > 10000);
    CHECK(far == 0);
    CHECK(mismatched < area / 50);
}
