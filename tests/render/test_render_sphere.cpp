// The renderer against what the math says: where a lit sphere is brightest, what is background,
// that smooth shading uses the per-vertex normals, that points and mesh agree, thread counts.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <span>

#include "isokit/error.hpp"
#include "isokit/render/render.hpp"
#include "test_geometry.hpp"

using namespace isokit;
using namespace isokit::render;

namespace {

// Orthographic front view: world x is image right, world z is image up, the eye on -y.
Camera front_camera(const Scene& scene, int size) {
    CameraOptions co;
    co.azimuth = 0;
    co.elevation = 0;
    co.ortho = true;
    return fit_camera(scene.bounds(), co, size, size);
}

Scene make_scene(const Device& device, const TriangleMesh& mesh, int threads = 0) {
    Scene scene(device);
    scene.add_mesh(mesh);
    scene.commit(threads);
    return scene;
}

int luminance(const Image& im, int x, int y) {
    const Rgb8 p = pixel(im, x, y);
    return p.r + p.g + p.b;
}

}  // namespace

TEST_CASE("test geometry: icosphere faces are counter-clockwise seen from outside") {
    const TriangleMesh m = test::icosphere(2);
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3 a = to_double(m.positions[m.indices[3 * t]]), b = to_double(m.positions[m.indices[3 * t + 1]]),
                   c = to_double(m.positions[m.indices[3 * t + 2]]);
        REQUIRE(dot(cross(b - a, c - a), a + b + c) > 0);
    }
}

TEST_CASE("a sphere lit from a known direction is brightest where the light meets the normal") {
    Device device;
    const TriangleMesh mesh = test::icosphere(5);  // 20480 triangles
    const Scene scene = make_scene(device, mesh);
    RenderOptions o;
    o.width = o.height = 400;
    o.headlight = 0;
    o.key_light = 1;
    o.material.ambient = 0;
    o.material.specular = 0;
    o.key_direction = {0.5, 0.5, std::sqrt(0.5)};  // camera space: up-right, toward the viewer
    const Camera cam = front_camera(scene, o.width);
    const Image im = render_image(scene, cam, o);

    // In world space the key light comes from right + up - forward = (0.5, -sqrt(.5), 0.5); on the
    // unit sphere the diffuse term peaks where the normal equals it.
    const Vec3 light{0.5, -std::sqrt(0.5), 0.5};
    const ImagePoint expect = project(cam, light, o.width, o.height);

    int best = -1;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) best = std::max(best, luminance(im, x, y));
    // n.l is flat at its peak: the brightest value covers a small cap; its centroid is the peak.
    double sx = 0, sy = 0;
    int count = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            if (luminance(im, x, y) == best) sx += x + 0.5, sy += y + 0.5, ++count;
    REQUIRE(count > 0);
    CHECK(std::abs(sx / count - expect.x) < 2.5);
    CHECK(std::abs(sy / count - expect.y) < 2.5);
    // The brightest point is up and to the right of the centre, as the light is.
    CHECK(expect.x > 0.6 * o.width);
    CHECK(expect.y < 0.4 * o.height);

    // Background exactly where no ray meets the sphere; never inside it.
    const ImagePoint centre = project(cam, {0, 0, 0}, o.width, o.height);
    const ImagePoint rim = project(cam, {1, 0, 0}, o.width, o.height);
    const double radius_px = rim.x - centre.x;
    std::size_t outside = 0, inside_bg = 0;
    for (int y = 0; y < im.height; ++y) {
        for (int x = 0; x < im.width; ++x) {
            const double r = std::hypot(x + 0.5 - centre.x, y + 0.5 - centre.y);
            if (r > radius_px + 1.5) {
                ++outside;
                REQUIRE(pixel(im, x, y) == o.background);
            } else if (r < radius_px - 1.5 && pixel(im, x, y) == o.background) {
                ++inside_bg;
            }
        }
    }
    CHECK(outside > 0);
    // Inside, only the part facing away from the only light may be black; none is background.
    CHECK(inside_bg == 0);
}

TEST_CASE("smooth shading interpolates the vertex normals; faceted normals give flat faces") {
    Device device;
    const TriangleMesh smooth = test::icosphere(1);  // 80 large faces
    const TriangleMesh flat = test::faceted(smooth);
    RenderOptions o;
    o.width = o.height = 200;
    o.key_light = 0;
    o.material.specular = 0;
    const Scene s1 = make_scene(device, smooth), s2 = make_scene(device, flat);
    const Camera cam = front_camera(s1, o.width);
    const Image a = render_image(s1, cam, o), b = render_image(s2, cam, o);

    // An orthographic headlight over a flat normal gives one value per face: few distinct
    // colours. The interpolated normals vary across each face: many.
    auto distinct = [](const Image& im) {
        std::vector<bool> seen(256 * 3, false);
        std::size_t n = 0;
        for (int y = 0; y < im.height; ++y)
            for (int x = 0; x < im.width; ++x) {
                const int l = luminance(im, x, y);
                if (!seen[l]) seen[l] = true, ++n;
            }
        return n;
    };
    CHECK(distinct(b) <= 50);
    CHECK(distinct(a) > 2 * distinct(b));
    // At the centre the exact normal faces the eye: the smooth image is brightest there.
    CHECK(luminance(a, 100, 100) >= luminance(b, 100, 100));
}

TEST_CASE("normals change the image where they differ and nowhere else") {
    Device device;
    const TriangleMesh exact = test::icosphere(4);
    TriangleMesh bent = exact;
    for (std::size_t v = 0; v < bent.vertex_count(); ++v) {
        if (bent.positions[v][0] > 0.3f) {  // tilt the normals of the right part toward +z
            Vec3f& n = bent.normals[v];
            n = test::unit({n[0], n[1], n[2] + 0.8f});
        }
    }
    RenderOptions o;
    o.width = o.height = 240;
    const Scene s1 = make_scene(device, exact), s2 = make_scene(device, bent);
    const Camera cam = front_camera(s1, o.width);
    const Image a = render_image(s1, cam, o), b = render_image(s2, cam, o);
    REQUIRE(a.width == b.width);

    std::size_t left_diff = 0, right_total = 0, right_diff = 0;
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            // The world x of this pixel: triangles that touch a bent vertex reach to x > 0.3 - edge.
            const double wx = (x + 0.5 - a.width / 2.0) / (a.width / 2.0) * cam.half_height;
            const bool differs = !(pixel(a, x, y) == pixel(b, x, y));
            if (wx < 0.1) left_diff += differs;
            if (wx > 0.45 && pixel(a, x, y) != o.background) {
                ++right_total;
                right_diff += differs;
            }
        }
    }
    CHECK(left_diff == 0);
    REQUIRE(right_total > 100);
    CHECK(right_diff > right_total * 9 / 10);
}

TEST_CASE("the silhouettes of a mesh and of points on the same sphere match within a few pixels") {
    const TriangleMesh mesh = test::icosphere(5);
    const PointCloud points = test::sphere_points(60000);
    // The same camera for both: fitted to the mesh.
    const test::MeshAndPoints r = test::render_mesh_and_points(mesh, points, 35, 20);
    const Image& a = r.mesh;
    const Image& b = r.points;

    const test::SilhouetteMatch m = test::compare_silhouettes(a, b, r.background);
    CHECK(m.worst_row <= 2);
    CHECK(m.lonely_rows <= 4);  // rows covered by one and not the other: only at the top and bottom
    CHECK(std::abs(double(m.area_a) - double(m.area_b)) < 0.01 * m.area_a);
    // No holes: every pixel more than 3 pixels inside the mesh's outline is covered by discs.
    std::size_t holes = 0;
    for (int y = 3; y < a.height - 3; ++y)
        for (int x = 3; x < a.width - 3; ++x) {
            bool interior = true;
            for (int dy = -3; dy <= 3 && interior; ++dy)
                for (int dx = -3; dx <= 3 && interior; ++dx) interior = pixel(a, x + dx, y + dy) != r.background;
            holes += interior && pixel(b, x, y) == r.background;
        }
    CHECK(holes == 0);
}

TEST_CASE("images are the same bytes for any thread count") {
    const TriangleMesh mesh = test::icosphere(4);
    const TriangleMesh small = test::icosphere(2, 0.4f, {0.9f, -0.9f, 0.9f});
    std::vector<float> scalars(mesh.vertex_count());
    for (std::size_t v = 0; v < scalars.size(); ++v) scalars[v] = 10.0f * (mesh.positions[v][2] + 1.0f);
    const PointCloud points = test::sphere_points(5000, 0.3f);
    RenderOptions o;
    o.width = 203;  // not a multiple of the tile size
    o.height = 157;
    o.shadows = true;
    o.samples = 2;
    std::vector<Image> images;
    Device device;
    for (int threads : {1, 2, 0}) {
        Scene scene(device);
        scene.add_mesh(mesh, scalars);
        scene.add_mesh(small);
        scene.add_points(points);
        scene.commit(threads);
        o.threads = threads;
        const Camera cam = fit_camera(scene.bounds(), {}, o.width, o.height);
        RenderStats stats;
        images.push_back(render_image(scene, cam, o, &stats));
        CHECK(stats.shadow_rays > 0);
    }
    CHECK(images[0].rgb == images[1].rgb);
    CHECK(images[0].rgb == images[2].rgb);
}

TEST_CASE("shadows: occlusion rays only when asked, and they darken what lies behind an occluder") {
    Device device;
    // A small sphere between the key light and a big one.
    const TriangleMesh big = test::icosphere(4);
    Scene scene(device);
    scene.add_mesh(big);
    // Camera space key (-0.55, 0.6, 0.58) at azimuth 0, elevation 0 is world (-0.55, -0.58, 0.6).
    const Vec3 key = (1.0 / std::sqrt(0.55 * 0.55 + 0.58 * 0.58 + 0.36)) * Vec3{-0.55, -0.58, 0.6};
    const Vec3 at = 1.6 * key;
    scene.add_mesh(test::icosphere(3, 0.25, at));
    scene.commit();
    CameraOptions co;
    co.azimuth = 0;
    co.elevation = 0;
    RenderOptions o;
    o.width = o.height = 200;
    o.headlight = 0.2;
    const Camera cam = fit_camera(scene.bounds(), co, o.width, o.height);
    RenderStats plain_stats, shadow_stats;
    const Image plain = render_image(scene, cam, o, &plain_stats);
    o.shadows = true;
    const Image shadowed = render_image(scene, cam, o, &shadow_stats);
    CHECK(plain_stats.shadow_rays == 0);
    CHECK(shadow_stats.shadow_rays > 0);
    CHECK(shadow_stats.shadow_rays < shadow_stats.primary_rays);  // only lit-facing hits ask

    std::size_t darker = 0, brighter = 0;
    for (int y = 0; y < plain.height; ++y)
        for (int x = 0; x < plain.width; ++x) {
            const int a = luminance(plain, x, y), b = luminance(shadowed, x, y);
            darker += b < a;
            brighter += b > a;
        }
    CHECK(darker > 200);
    CHECK(brighter == 0);
}

TEST_CASE("bad scenes and options are refused with a clear Error") {
    Device device;
    Scene scene(device);
    TriangleMesh m = test::icosphere(0);
    SECTION("index out of range") {
        m.indices[5] = 999;
        CHECK_THROWS_WITH(scene.add_mesh(m), Catch::Contains("out of range"));
    }
    SECTION("normal count") {
        m.normals.pop_back();
        CHECK_THROWS_WITH(scene.add_mesh(m), Catch::Contains("normals"));
    }
    SECTION("non-finite position") {
        m.positions[3][1] = NAN;
        CHECK_THROWS_WITH(scene.add_mesh(m), Catch::Contains("non-finite"));
    }
    SECTION("scalar count") {
        std::vector<float> s(3, 1.0f);
        CHECK_THROWS_WITH(scene.add_mesh(m, s), Catch::Contains("scalars"));
    }
    SECTION("points without spacing") {
        PointCloud p = test::sphere_points(10);
        p.spacing = 0;
        CHECK_THROWS_WITH(scene.add_points(p), Catch::Contains("spacing"));
    }
    SECTION("uncommitted scene") {
        scene.add_mesh(m);
        CHECK_THROWS_WITH(render_image(scene, Camera{}, RenderOptions{}), Catch::Contains("commit"));
    }
    SECTION("options") {
        scene.add_mesh(m);
        scene.commit();
        RenderOptions o;
        o.width = 0;
        CHECK_THROWS_WITH(render_image(scene, Camera{}, o), Catch::Contains("image size"));
        o = {};
        o.samples = 0;
        CHECK_THROWS_AS(render_image(scene, Camera{}, o), Error);
        CameraOptions co;
        co.zoom = 0;
        CHECK_THROWS_WITH(fit_camera(scene.bounds(), co, 10, 10), Catch::Contains("zoom must be > 0"));
        co = {};
        co.elevation = 91;
        CHECK_THROWS_WITH(fit_camera(scene.bounds(), co, 10, 10), Catch::Contains("elevation must be -90..90"));
    }
}

TEST_CASE("an empty scene renders the background") {
    Device device;
    Scene scene(device);
    scene.add_mesh(TriangleMesh{});
    scene.commit();
    RenderOptions o;
    o.width = 32;
    o.height = 16;
    const Image im = render_image(scene, fit_camera(scene.bounds(), {}, 32, 16), o);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 32; ++x) REQUIRE(pixel(im, x, y) == o.background);
}

TEST_CASE("false colour follows the scalars, with the legend beside the picture") {
    Device device;
    const TriangleMesh mesh = test::icosphere(3);
    RenderOptions o;
    o.width = o.height = 160;
    o.scalar_min = 0;
    o.scalar_max = 10;
    auto render_with = [&](float value, bool legend) {
        Scene scene(device);
        std::vector<float> s(mesh.vertex_count(), value);
        scene.add_mesh(mesh, s);
        scene.commit();
        o.legend = legend;
        CameraOptions co;
        co.azimuth = 0;
        co.elevation = 0;
        return render_image(scene, fit_camera(scene.bounds(), co, o.width, o.height), o);
    };
    const Image low = render_with(0, false), high = render_with(10, false), with_legend = render_with(10, true);
    CHECK(low.width == 160);
    // viridis: purple (blue above green) at the bottom, yellow (red, green above blue) at the top.
    const Rgb8 a = pixel(low, 80, 80), b = pixel(high, 80, 80);
    CHECK(a.b > a.g);
    CHECK(b.r > b.b);
    CHECK(b.g > b.b);
    REQUIRE(with_legend.width > 160);
    CHECK(with_legend.height == 160);
    for (int y = 0; y < 160; ++y)
        for (int x = 0; x < 160; ++x) REQUIRE(pixel(with_legend, x, y) == pixel(high, x, y));
}

TEST_CASE("set_shading swaps normals and scalars without a rebuild, as if the scene were new") {
    Device device;
    const TriangleMesh exact = test::icosphere(4);
    TriangleMesh bent = exact;
    for (Vec3f& n : bent.normals) n = test::unit({n[0], n[1], n[2] + 0.8f});
    std::vector<float> errors(exact.vertex_count());
    for (std::size_t v = 0; v < errors.size(); ++v) errors[v] = 10.0f * (exact.positions[v][0] + 1.0f) / 2.0f;
    RenderOptions o;
    o.width = o.height = 160;
    o.scalar_min = 0;
    o.scalar_max = 10;

    Scene shared(device);
    const std::size_t id = shared.add_mesh(exact);
    REQUIRE(id != Scene::no_geometry);
    shared.commit();
    const Camera cam = front_camera(shared, o.width);
    const Image first = render_image(shared, cam, o);
    shared.set_shading(id, bent.normals);
    CHECK(shared.committed());  // no rebuild asked for or needed
    const Image swapped = render_image(shared, cam, o);
    const Image fresh = render_image(make_scene(device, bent), cam, o);
    CHECK(swapped.rgb == fresh.rgb);
    CHECK(swapped.rgb != first.rgb);

    shared.set_shading(id, exact.normals, errors);
    CHECK(shared.has_scalars());
    CHECK(shared.scalar_max() == Approx(*std::max_element(errors.begin(), errors.end())));
    Scene coloured(device);
    coloured.add_mesh(exact, errors);
    coloured.commit();
    CHECK(render_image(shared, cam, o).rgb == render_image(coloured, cam, o).rgb);
    shared.set_shading(id, exact.normals);  // and back: no scalars
    CHECK_FALSE(shared.has_scalars());
    CHECK(render_image(shared, cam, o).rgb == first.rgb);

    // What it refuses: sizes that do not match, unknown ids, point clouds.
    CHECK_THROWS_AS(shared.set_shading(id, std::span<const Vec3f>(exact.normals.data(), 3)), Error);
    CHECK_THROWS_AS(shared.set_shading(id, exact.normals, std::span<const float>(errors.data(), 2)), Error);
    CHECK_THROWS_AS(shared.set_shading(7, exact.normals), Error);
    CHECK_NOTHROW(shared.set_shading(Scene::no_geometry, {}));
    CHECK_THROWS_AS(shared.set_shading(Scene::no_geometry, exact.normals), Error);
    PointCloud pts{exact.positions, exact.normals, 0.05};
    Scene with_points(device);
    with_points.add_points(pts);
    CHECK_THROWS_AS(with_points.set_shading(0, exact.normals), Error);
    CHECK(Scene(device).add_mesh(TriangleMesh{}) == Scene::no_geometry);
}
