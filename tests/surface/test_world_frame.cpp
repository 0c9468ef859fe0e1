// Extraction in the world frame: vertices at origin + D (index * spacing), normals the world
// gradient D^-T g, winding reversed for mirrored frames; identity directions change nothing.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/dividing_cubes.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "isokit/world_frame.hpp"
#include "mesh_checks_mc.hpp"

using namespace isokit;

namespace {

Mat3 rotation(const Vec3& axis, double angle) {
    const Vec3 u = (1 / length(axis)) * axis;
    const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
    return {{{t * u[0] * u[0] + c, t * u[0] * u[1] - s * u[2], t * u[0] * u[2] + s * u[1]},
             {t * u[0] * u[1] + s * u[2], t * u[1] * u[1] + c, t * u[1] * u[2] - s * u[0]},
             {t * u[0] * u[2] - s * u[1], t * u[1] * u[2] + s * u[0], t * u[2] * u[2] + c}}};
}

// Values of an off-centre ellipsoid f(x) = 1 - |A (x - c)|^2 sampled at the world positions of a
// grid with the given spacing, directions and origin; inside is f >= 0.
struct Ellipsoid {
    Vec3 centre{0, 0, 0};
    Vec3 radii{1, 1, 1};
    double value(const Vec3& x) const {
        double s = 0;
        for (int a = 0; a < 3; ++a) s += (x[a] - centre[a]) * (x[a] - centre[a]) / (radii[a] * radii[a]);
        return 1 - s;
    }
    Vec3 gradient(const Vec3& x) const {
        Vec3 g;
        for (int a = 0; a < 3; ++a) g[a] = -2 * (x[a] - centre[a]) / (radii[a] * radii[a]);
        return g;
    }
};

Volume sampled(const Ellipsoid& e, Dims dims, Vec3 spacing, Mat3 directions, Vec3 origin) {
    Volume v = make_volume(dims, VoxelType::f32, "test volume");
    v.spacing = spacing;
    v.directions = directions;
    v.origin = origin;
    auto& data = std::get<std::vector<float>>(v.voxels);
    for (std::size_t k = 0; k < dims[2]; ++k)
        for (std::size_t j = 0; j < dims[1]; ++j)
            for (std::size_t i = 0; i < dims[0]; ++i)
                data[v.index(i, j, k)] = static_cast<float>(e.value(v.world(double(i), double(j), double(k))));
    v.source = "test volume";
    return v;
}

double mean_error(const TriangleMesh& m, const std::function<Vec3(const Vec3&)>& truth) {
    double sum = 0;
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        const Vec3 g = -1.0 * truth(to_double(m.positions[i]));
        const double c = dot(to_double(m.normals[i]), g) / (length(to_double(m.normals[i])) * length(g));
        sum += std::acos(std::clamp(c, -1.0, 1.0)) * 180 / M_PI;
    }
    return sum / double(m.vertex_count());
}

// Signed enclosed volume (divergence theorem): positive when the winding faces outward.
double signed_volume(const TriangleMesh& m) {
    double s = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3 a = to_double(m.positions[m.indices[3 * t]]), b = to_double(m.positions[m.indices[3 * t + 1]]),
                   c = to_double(m.positions[m.indices[3 * t + 2]]);
        s += dot(a, cross(b, c)) / 6;
    }
    return s;
}

// Triangles whose winding normal points against their vertices' normals.
std::size_t winding_disagreements(const TriangleMesh& m) {
    std::size_t bad = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const std::uint32_t* v = &m.indices[3 * t];
        const Vec3 a = to_double(m.positions[v[0]]);
        const Vec3 face = cross(to_double(m.positions[v[1]]) - a, to_double(m.positions[v[2]]) - a);
        const Vec3 n = to_double(m.normals[v[0]]) + to_double(m.normals[v[1]]) + to_double(m.normals[v[2]]);
        if (dot(face, n) <= 0) ++bad;
    }
    return bad;
}

}  // namespace

TEST_CASE("world frame: identity directions give the index-frame bytes", "[world]") {
    const Sample s = make_sample(parse_sample_spec("sample:torus:56x52x32"));
    const GradientField field(s.volume, make_filter(parse_filter("goss:4")));
    MarchingCubesOptions world, index;
    index.frame = Frame::index;
    const TriangleMesh a = marching_cubes(s.volume, s.iso, field, world);
    const TriangleMesh b = marching_cubes(s.volume, s.iso, field, index);
    REQUIRE(a.vertex_count() > 1000);
    CHECK(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3f)) == 0);
    CHECK(std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(Vec3f)) == 0);
    CHECK(a.indices == b.indices);
}

TEST_CASE("world frame: vertices at origin + D (index * spacing), for mesh and points", "[world]") {
    const Ellipsoid e{{3, -2, 5}, {9, 7, 6}};
    const Mat3 r = rotation({1, 2, 3}, 0.7);
    const Volume v = sampled(e, {24, 22, 20}, {1, 1.25, 1.5}, r, {-10, -12, -6});
    const GradientField field(v, make_filter(parse_filter("central")));
    MarchingCubesOptions index;
    index.frame = Frame::index;
    const TriangleMesh world = marching_cubes(v, 0.0, field);
    const TriangleMesh grid = marching_cubes(v, 0.0, field, index);
    REQUIRE(world.vertex_count() == grid.vertex_count());
    REQUIRE(world.vertex_count() > 500);
    double worst = 0;
    for (std::size_t i = 0; i < world.vertex_count(); ++i) {
        const Vec3 p = to_double(grid.positions[i]) - v.origin;
        const Vec3 expected = v.world(p[0] / v.spacing[0], p[1] / v.spacing[1], p[2] / v.spacing[2]);
        worst = std::max(worst, length(to_double(world.positions[i]) - expected));
    }
    CHECK(worst < 1e-5 * 30);
    // The surface lies on the ellipsoid in world coordinates: f ~ 0 at every vertex.
    double off = 0;
    for (const Vec3f& p : world.positions) off = std::max(off, std::abs(e.value(to_double(p))));
    CHECK(off < 0.05);

    DividingCubesOptions dco, dci;
    dci.frame = Frame::index;
    const PointCloud pw = dividing_cubes(v, 0.0, field, dco), pi = dividing_cubes(v, 0.0, field, dci);
    REQUIRE(pw.size() == pi.size());
    REQUIRE(pw.size() > 100);
    double dist = 0;
    for (std::size_t i = 0; i < pw.size(); ++i)
        dist = std::max(dist, length(to_double(pw.positions[i]) - index_to_world(v, to_double(pi.positions[i]))));
    CHECK(dist < 1e-4);
    CHECK(mean_error(TriangleMesh{pw.positions, pw.normals, {}}, [&](const Vec3& x) { return e.gradient(x); }) < 2.0);
}

TEST_CASE("world frame: a mirrored twin gives the same surface, outward normals, consistent winding", "[world]") {
    const Ellipsoid e{{1.5, -0.5, 2}, {8, 6, 5}};
    const Dims dims{26, 22, 20};
    const Vec3 spacing{1, 1.2, 0.9};
    const Vec3 origin{-12, -13, -7};
    const Volume plain = sampled(e, dims, spacing, identity3(), origin);
    // The twin stores x reversed: index i sits at world x = origin' - i * sx.
    const Vec3 flipped_origin{origin[0] + double(dims[0] - 1) * spacing[0], origin[1], origin[2]};
    const Volume flipped = sampled(e, dims, spacing, {{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, flipped_origin);
    for (const char* spec : {"central", "goss:4"}) {
        INFO(spec);
        const GradientField fp(plain, make_filter(parse_filter(spec))), ff(flipped, make_filter(parse_filter(spec)));
        const TriangleMesh a = marching_cubes(plain, 0.0, fp), b = marching_cubes(flipped, 0.0, ff);
        REQUIRE(a.vertex_count() == b.vertex_count());
        REQUIRE(a.triangle_count() == b.triangle_count());
        const mc_test::MeshReport ra = mc_test::check_mesh(a, plain), rb = mc_test::check_mesh(b, flipped);
        CHECK(ra.orientation_conflicts == 0);
        CHECK(rb.orientation_conflicts == 0);
        CHECK(rb.euler() == 2);
        CHECK(winding_disagreements(a) == 0);
        CHECK(winding_disagreements(b) == 0);
        CHECK(signed_volume(a) > 0);
        CHECK(signed_volume(b) == Approx(signed_volume(a)).epsilon(1e-6));
        const Bounds ba = bounds_of(a.positions), bb = bounds_of(b.positions);
        for (int k = 0; k < 3; ++k) {
            CHECK(bb.lo[k] == Approx(ba.lo[k]).margin(1e-4));
            CHECK(bb.hi[k] == Approx(ba.hi[k]).margin(1e-4));
        }
        const auto truth = [&](const Vec3& x) { return e.gradient(x); };
        CHECK(mean_error(b, truth) == Approx(mean_error(a, truth)).margin(1e-3));
        // Without the winding reversal the flipped mesh would be inside out:
        TriangleMesh unreversed = marching_cubes(flipped, 0.0, ff);
        winding_to_world(flipped, unreversed.indices);
        CHECK(signed_volume(unreversed) < 0);
    }
}

TEST_CASE("world frame: rotated anisotropic volume, normals no worse than the axis-aligned twin", "[world]") {
    // The same voxels: once axis-aligned, once written with a rotation. The true field of the rotated
    // file is the twin's, carried along by the rotation.
    const Sample s = make_sample(parse_sample_spec("sample:torus:64x56x40"));
    Volume aligned = s.volume;
    aligned.spacing = {1, 1.5, 2.25};
    const Vec3 sc = aligned.spacing;
    // The sample's truth is in voxel units; with the new spacing its argument scales per axis.
    const auto index_truth = [&](const Vec3& p) {
        const Vec3 g = s.truth.gradient({p[0] / sc[0], p[1] / sc[1], p[2] / sc[2]});
        return Vec3{g[0] / sc[0], g[1] / sc[1], g[2] / sc[2]};
    };
    Volume rotated = aligned;
    rotated.directions = rotation({0.3, -1, 0.6}, 1.1);
    rotated.origin = {5, -7, 11};
    for (const char* spec : {"central", "goss:4", "sobel"}) {
        INFO(spec);
        const GradientField fa(aligned, make_filter(parse_filter(spec))), fr(rotated, make_filter(parse_filter(spec)));
        const TriangleMesh a = marching_cubes(aligned, s.iso, fa), r = marching_cubes(rotated, s.iso, fr);
        const double ea = mean_error(a, index_truth);
        const auto rotated_truth = [&](const Vec3& p) { return index_truth(p - rotated.origin); };
        const double er = mean_error(r, world_gradient(rotated, rotated_truth));
        INFO("aligned " << ea << " deg, rotated " << er << " deg");
        CHECK(ea < 20);
        CHECK(er <= ea + 1e-3);
        // The normals really are in the world: against the truth left unrotated they are far off.
        const auto unrotated = [&](const Vec3& x) { return index_truth(world_to_index(rotated, x) - rotated.origin); };
        CHECK(mean_error(r, unrotated) > 10);
    }
}

TEST_CASE("world frame: sheared grid, normals from the pulled-back gradient", "[world]") {
    // A grid whose y axis leans 25 degrees towards x (a tilted-gantry CT): the surface and the
    // normals must follow the world-space ellipsoid the voxels sample.
    const Ellipsoid e{{0.5, 1, -0.5}, {9, 8, 7}};
    const double lean = 25 * M_PI / 180;
    const Mat3 shear{{{1, std::sin(lean), 0}, {0, std::cos(lean), 0}, {0, 0, 1}}};
    const Dims dims{40, 32, 24};
    const Volume sheared = sampled(e, dims, {0.8, 0.9, 1}, shear, {-20, -13, -12});
    const Volume straight = sampled(e, dims, {0.8, 0.9, 1}, identity3(), {-15, -13, -12});
    const auto truth = [&](const Vec3& x) { return e.gradient(x); };
    for (const char* spec : {"central", "goss:4"}) {
        INFO(spec);
        const GradientField fs(sheared, make_filter(parse_filter(spec))), ft(straight, make_filter(parse_filter(spec)));
        const TriangleMesh ms = marching_cubes(sheared, 0.0, fs), mt = marching_cubes(straight, 0.0, ft);
        const double es = mean_error(ms, truth), et = mean_error(mt, truth);
        INFO("straight " << et << " deg, sheared " << es << " deg");
        // The ellipsoid is quadratic, so its gradient is linear: central and (slope-normalised) Goss
        // differences and trilinear interpolation reproduce it exactly, on a sheared grid too.
        CHECK(et < 1e-3);
        CHECK(es < 1e-3);
        const mc_test::MeshReport r = mc_test::check_mesh(ms, sheared);
        CHECK(r.orientation_conflicts == 0);
        CHECK(winding_disagreements(ms) == 0);
        double off = 0;
        for (const Vec3f& p : ms.positions) off = std::max(off, std::abs(e.value(to_double(p))));
        CHECK(off < 0.05);
        // The index-frame normals only rotated by D (no D^-T) are visibly wrong on a shear.
        MarchingCubesOptions index_frame;
        index_frame.frame = Frame::index;
        TriangleMesh naive = marching_cubes(sheared, 0.0, fs, index_frame);
        for (Vec3f& n : naive.normals) n = to_float(shear * to_double(n));
        naive.positions = ms.positions;
        CHECK(mean_error(naive, truth) > es + 2);
    }
}
