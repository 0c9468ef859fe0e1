// MikkTSpace tangents: analytic frames, unit and orthogonal tangents, one w per triangle, splits.
#include <catch2/catch.hpp>
#include <cmath>

#include "bake_meshes.hpp"
#include "isokit/bake/tangents.hpp"
#include "isokit/error.hpp"

using namespace isokit;

namespace {

double angle_deg(const Vec3& a, const Vec3& b) { return std::atan2(length(cross(a, b)), dot(a, b)) * 180 / M_PI; }
Vec3 xyz(const Vec4f& t) { return {t[0], t[1], t[2]}; }

// Per-vertex tangents as glTF needs them: unit, orthogonal to the normal, w = +-1, the three
// corners of every triangle with one w.
void check_vertex_tangents(const AtlasMesh& a, const std::vector<Vec4f>& t) {
    REQUIRE(t.size() == a.mesh.vertex_count());
    REQUIRE(a.uvs.size() == a.mesh.vertex_count());
    for (std::size_t v = 0; v < t.size(); ++v) {
        REQUIRE(std::fabs(length(xyz(t[v])) - 1) < 1e-5);
        REQUIRE(std::fabs(dot(xyz(t[v]), to_double(a.mesh.normals[v]))) < 1e-4);
        REQUIRE(std::fabs(t[v][3]) == 1.0f);
    }
    for (std::size_t f = 0; f < a.mesh.triangle_count(); ++f) {
        const float w = t[a.mesh.indices[3 * f]][3];
        REQUIRE(t[a.mesh.indices[3 * f + 1]][3] == w);
        REQUIRE(t[a.mesh.indices[3 * f + 2]][3] == w);
    }
}

}  // namespace

TEST_CASE("tangents of a plane: +u, with the glTF sign") {
    // z = 0 facing +z; v runs down the image while y runs up, so the bitangent (image up) is +y.
    AtlasMesh a = test::mirrored_grid(4);
    for (auto& p : a.mesh.positions) p[2] = 0;
    for (auto& n : a.mesh.normals) n = {0, 0, 1};
    for (std::size_t v = 0; v < a.uvs.size(); ++v) a.uvs[v][0] = (a.mesh.positions[v][0] + 1) / 2;
    const std::vector<Vec4f> corners = mikktspace_corner_tangents(a.mesh, a.uvs);
    REQUIRE(corners.size() == a.mesh.indices.size());
    for (const Vec4f& t : corners) {
        CHECK(angle_deg(xyz(t), {1, 0, 0}) < 1e-4);
        CHECK(t[3] == 1.0f);
    }
    // Mirrored in u: the tangent turns around and w changes sign, the bitangent stays +y.
    for (auto& uv : a.uvs) uv[0] = 1 - uv[0];
    for (const Vec4f& t : mikktspace_corner_tangents(a.mesh, a.uvs)) {
        CHECK(angle_deg(xyz(t), {-1, 0, 0}) < 1e-4);
        CHECK(t[3] == -1.0f);
    }
}

TEST_CASE("tangents of the UV sphere follow the parallels") {
    AtlasMesh a = test::uv_sphere(48, 24);
    const std::vector<Vec4f> t = mikktspace_tangents(a);
    check_vertex_tangents(a, t);
    double worst = 0;
    for (std::size_t v = 0; v < t.size(); ++v) {
        const Vec3f& p = a.mesh.positions[v];
        if (std::fabs(p[2]) > 0.9) continue;  // the analytic frame is singular at the poles
        const double phi = std::atan2(p[1], p[0]);
        worst = std::max(worst, angle_deg(xyz(t[v]), {-std::sin(phi), std::cos(phi), 0}));
        REQUIRE(t[v][3] == 1.0f);  // u east, v south: bitangent north, cross(N, east) = north
    }
    // Each triangle's dP/du is a chord of its ring, half a segment (3.75 deg) off the parallel at
    // its ends; the angle-weighted mean stays within that.
    CHECK(worst < 3.75);
    CHECK(worst > 0.1);  // and does not average out exactly: the test can see the weights
}

TEST_CASE("tangents on an atlas of the torus: valid, w = +1") {
    const TriangleMesh mesh = test::sample_surface("sample:torus:64x64x32");
    AtlasMesh a = build_atlas(mesh, {1024, 1, 2});
    const std::size_t vertices = a.mesh.vertex_count();
    const std::vector<Vec4f> t = mikktspace_tangents(a);
    check_vertex_tangents(a, t);
    // Splits only where a chart touches itself at a vertex (two fans of one vertex).
    CHECK(a.mesh.vertex_count() < vertices + vertices / 100);
    for (const Vec4f& x : t) REQUIRE(x[3] == 1.0f);
}

TEST_CASE("tangents split the vertices on a mirror line, and only those") {
    AtlasMesh a = test::mirrored_grid(8);
    for (std::uint32_t v = 0; v < a.mesh.vertex_count(); ++v) a.source_vertex.push_back(v);
    const AtlasMesh before = a;
    const std::vector<Vec4f> t = mikktspace_tangents(a);
    check_vertex_tangents(a, t);
    // The x = 0 column (9 vertices) gets one copy each, for the other orientation.
    CHECK(a.mesh.vertex_count() == before.mesh.vertex_count() + 9);
    for (std::size_t v = before.mesh.vertex_count(); v < a.mesh.vertex_count(); ++v) {
        CHECK(a.mesh.positions[v][0] == 0.0f);
        CHECK(a.mesh.positions[v] == before.mesh.positions[a.source_vertex[v]]);
        CHECK(a.uvs[v] == before.uvs[a.source_vertex[v]]);
    }
    // Same triangles, and the split is invisible to MikkTSpace: the corners get what their vertex has.
    const std::vector<Vec4f> corners = mikktspace_corner_tangents(a.mesh, a.uvs);
    for (std::size_t c = 0; c < a.mesh.indices.size(); ++c) {
        REQUIRE(a.mesh.positions[a.mesh.indices[c]] == before.mesh.positions[before.mesh.indices[c]]);
        REQUIRE(corners[c] == t[a.mesh.indices[c]]);
    }
    // Left half u decreases with x: w = -1 there; right half w = +1.
    for (std::size_t f = 0; f < a.mesh.triangle_count(); ++f) {
        const double x = a.mesh.positions[a.mesh.indices[3 * f]][0] + a.mesh.positions[a.mesh.indices[3 * f + 1]][0] +
                         a.mesh.positions[a.mesh.indices[3 * f + 2]][0];
        CHECK(t[a.mesh.indices[3 * f]][3] == (x > 0 ? 1.0f : -1.0f));
    }
}

TEST_CASE("tangents of degenerate triangles come from a good triangle at the vertex") {
    AtlasMesh a = test::uv_sphere(16, 8);
    const std::vector<Vec4f> corners = mikktspace_corner_tangents(a.mesh, a.uvs);
    // Pole rows: the first triangle of each north-row quad has corners (pole, ring, ring); the
    // second (pole, ring, pole') has two corners at the pole and is degenerate. Its ring corner
    // gets the frame of the same vertex in the good triangle.
    for (int j = 0; j < 16; ++j) {
        const std::size_t good = 2 * j, bad = 2 * j + 1;
        CHECK(corners[3 * bad + 1] == corners[3 * good + 2]);
    }
}

TEST_CASE("tangents: bad input") {
    AtlasMesh a = test::mirrored_grid(2);
    std::vector<Vec2f> short_uvs(a.uvs.begin(), a.uvs.end() - 1);
    CHECK_THROWS_AS(mikktspace_corner_tangents(a.mesh, short_uvs), Error);
    a.mesh.indices.push_back(0);
    CHECK_THROWS_AS(mikktspace_corner_tangents(a.mesh, a.uvs), Error);
    a.mesh.indices.back() = 1000;
    a.mesh.indices.insert(a.mesh.indices.end(), {0, 1});
    CHECK_THROWS_AS(mikktspace_corner_tangents(a.mesh, a.uvs), Error);
    CHECK(mikktspace_corner_tangents(TriangleMesh{}, {}).empty());
}
