// The atlas: no flipped or overlapping charts, the gutter kept, one texel density, the topology kept.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <set>

#include "bake_meshes.hpp"
#include "isokit/bake/atlas.hpp"
#include "isokit/error.hpp"

using namespace isokit;

namespace {

double signed_uv_area(const AtlasMesh& a, std::size_t t) {
    const Vec2f &p = a.uvs[a.mesh.indices[3 * t]], &q = a.uvs[a.mesh.indices[3 * t + 1]],
                &r = a.uvs[a.mesh.indices[3 * t + 2]];
    return 0.5 * ((double(q[0]) - p[0]) * (double(r[1]) - p[1]) - (double(q[1]) - p[1]) * (double(r[0]) - p[0]));
}

double surface_area(const TriangleMesh& m, std::size_t t) {
    const Vec3 p = to_double(m.positions[m.indices[3 * t]]);
    return 0.5 * length(cross(to_double(m.positions[m.indices[3 * t + 1]]) - p,
                              to_double(m.positions[m.indices[3 * t + 2]]) - p));
}

// V - E + F with vertices welded by position.
long euler_characteristic(const std::vector<Vec3f>& positions, const std::vector<std::uint32_t>& indices) {
    std::map<Vec3f, std::uint32_t> weld;
    std::vector<std::uint32_t> id(positions.size());
    for (std::size_t v = 0; v < positions.size(); ++v)
        id[v] = weld.emplace(positions[v], std::uint32_t(weld.size())).first->second;
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (std::size_t t = 0; t < indices.size() / 3; ++t)
        for (int i = 0; i < 3; ++i) edges.insert(std::minmax(id[indices[3 * t + i]], id[indices[3 * t + (i + 1) % 3]]));
    return long(weld.size()) - long(edges.size()) + long(indices.size() / 3);
}

// How many triangles cover each of K x K samples per texel (sample points offset by an irrational
// fraction, so that none lies on an edge): more than one means overlapping charts.
int max_coverage(const AtlasMesh& a, int k) {
    const int n = a.texture_size * k;
    std::vector<std::uint8_t> count(std::size_t(n) * n, 0);
    const double shift = 0.5 + 1e-4 * M_SQRT2;
    for (std::size_t t = 0; t < a.mesh.triangle_count(); ++t) {
        std::array<std::array<double, 2>, 3> p;
        for (int i = 0; i < 3; ++i)
            for (int c = 0; c < 2; ++c) p[i][c] = double(a.uvs[a.mesh.indices[3 * t + i]][c]) * n;
        const double area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
        const int x0 = std::max(0, int(std::floor(std::min({p[0][0], p[1][0], p[2][0]}))));
        const int x1 = std::min(n - 1, int(std::ceil(std::max({p[0][0], p[1][0], p[2][0]}))));
        const int y0 = std::max(0, int(std::floor(std::min({p[0][1], p[1][1], p[2][1]}))));
        const int y1 = std::min(n - 1, int(std::ceil(std::max({p[0][1], p[1][1], p[2][1]}))));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const double sx = x + shift, sy = y + shift;
                bool inside = true;
                for (int i = 0; i < 3 && inside; ++i) {
                    const auto &e0 = p[i], &e1 = p[(i + 1) % 3];
                    const double side = (e1[0] - e0[0]) * (sy - e0[1]) - (e1[1] - e0[1]) * (sx - e0[0]);
                    inside = area > 0 ? side > 0 : side < 0;
                }
                if (inside) ++count[std::size_t(y) * n + x];
            }
    }
    return *std::max_element(count.begin(), count.end());
}

void check_atlas(const TriangleMesh& mesh, const AtlasMesh& a, int gutter) {
    const std::size_t triangles = mesh.triangle_count();
    REQUIRE(a.mesh.triangle_count() == triangles);
    REQUIRE(a.uvs.size() == a.mesh.vertex_count());
    REQUIRE(a.source_vertex.size() == a.mesh.vertex_count());
    REQUIRE(a.chart.size() == triangles);
    REQUIRE(a.charts == int(std::set<std::uint32_t>(a.chart.begin(), a.chart.end()).size()));
    REQUIRE(a.charts == int(*std::max_element(a.chart.begin(), a.chart.end())) + 1);

    // Same triangles: every corner maps back to the input's vertex, with its position and normal.
    for (std::size_t c = 0; c < mesh.indices.size(); ++c) {
        const std::uint32_t v = a.mesh.indices[c];
        REQUIRE(a.source_vertex[v] == mesh.indices[c]);
        REQUIRE(a.mesh.positions[v] == mesh.positions[mesh.indices[c]]);
        REQUIRE(a.mesh.normals[v] == mesh.normals[mesh.indices[c]]);
    }
    CHECK(euler_characteristic(a.mesh.positions, a.mesh.indices) == euler_characteristic(mesh.positions, mesh.indices));

    // No flipped triangle: seen from outside each chart is unmirrored; with v down the image that
    // is a negative signed area.
    for (std::size_t t = 0; t < triangles; ++t) REQUIRE(signed_uv_area(a, t) < 0);

    // One density: UV area = s^2 * cos(normal, chart axis) * surface area, cos in [1/2, 1].
    const double s2 = a.texels_per_unit * a.texels_per_unit / (double(a.texture_size) * a.texture_size);
    double fill = 0, worst = 0;
    for (std::size_t t = 0; t < triangles; ++t) {
        const double uv = -signed_uv_area(a, t), area = surface_area(mesh, t);
        fill += uv;
        if (area < 1e-6) continue;
        const double cosine = uv / (s2 * area);
        worst = std::max({worst, 0.5 - cosine, cosine - 1});
    }
    CHECK(worst < 2e-3);
    CHECK(a.fill == Approx(fill).epsilon(1e-9));

    // Inside [0, 1]; any two charts' texel boxes at least the gutter apart.
    const int n = a.texture_size;
    std::vector<std::array<int, 4>> box(a.charts, {n, n, -1, -1});
    for (std::size_t t = 0; t < triangles; ++t)
        for (int i = 0; i < 3; ++i) {
            const Vec2f& uv = a.uvs[a.mesh.indices[3 * t + i]];
            REQUIRE(uv[0] >= 0);
            REQUIRE(uv[0] <= 1);
            REQUIRE(uv[1] >= 0);
            REQUIRE(uv[1] <= 1);
            auto& b = box[a.chart[t]];
            const int x = std::min(n - 1, int(uv[0] * n)), y = std::min(n - 1, int(uv[1] * n));
            b = {std::min(b[0], x), std::min(b[1], y), std::max(b[2], x), std::max(b[3], y)};
        }
    for (int c = 0; c < a.charts; ++c)
        for (int d = c + 1; d < a.charts; ++d) {
            const auto &p = box[c], &q = box[d];
            const int gap = std::max({q[0] - p[2], p[0] - q[2], q[1] - p[3], p[1] - q[3]}) - 1;
            REQUIRE(gap >= gutter);
        }
    CHECK(max_coverage(a, 2) == 1);
}

}  // namespace

TEST_CASE("atlas of the marching-cubes torus: valid, dense and closed") {
    const TriangleMesh mesh = test::sample_surface("sample:torus:64x64x32");
    REQUIRE(euler_characteristic(mesh.positions, mesh.indices) == 0);
    const AtlasMesh a = build_atlas(mesh, {1024, 1, 2});
    INFO("charts " << a.charts << " fill " << a.fill << " texels/unit " << a.texels_per_unit);
    check_atlas(mesh, a, 2);
    CHECK(a.texture_size == 1024);
    CHECK(a.charts >= 6);
    CHECK(a.fill > 0.25);
}

TEST_CASE("atlas of an icosphere with a wide gutter") {
    const TriangleMesh mesh = test::icosphere(4, 10.0);
    const AtlasMesh a = build_atlas(mesh, {512, 1, 6});
    check_atlas(mesh, a, 6);
    CHECK(euler_characteristic(a.mesh.positions, a.mesh.indices) == 2);
    // Six axis caps, each one edge-connected piece.
    CHECK(a.charts == 6);
}

TEST_CASE("atlas is deterministic") {
    const TriangleMesh mesh = test::sample_surface("sample:sphere:32x32x32");
    const AtlasMesh a = build_atlas(mesh, {512, 1, 2}), b = build_atlas(mesh, {512, 1, 2});
    CHECK(a.uvs == b.uvs);
    CHECK(a.mesh.indices == b.mesh.indices);
    CHECK(a.chart == b.chart);
}

TEST_CASE("atlas: automatic size reaches two texels per voxel spacing") {
    const TriangleMesh mesh = test::icosphere(4, 200.0);  // area about 500 000
    const AtlasMesh a = build_atlas(mesh, {0, 1.0, 2});
    check_atlas(mesh, a, 2);
    CHECK(a.texels_per_unit >= 2.0);
    CHECK(a.texture_size > 512);
    // The next smaller size would not have reached it.
    const AtlasMesh smaller = build_atlas(mesh, {a.texture_size / 2, 1.0, 2});
    CHECK(smaller.texels_per_unit < 2.0);
    // Coarser voxels need fewer texels.
    CHECK(build_atlas(mesh, {0, 4.0, 2}).texture_size < a.texture_size);
    // Always within 512..4096.
    CHECK(build_atlas(test::icosphere(2, 0.01), {0, 1.0, 2}).texture_size == 512);
    CHECK(build_atlas(test::icosphere(3, 4000.0), {0, 1.0, 2}).texture_size == 4096);
}

TEST_CASE("atlas: empty mesh") {
    const AtlasMesh a = build_atlas(TriangleMesh{}, {});
    CHECK(a.charts == 0);
    CHECK(a.mesh.vertex_count() == 0);
    CHECK(a.texture_size == 512);
    CHECK(a.fill == 0);
}

TEST_CASE("atlas: bad options and data") {
    const TriangleMesh mesh = test::icosphere(1);
    CHECK_THROWS_AS(build_atlas(mesh, {1000, 1, 2}), Error);
    CHECK_THROWS_AS(build_atlas(mesh, {8, 1, 2}), Error);
    CHECK_THROWS_AS(build_atlas(mesh, {32768, 1, 2}), Error);
    CHECK_THROWS_AS(build_atlas(mesh, {512, 1, -1}), Error);
    CHECK_THROWS_AS(build_atlas(mesh, {512, 1, 200}), Error);
    CHECK_THROWS_AS(build_atlas(mesh, {0, 0.0, 2}), Error);
    CHECK_THROWS_AS(build_atlas(mesh, {0, std::nan(""), 2}), Error);
    TriangleMesh bad = mesh;
    bad.positions[3][1] = std::nanf("");
    CHECK_THROWS_AS(build_atlas(bad, {}), Error);
    bad = mesh;
    bad.indices[5] = 100000;
    CHECK_THROWS_AS(build_atlas(bad, {}), Error);
    // Too many charts for the texture: 100 separate triangles in 16 x 16 texels with a gutter of 4
    // (each chart needs at least 5 x 5).
    TriangleMesh scattered;
    for (std::uint32_t t = 0; t < 100; ++t) {
        for (const Vec3f& p : {Vec3f{0, 0, 0}, Vec3f{1, 0, 0}, Vec3f{0, 1, 0}}) {
            scattered.positions.push_back({p[0] + 2.0f * t, p[1], p[2]});
            scattered.normals.push_back({0, 0, 1});
        }
        scattered.indices.insert(scattered.indices.end(), {3 * t, 3 * t + 1, 3 * t + 2});
    }
    CHECK(build_atlas(scattered, {512, 1, 4}).charts == 100);
    CHECK_THROWS_WITH(build_atlas(scattered, {16, 1, 4}), Catch::Contains("do not fit"));
}

TEST_CASE("parse_texture_size") {
    CHECK(parse_texture_size("auto") == 0);
    CHECK(parse_texture_size("2048") == 2048);
    CHECK(parse_texture_size("16") == 16);
    CHECK_THROWS_WITH(parse_texture_size("1000"),
                      Catch::StartsWith("texture_size: ") && Catch::Contains("power of two"));
    CHECK_THROWS_WITH(parse_texture_size("32768"), Catch::Contains("outside"));
    CHECK_THROWS_WITH(parse_texture_size("8"), Catch::Contains("outside"));
    CHECK_THROWS_WITH(parse_texture_size("big", "--size"), Catch::Contains("--size") && Catch::Contains("'big'"));
    CHECK_THROWS_AS(parse_texture_size("2048x"), Error);
    CHECK_THROWS_AS(parse_texture_size(""), Error);
    CHECK_THROWS_AS(parse_texture_size("-512"), Error);
    CHECK_THROWS_AS(parse_texture_size("99999999999999999999999"), Error);
    check_texture_size(2048, 64);
    CHECK_THROWS_WITH(check_texture_size(16384, 1e6), Catch::Contains("memory"));
    CHECK_THROWS_AS(check_texture_size(3000, 1), Error);
}
