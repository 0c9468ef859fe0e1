// Marching cubes geometry and contract: closed sphere and torus with the right Euler characteristic,
// vertex positions, normals against the analytic gradient, orientation, determinism, empty results.
#include <catch2/catch.hpp>

#include <cstring>
#include <deque>

#include "isokit/error.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "mesh_checks_mc.hpp"

using namespace isokit;
using mc_test::check_mesh;
using mc_test::volume_from;

namespace {

TriangleMesh extract(const Volume& v, double iso, int threads = 0, const char* filter = "central",
                     MarchingCubesStats* st = nullptr) {
    const GradientField field(v, make_filter(parse_filter(filter)));
    MarchingCubesOptions opt;
    opt.threads = threads;
    return marching_cubes(v, iso, field, opt, st);
}

double angle_deg(const Vec3& a, const Vec3& b) {
    const double c = dot(a, b) / (length(a) * length(b));
    return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

}  // namespace

TEST_CASE("3x3x3 with one inside voxel gives a closed octahedron", "[marching_cubes]") {
    const Volume v =
        volume_from<float>({3, 3, 3}, [](auto i, auto j, auto k) { return (i == 1 && j == 1 && k == 1) ? 1.0 : 0.0; });
    const TriangleMesh m = extract(v, 0.5);
    const auto r = check_mesh(m, v);
    INFO(r);
    CHECK(r.closed_manifold());
    CHECK(m.vertex_count() == 6);
    CHECK(m.triangle_count() == 8);
    CHECK(r.euler() == 2);
    // Normals point away from the high centre.
    for (std::size_t q = 0; q < m.vertex_count(); ++q) {
        const Vec3 out = to_double(m.positions[q]) - Vec3{1, 1, 1};
        CHECK(dot(out, to_double(m.normals[q])) > 0.99 * length(out));
    }
}

TEST_CASE("sample sphere: closed, Euler characteristic 2, positions and normals", "[marching_cubes]") {
    for (const char* spec : {"sample:sphere:12x12x12", "sample:sphere:33x30x28", "sample:sphere:48x48x48"}) {
        const Sample s = make_sample(parse_sample_spec(spec));
        for (const double iso : {0.4, 0.5, 0.8}) {
            const TriangleMesh m = extract(s.volume, iso);
            const auto r = check_mesh(m, s.volume);
            INFO(r);
            INFO(spec << " iso " << iso);
            CHECK(r.closed_manifold());
            CHECK(r.euler() == 2);
            CHECK(r.components == 1);
            // First-order distance to the analytic surface, in voxels (spacing 1).
            double worst = 0;
            for (const auto& p : m.positions) {
                const Vec3 q = to_double(p);
                worst = std::max(worst, std::abs(s.truth.value(q) - iso) / length(s.truth.gradient(q)));
            }
            CHECK(worst < 0.5);
        }
    }
}

TEST_CASE("sphere normals agree with the analytic gradient; triangles wind with them", "[marching_cubes]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:64x64x64"));
    for (const char* filter : {"goss:4", "central"}) {
        MarchingCubesStats st;
        const TriangleMesh m = extract(s.volume, s.iso, 0, filter, &st);
        double sum = 0;
        for (std::size_t q = 0; q < m.vertex_count(); ++q)
            sum += angle_deg(to_double(m.normals[q]), -1.0 * s.truth.gradient(to_double(m.positions[q])));
        const double mean = sum / double(m.vertex_count());
        INFO(filter << " mean angle " << mean);
        CHECK(mean < 1.0);
        CHECK(st.fallback_normals == 0);
        // Gradients only where needed: at most the two ends of every vertex's edge.
        CHECK(st.gradient_points <= 2 * m.vertex_count());
        CHECK(st.gradient_points > m.vertex_count() / 4);
        std::size_t against = 0;
        for (std::size_t t = 0; t < m.triangle_count(); ++t) {
            const std::uint32_t* v = &m.indices[3 * t];
            const Vec3 a = to_double(m.positions[v[0]]), b = to_double(m.positions[v[1]]),
                       c = to_double(m.positions[v[2]]);
            const Vec3 nsum = to_double(m.normals[v[0]]) + to_double(m.normals[v[1]]) + to_double(m.normals[v[2]]);
            if (dot(cross(b - a, c - a), nsum) <= 0) ++against;
        }
        CHECK(against == 0);
    }
}

TEST_CASE("sample torus: closed, Euler characteristic 0", "[marching_cubes]") {
    for (const char* spec : {"sample:torus:56x56x30", "sample:torus:80x80x40"}) {
        const Sample s = make_sample(parse_sample_spec(spec));
        for (const double iso : {s.iso - 0.5, s.iso, s.iso + 0.5}) {
            const TriangleMesh m = extract(s.volume, iso);
            const auto r = check_mesh(m, s.volume);
            INFO(r);
            INFO(spec << " iso " << iso);
            CHECK(r.closed_manifold());
            CHECK(r.components == 1);
            CHECK(r.euler() == 0);
        }
    }
}

TEST_CASE("output bytes are identical for 1, 2 and N threads", "[marching_cubes]") {
    const Sample s = make_sample(parse_sample_spec("sample:torus:96x96x48"));
    const TriangleMesh ref = extract(s.volume, s.iso, 1, "goss:4");
    REQUIRE(ref.triangle_count() > 1000);
    for (const int threads : {2, 3, 8, 0}) {
        const TriangleMesh m = extract(s.volume, s.iso, threads, "goss:4");
        INFO("threads " << threads);
        REQUIRE(m.positions.size() == ref.positions.size());
        REQUIRE(m.indices.size() == ref.indices.size());
        CHECK(std::memcmp(m.positions.data(), ref.positions.data(), ref.positions.size() * sizeof(Vec3f)) == 0);
        CHECK(std::memcmp(m.normals.data(), ref.normals.data(), ref.normals.size() * sizeof(Vec3f)) == 0);
        CHECK(std::memcmp(m.indices.data(), ref.indices.data(), ref.indices.size() * sizeof(std::uint32_t)) == 0);
    }
}

namespace {

bool same_bytes(const std::vector<Vec3f>& a, const std::vector<Vec3f>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3f)) == 0;
}

// marching_cubes_multi against one marching_cubes run per filter: same bytes, summed statistics.
void check_multi_matches_single(const Volume& v, double iso, const std::vector<const char*>& names, int threads) {
    std::deque<GradientField> fields;  // emplace_back never moves them
    for (const char* name : names) fields.emplace_back(v, make_filter(parse_filter(name)));
    std::vector<const GradientField*> pointers;
    for (const GradientField& f : fields) pointers.push_back(&f);
    MarchingCubesOptions opt;
    opt.threads = threads;
    MarchingCubesStats multi_stats;
    const MultiNormalMesh multi = marching_cubes_multi(v, iso, pointers, opt, &multi_stats);
    REQUIRE(multi.normals.size() == names.size());
    std::size_t fallback = 0, points = 0;
    for (std::size_t f = 0; f < names.size(); ++f) {
        INFO("filter " << names[f] << ", threads " << threads);
        MarchingCubesStats st;
        const TriangleMesh single = marching_cubes(v, iso, fields[f], opt, &st);
        fallback += st.fallback_normals;
        points += st.gradient_points;
        CHECK(same_bytes(multi.positions, single.positions));
        CHECK(same_bytes(multi.normals[f], single.normals));
        CHECK(multi.indices == single.indices);
        const TriangleMesh copy = multi.mesh(f);
        CHECK(same_bytes(copy.normals, single.normals));
        CHECK(multi_stats.triangles == st.triangles);
        CHECK(multi_stats.interior_vertices == st.interior_vertices);
    }
    CHECK(multi_stats.fallback_normals == fallback);
    CHECK(multi_stats.gradient_points == points);
}

}  // namespace

TEST_CASE("several filters at once give each filter's marching cubes byte for byte", "[marching_cubes]") {
    const Sample torus = make_sample(parse_sample_spec("sample:torus:64x64x32"));
    for (const int threads : {1, 2})
        check_multi_matches_single(torus.volume, torus.iso, {"central", "goss:4", "goss:16:9", "sobel", "farid5"},
                                   threads);
    // Alternating slices along x: the central difference vanishes at every grid point, so its
    // normals all come from the area-weighted fallback while the 3x3x3 and Goss kernels differ.
    const Volume stripes = mc_test::volume_from<float>({8, 5, 5}, [](auto i, auto, auto) { return double(i % 2); });
    check_multi_matches_single(stripes, 0.5, {"central", "goss:8", "sobel"}, 2);
    MarchingCubesStats st;
    const GradientField central(stripes, make_filter(parse_filter("central")));
    (void)marching_cubes(stripes, 0.5, central, {}, &st);
    CHECK(st.fallback_normals > 0);
}

TEST_CASE("marching_cubes_multi refuses an empty or mismatched field list", "[marching_cubes]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:12x12x12"));
    const Sample other = make_sample(parse_sample_spec("sample:sphere:10x12x12"));
    const GradientField wrong(other.volume, make_filter(parse_filter("central")));
    const GradientField right(s.volume, make_filter(parse_filter("central")));
    CHECK_THROWS_AS(marching_cubes_multi(s.volume, s.iso, std::span<const GradientField* const>{}), Error);
    const GradientField* mixed[2] = {&right, &wrong};
    CHECK_THROWS_AS(marching_cubes_multi(s.volume, s.iso, mixed), Error);
    const GradientField* null_field[1] = {nullptr};
    CHECK_THROWS_AS(marching_cubes_multi(s.volume, s.iso, null_field), Error);
    const MultiNormalMesh m = marching_cubes_multi(s.volume, s.iso, std::span<const GradientField* const>(mixed, 1));
    CHECK_THROWS_AS(m.mesh(1), Error);
}

TEST_CASE("an iso value outside the value range gives a valid empty mesh", "[marching_cubes]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:16x16x16"));
    for (const double iso : {2.0, -1.0, 1e30}) {
        MarchingCubesStats st;
        const TriangleMesh m = extract(s.volume, iso, 0, "central", &st);
        CHECK(m.vertex_count() == 0);
        CHECK(m.triangle_count() == 0);
        CHECK(m.normals.empty());
        CHECK(st.vertices == 0);
    }
    const Volume one = volume_from<std::uint16_t>({1, 1, 1}, [](auto, auto, auto) { return 7; });
    CHECK(extract(one, 7.0).vertex_count() == 0);
    // A single slice has crossed edges but no cells: no surface, and no stray vertices.
    const Volume slice = volume_from<float>({6, 5, 1}, [](double i, double j, auto) { return i + j; });
    const TriangleMesh flat = extract(slice, 4.5);
    CHECK(flat.vertex_count() == 0);
    CHECK(flat.triangle_count() == 0);
}

TEST_CASE("integer voxels, value scaling and spacing are honoured", "[marching_cubes]") {
    // Same sphere as u16 with a scale, anisotropic spacing and an origin.
    Volume v = volume_from<std::uint16_t>({20, 22, 12}, [](double i, double j, double k) {
        const double x = i - 9.6, y = j - 10.3, z = (k - 5.7) * 2;
        return 1000.0 * std::exp(-(x * x + y * y + z * z) / 40.0);
    });
    v.spacing = {0.5, 0.5, 1.0};
    v.origin = {10, -3, 2};
    v.scale = 0.001;
    v.offset = 1.0;
    const TriangleMesh m = extract(v, 1.5);
    const auto r = check_mesh(m, v);
    INFO(r);
    CHECK(r.closed_manifold());
    CHECK(r.euler() == 2);
    for (std::size_t q = 0; q < m.vertex_count(); ++q) {
        const Vec3 p = to_double(m.positions[q]);
        const Vec3 c{10 + 9.6 * 0.5, -3 + 10.3 * 0.5, 2 + 5.7};
        const Vec3 d = p - c;
        // The analytic surface: ellipsoid x^2 + y^2 + z^2 = 40 ln 2 in index units (z doubled).
        const double rho =
            std::sqrt((d[0] / 0.5) * (d[0] / 0.5) + (d[1] / 0.5) * (d[1] / 0.5) + (2 * d[2]) * (2 * d[2]));
        CHECK(std::abs(rho - std::sqrt(40 * std::log(2.0))) < 0.6);
        CHECK(dot(to_double(m.normals[q]), d) > 0);
    }
    const GradientField field(v, make_filter(parse_filter("central")));
    MarchingCubesOptions bad;
    bad.threads = -1;
    CHECK_THROWS_AS(marching_cubes(v, 1.5, field, bad), Error);
    CHECK_THROWS_AS(marching_cubes(v, std::nan(""), field), Error);
}

TEST_CASE("on the paper's torus Goss normals beat center-difference normals", "[marching_cubes]") {
    const Sample s = make_sample(parse_sample_spec("sample:torus:96x96x48"));
    double mean[2] = {0, 0};
    const char* filters[2] = {"central", "goss:4"};
    for (int q = 0; q < 2; ++q) {
        const TriangleMesh m = extract(s.volume, s.iso, 0, filters[q]);
        for (std::size_t v = 0; v < m.vertex_count(); ++v)
            mean[q] += angle_deg(to_double(m.normals[v]), -1.0 * s.truth.gradient(to_double(m.positions[v])));
        mean[q] /= double(m.vertex_count());
    }
    INFO("mean angle central " << mean[0] << ", goss:4 " << mean[1]);
    CHECK(mean[1] < 0.9 * mean[0]);
    CHECK(mean[1] < 15.0);
}
