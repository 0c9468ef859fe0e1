// Decimation keeps topology and orientation: sphere and torus at 1 %, both decimators.
#include <catch2/catch.hpp>

#include "../surface/mesh_checks_mc.hpp"
#include "isokit/bake/decimate.hpp"
#include "isokit/error.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"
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

}  // namespace

TEST_CASE("decimation keeps the Euler characteristic, manifoldness and face sides", "[decimate]") {
    for (const char* spec : {"sample:sphere:64x64x64", "sample:torus:128x128x64"}) {
        const Sample s = make_sample(parse_sample_spec(spec));
        const TriangleMesh fine = extract(s);
        const auto fine_report = mc_test::check_mesh(fine, s.volume);
        REQUIRE(fine_report.closed_manifold());
        for (const Decimator d : {Decimator::meshopt, Decimator::openmesh}) {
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
    for (const Decimator d : {Decimator::meshopt, Decimator::openmesh}) {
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
