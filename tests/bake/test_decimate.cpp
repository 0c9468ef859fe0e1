// Decimation keeps topology and orientation (sphere and torus at 1 %, every decimator) and stops at
// the topological floor on a lattice of handles, which closing the volume removes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "../surface/mesh_checks_mc.hpp"
#include "isokit/bake/decimate.hpp"
#include "isokit/error.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/close_handles.hpp"
#include "isokit/surface/marching_cubes.hpp"

using namespace isokit;

namespace {

TriangleMesh extract(const Sample& s) {
    const GradientField field(s.volume, make_filter(parse_filter("central")));
    return marching_cubes(s.volume, s.iso, field);
}

std::size_t flipped(const TriangleMesh& m) {
    std::size_t n = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const std::uint32_t* v = &m.indices[3 * t];
        const Vec3 a = to_double(m.positions[v[0]]), b = to_double(m.positions[v[1]]), c = to_double(m.positions[v[2]]);
        const Vec3 n3 = to_double(m.normals[v[0]]) + to_double(m.normals[v[1]]) + to_double(m.normals[v[2]]);
        if (dot(cross(b - a, c - a), n3) <= 0) ++n;
    }
    return n;
}

// A plate 8 voxels thick pierced by holes x holes round holes of radius 1.5 voxels, 6 apart: the
// region above 0 of a signed distance, whose iso-surface is closed with genus holes^2.
Volume holed_plate(std::size_t holes) {
    const std::size_t n = 6 * holes + 6;
    Volume v = make_volume({n, n, 16}, VoxelType::f32);
    auto& f = std::get<std::vector<float>>(v.voxels);
    for (std::size_t k = 0; k < 16; ++k)
        for (std::size_t j = 0; j < n; ++j)
            for (std::size_t i = 0; i < n; ++i) {
                double d = std::min(double(k) - 3.5, 11.5 - double(k));  // inside the plate: > 0
                d = std::min(
                    {d, double(i) - 2.5, double(n) - 3.5 - double(i), double(j) - 2.5, double(n) - 3.5 - double(j)});
                // The nearest hole's centre lies at 6 + 6a on each axis.
                auto centre = [&](std::size_t x) {
                    const double a = std::clamp(std::round((double(x) - 6) / 6), 0.0, double(holes - 1));
                    return 6 + 6 * a;
                };
                const double hole = std::hypot(double(i) - centre(i), double(j) - centre(j)) - 1.5;
                f[v.index(i, j, k)] = float(std::min(d, hole));
            }
    return v;
}

// The Jungerman-Ringel floor of a closed orientable surface of Euler characteristic `euler`.
std::size_t closed_floor(long euler) {
    const long v = euler == -2 ? 10 : long(std::ceil((7 + std::sqrt(49.0 - 24.0 * double(euler))) / 2 - 1e-9));
    return std::size_t(2 * (v - euler));
}

}  // namespace

TEST_CASE("the topological floor: 4 faces a sphere, 14 a torus, 4 (g - 1) + 2 V for genus g", "[decimate]") {
    const TriangleMesh sphere = extract(make_sample(parse_sample_spec("sample:sphere:32x32x32")));
    const TriangleMesh torus = extract(make_sample(parse_sample_spec("sample:torus:128x128x64")));
    CHECK(topological_face_floor(sphere).faces == 4);
    CHECK(topological_face_floor(torus).faces == 14);
    TriangleMesh both = sphere;
    for (const Vec3f& p : torus.positions) both.positions.push_back(p), both.normals.push_back({0, 0, 1});
    for (const std::uint32_t i : torus.indices) both.indices.push_back(i + std::uint32_t(sphere.vertex_count()));
    const FaceFloor f = topological_face_floor(both);
    CHECK(f.faces == 18);
    CHECK(f.components == 2);
    CHECK(f.euler == 2);
    CHECK(closed_floor(-2) == 24);  // genus 2: 10 vertices, not the 9 of the formula
    // A sphere cut by the volume's faces: every border edge stays, so at least B - 2 X faces per piece.
    const Sample s = make_sample(parse_sample_spec("sample:sphere:40x40x40"));
    const GradientField field(s.volume, make_filter(parse_filter("central")));
    const TriangleMesh open = marching_cubes(s.volume, 0.2, field);
    const FaceFloor of = topological_face_floor(open);
    const MeshTopology t = mesh_topology(open);
    REQUIRE(t.boundary_edges > 0);
    CHECK(of.border_edges == t.boundary_edges);
    CHECK(long(of.faces) >= long(t.boundary_edges) - 2 * t.euler);
}

TEST_CASE("a lattice of handles: decimation stops near the topological floor and says why", "[decimate]") {
    constexpr std::size_t kHoles = 8;
    const Volume plate = holed_plate(kHoles);
    const GradientField field(plate, make_filter(parse_filter("central")));
    const TriangleMesh fine = marching_cubes(plate, 0, field);
    const auto fine_report = mc_test::check_mesh(fine, plate);
    REQUIRE(fine_report.closed_manifold());
    const long genus = long(kHoles * kHoles);
    REQUIRE(fine_report.euler() == 2 - 2 * genus);
    const std::size_t floor = closed_floor(2 - 2 * genus);
    CHECK(topological_face_floor(fine).faces == floor);
    for (const Decimator d : {Decimator::meshopt, Decimator::collapse}) {
        INFO(decimator_name(d));
        DecimateOptions o;
        o.decimator = d;
        DecimateStats st;
        const TriangleMesh coarse = decimate(fine, 100, o, &st);
        const auto r = mc_test::check_mesh(coarse, plate);
        INFO(r << " shortfall: " << st.shortfall);
        CHECK(r.closed_manifold());
        CHECK(r.euler() == fine_report.euler());
        CHECK(flipped(coarse) == 0);
        CHECK(st.floor_faces == floor);
        CHECK(st.target_faces == 100);
        CHECK_FALSE(st.reached());
        CHECK(st.shortfall.find("topology needs at least " + std::to_string(floor) + " faces") != std::string::npos);
        CHECK(coarse.triangle_count() >= floor);
        // The smallest count the geometry allows: within a small factor of the floor, from the fine faces.
        CHECK(coarse.triangle_count() <= 3 * floor);
        CHECK(st.faces == coarse.triangle_count());
    }
    // Closing the plate's inside by 2 voxels fills the holes of radius 1.5: a sphere, which decimates
    // to the target.
    const Volume closed = close_inside(plate, 2);
    const GradientField closed_field(closed, make_filter(parse_filter("central")));
    const TriangleMesh solid = marching_cubes(closed, 0, closed_field);
    const auto solid_report = mc_test::check_mesh(solid, closed);
    CHECK(solid_report.closed_manifold());
    CHECK(solid_report.euler() == 2);
    DecimateStats st;
    const TriangleMesh coarse = decimate(solid, 100, {}, &st);
    CHECK(st.reached());
    CHECK(st.shortfall.empty());
    CHECK(mesh_topology(coarse).euler == 2);
    CHECK(coarse.triangle_count() <= 110);
    // Away from the holes the closing leaves every voxel as it was.
    const auto& a = std::get<std::vector<float>>(plate.voxels);
    const auto& b = std::get<std::vector<float>>(closed.voxels);
    std::size_t same = 0;
    for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == b[i];
    CHECK(same > a.size() / 2);
    CHECK_THROWS_AS(close_inside(plate, -1), Error);
}

TEST_CASE("decimation keeps the Euler characteristic, manifoldness and face sides", "[decimate]") {
    for (const char* spec : {"sample:sphere:64x64x64", "sample:torus:128x128x64"}) {
        const Sample s = make_sample(parse_sample_spec(spec));
        const TriangleMesh fine = extract(s);
        const auto fine_report = mc_test::check_mesh(fine, s.volume);
        REQUIRE(fine_report.closed_manifold());
        for (const Decimator d : {Decimator::meshopt, Decimator::openmesh, Decimator::collapse}) {
            INFO(spec << " " << decimator_name(d));
            DecimateOptions o;
            o.decimator = d;
            DecimateStats st;
            const std::size_t target = resolve_face_target(parse_face_target("1%"), fine.triangle_count());
            const TriangleMesh coarse = decimate(fine, target, o, &st);
            const auto r = mc_test::check_mesh(coarse, s.volume);
            INFO(r << " passes " << st.passes);
            CHECK(r.closed_manifold());
            CHECK(r.euler() == fine_report.euler());
            CHECK(r.components == fine_report.components);
            CHECK(flipped(coarse) == 0);
            CHECK(coarse.triangle_count() <= target * 3 / 2);
            CHECK(coarse.triangle_count() >= target / 2);
            CHECK(st.faces == coarse.triangle_count());
            // OpenMesh's aspect-ratio and normal limits may stop it above the target; it then says so.
            if (d != Decimator::openmesh) CHECK(st.reached());
            CHECK(st.shortfall.empty() == st.reached());
            // Coarse vertices are fine vertices with their normals.
            std::map<Vec3f, Vec3f> fine_normal;
            for (std::size_t v = 0; v < fine.vertex_count(); ++v) fine_normal[fine.positions[v]] = fine.normals[v];
            std::size_t foreign = 0;
            for (std::size_t v = 0; v < coarse.vertex_count(); ++v) {
                const auto it = fine_normal.find(coarse.positions[v]);
                if (it == fine_normal.end() || it->second != coarse.normals[v]) ++foreign;
            }
            CHECK(foreign == 0);
            const MeshTopology t = mesh_topology(coarse);
            CHECK(t.euler == fine_report.euler());
            CHECK(t.manifold);
        }
    }
}

TEST_CASE("decimation keeps a border where the surface leaves the volume", "[decimate]") {
    // A sphere cut by the volume's faces: the iso-surface is open on the border planes.
    const Sample s = make_sample(parse_sample_spec("sample:sphere:40x40x40"));
    const GradientField field(s.volume, make_filter(parse_filter("central")));
    const TriangleMesh fine = marching_cubes(s.volume, 0.2, field);
    const MeshTopology ft = mesh_topology(fine);
    REQUIRE(ft.boundary_edges > 0);
    for (const Decimator d : {Decimator::meshopt, Decimator::openmesh, Decimator::collapse}) {
        DecimateOptions o;
        o.decimator = d;
        const TriangleMesh coarse = decimate(fine, fine.triangle_count() / 20, o);
        const MeshTopology t = mesh_topology(coarse);
        INFO(decimator_name(d));
        CHECK(t.manifold);
        CHECK(t.euler == ft.euler);
        CHECK(t.boundary_edges == ft.boundary_edges);
        CHECK(flipped(coarse) == 0);
    }
}

TEST_CASE("face targets: counts, percentages, bad values", "[decimate]") {
    CHECK(parse_face_target("250").count == 250);
    CHECK(parse_face_target("2.5%").percent == 2.5);
    CHECK(resolve_face_target(parse_face_target("1%"), 100000) == 1000);
    CHECK(resolve_face_target(parse_face_target("1%"), 10) == 4);
    CHECK_THROWS_WITH(parse_face_target("0"), Catch::StartsWith("faces: ") && Catch::Contains("at least 1"));
    CHECK_THROWS_WITH(parse_face_target("ten", "--faces"), Catch::StartsWith("--faces: "));
    CHECK_THROWS_AS(parse_face_target("0%"), Error);
    CHECK_THROWS_AS(parse_face_target("101%"), Error);
    CHECK_THROWS_AS(parse_face_target("-5"), Error);
    CHECK_THROWS_AS(parse_face_target(""), Error);
    CHECK_THROWS_WITH(resolve_face_target(parse_face_target("5000"), 100), Catch::Contains("only 100"));
    CHECK_THROWS_AS(decimate(TriangleMesh{}, 0), Error);
    CHECK(decimate(TriangleMesh{}, 10).triangle_count() == 0);
    CHECK_THROWS_AS(parse_decimator("qslim"), Error);
}
