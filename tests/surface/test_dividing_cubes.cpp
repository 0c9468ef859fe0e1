// Dividing cubes on sample:sphere: geometry, normals, counts, determinism, limits.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "isokit/error.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/angular_error.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/dividing_cubes.hpp"

using namespace isokit;

namespace {

// Distance from p to the analytic iso-surface: Newton steps along the analytic gradient, exact for
// the radial sphere (its gradient lines are the radii).
double distance_to_surface(const Sample& s, const Vec3& p0) {
    Vec3 p = p0;
    for (int it = 0; it < 8; ++it) {
        const Vec3 g = s.truth.gradient(p);
        p = p - ((s.truth.value(p) - s.iso) / dot(g, g)) * g;
    }
    return length(p - p0);
}

struct Distances {
    double mean = 0, max = 0;
};
Distances distances(const Sample& s, const PointCloud& c) {
    Distances d;
    for (const Vec3f& p : c.positions) {
        const double e = distance_to_surface(s, to_double(p));
        d.mean += e;
        d.max = std::max(d.max, e);
    }
    d.mean /= static_cast<double>(c.size());
    return d;
}

AngularErrorStats normal_error(const Sample& s, const PointCloud& c) {
    std::vector<Vec3f> truth;
    for (const Vec3f& p : c.positions) truth.push_back(to_float(-1.0 * s.truth.gradient(to_double(p))));
    return summarize(angular_errors(c.normals, truth));
}

bool same(const PointCloud& a, const PointCloud& b) {
    return a.size() == b.size() && a.spacing == b.spacing &&
           std::memcmp(a.positions.data(), b.positions.data(), a.size() * sizeof(Vec3f)) == 0 &&
           std::memcmp(a.normals.data(), b.normals.data(), a.size() * sizeof(Vec3f)) == 0;
}

DividingCubesOptions with_spacing(double s) {
    DividingCubesOptions o;
    o.spacing = s;
    return o;
}

}  // namespace

TEST_CASE("dividing cubes: points lie within half a subcell diagonal of the sphere", "[surface][dividing]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere"));
    const GradientField field(s.volume, make_filter(FilterSpec{}));
    for (int n : {1, 2, 3, 4}) {
        DividingCubesStats st;
        const PointCloud c = dividing_cubes(s.volume, s.iso, field, with_spacing(1.0 / n), &st);
        REQUIRE(st.subdivisions == n);
        REQUIRE(c.size() > 1000);
        CHECK(c.spacing == Approx(1.0 / n));
        const double half_diagonal = 0.5 * std::sqrt(3.0) / n;
        // The subcell centre is within half a diagonal of the trilinear surface; that surface is
        // within the interpolation error (~0.005 voxel for this sphere) of the analytic one.
        const double interpolation_error = 0.01;
        const Distances d = distances(s, c);
        INFO("n = " << n << ": mean distance " << d.mean << ", max " << d.max << ", half diagonal " << half_diagonal);
        CHECK(d.max <= half_diagonal + interpolation_error);
        CHECK(d.mean < 0.5 * half_diagonal);

        DividingCubesOptions p = with_spacing(1.0 / n);
        p.project = true;
        DividingCubesStats sp;
        const PointCloud cp = dividing_cubes(s.volume, s.iso, field, p, &sp);
        REQUIRE(cp.size() == c.size());
        const Distances dp = distances(s, cp);
        std::printf(
            "dividing cubes, sphere 128^3, n = %d: %zu points, distance to the analytic surface mean %.4f max %.4f;"
            " projected mean %.4f max %.4f (moved mean %.4f)\n",
            n, c.size(), d.mean, d.max, dp.mean, dp.max, sp.mean_projection);
        // Projected points are on the trilinear surface: only the interpolation error remains.
        CHECK(dp.max <= interpolation_error);
        CHECK(dp.mean < 0.05 * d.mean);
        CHECK(sp.mean_projection > 0);
        CHECK(sp.max_projection <= half_diagonal + 1e-9);
    }
}

TEST_CASE("dividing cubes: about n^2 points per crossed cell", "[surface][dividing]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:40x40x40"));
    const GradientField field(s.volume, make_filter(FilterSpec{}));
    std::size_t crossed = 0;
    for (int n : {1, 2, 4, 8}) {
        DividingCubesStats st;
        const PointCloud c = dividing_cubes(s.volume, s.iso, field, with_spacing(1.0 / n), &st);
        if (n == 1) crossed = st.crossed_cells;
        CHECK(st.crossed_cells == crossed);
        CHECK(st.estimated_points == crossed * n * n);
        const double per_cell = static_cast<double>(c.size()) / (static_cast<double>(crossed) * n * n);
        INFO("n = " << n << ": " << c.size() << " points, " << per_cell << " per crossed cell / n^2");
        // A plane meets (|nx| + |ny| + |nz|) / h^2 cells per unit area for any cell size h.
        CHECK(per_cell == Approx(1.0).margin(n == 1 ? 0.0 : 0.08));
    }
}

TEST_CASE("dividing cubes: normals agree with the analytic gradient", "[surface][dividing]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:64x64x64"));
    struct Case {
        FilterSpec filter;
        double mean_bound;
    };
    FilterSpec goss;
    goss.kind = FilterKind::goss;
    for (const Case& k : {Case{FilterSpec{}, 0.02}, Case{goss, 0.04}}) {
        const GradientField field(s.volume, make_filter(k.filter));
        const PointCloud c = dividing_cubes(s.volume, s.iso, field, with_spacing(0.5));
        const AngularErrorStats e = normal_error(s, c);
        std::printf("dividing cubes, sphere 64^3, %s: normal error mean %.4f deg, p95 %.4f, max %.4f (%zu points)\n",
                    field.filter().name.c_str(), e.mean, e.p95, e.max, c.size());
        CHECK(e.mean < k.mean_bound);
        CHECK(e.max < 5 * k.mean_bound);
        for (const Vec3f& nrm : c.normals) REQUIRE(length(to_double(nrm)) == Approx(1.0).epsilon(1e-5));
    }
}

TEST_CASE("dividing cubes: no point in a cell the surface does not cross", "[surface][dividing]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:32x32x32"));
    const GradientField field(s.volume, make_filter(FilterSpec{}));
    for (bool project : {false, true}) {
        DividingCubesOptions o = with_spacing(0.25);
        o.project = project;
        const PointCloud c = dividing_cubes(s.volume, s.iso, field, o);
        REQUIRE(c.size() > 0);
        for (const Vec3f& p : c.positions) {
            const std::size_t i = static_cast<std::size_t>(std::floor(p[0])),
                              j = static_cast<std::size_t>(std::floor(p[1])),
                              k = static_cast<std::size_t>(std::floor(p[2]));
            bool above = false, below = false;
            for (int d = 0; d < 8; ++d) {
                const double v = s.volume.value(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1));
                (v >= s.iso ? above : below) = true;
            }
            REQUIRE((above && below));
        }
    }
}

TEST_CASE("dividing cubes: identical output for any thread count", "[surface][dividing]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:48x40x56"));
    const GradientField field(s.volume, make_filter(parse_filter("goss:4")));
    DividingCubesOptions o = with_spacing(0.3);
    o.project = true;
    o.threads = 1;
    const PointCloud one = dividing_cubes(s.volume, s.iso, field, o);
    o.threads = 2;
    const PointCloud two = dividing_cubes(s.volume, s.iso, field, o);
    o.threads = 0;
    const PointCloud all = dividing_cubes(s.volume, s.iso, field, o);
    REQUIRE(one.size() > 0);
    CHECK(same(one, two));
    CHECK(same(one, all));
}

TEST_CASE("dividing cubes: empty results are valid", "[surface][dividing]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:16x16x16"));
    const GradientField field(s.volume, make_filter(FilterSpec{}));
    for (double iso : {2.0, -1.0}) {
        DividingCubesStats st;
        const PointCloud c = dividing_cubes(s.volume, iso, field, with_spacing(0.5), &st);
        CHECK(c.size() == 0);
        CHECK(c.normals.empty());
        CHECK(st.crossed_cells == 0);
        CHECK(c.spacing == 0.5);
    }
    const Sample flat = make_sample(parse_sample_spec("sample:sphere:16x16x1"));
    const GradientField flat_field(flat.volume, make_filter(FilterSpec{}));
    CHECK(dividing_cubes(flat.volume, flat.iso, flat_field).size() == 0);
}

TEST_CASE("dividing cubes: subdivisions from spacing and image size", "[surface][dividing]") {
    const Sample s = make_sample(parse_sample_spec("sample:marschner-lobb"));  // spacing 0.05
    DividingCubesOptions o;
    CHECK(dividing_cubes_subdivisions(s.volume, o) == 1);
    o.spacing = 0.05;
    CHECK(dividing_cubes_subdivisions(s.volume, o) == 1);
    o.spacing = 0.025;
    CHECK(dividing_cubes_subdivisions(s.volume, o) == 2);
    o.spacing = 0.024;
    CHECK(dividing_cubes_subdivisions(s.volume, o) == 3);
    o.spacing = 1.0;
    CHECK(dividing_cubes_subdivisions(s.volume, o) == 1);
    o.spacing = 0;
    o.image_size = 400;  // diagonal 2 sqrt 3 = 3.46 over 400 pixels: 0.00866 per pixel
    CHECK(dividing_cubes_subdivisions(s.volume, o) == 6);
    o.spacing = 0.1;
    CHECK_THROWS_WITH(dividing_cubes_subdivisions(s.volume, o), Catch::Contains("not both"));
    o.image_size = 0;
    o.spacing = -1;
    CHECK_THROWS_AS(dividing_cubes_subdivisions(s.volume, o), Error);
    o.spacing = std::nan("");
    CHECK_THROWS_AS(dividing_cubes_subdivisions(s.volume, o), Error);
    o.spacing = 1e-9;
    CHECK_THROWS_WITH(dividing_cubes_subdivisions(s.volume, o), Catch::Contains("coarser"));
}

TEST_CASE("dividing cubes: requests beyond the memory limit are refused", "[surface][dividing]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:32x32x32"));
    const GradientField field(s.volume, make_filter(FilterSpec{}));
    DividingCubesOptions o = with_spacing(1.0 / 64);
    o.max_bytes = 64 << 20;
    CHECK_THROWS_WITH(dividing_cubes(s.volume, s.iso, field, o), Catch::Contains("sample:sphere:32x32x32") &&
                                                                     Catch::Contains("MiB") &&
                                                                     Catch::Contains("coarser"));
    o.spacing = 0.5;
    CHECK(dividing_cubes(s.volume, s.iso, field, o).size() > 0);
    CHECK_THROWS_AS(dividing_cubes(s.volume, std::nan(""), field, o), Error);
    const Sample other = make_sample(parse_sample_spec("sample:sphere:16x16x16"));
    CHECK_THROWS_WITH(dividing_cubes(other.volume, other.iso, field, o), Catch::Contains("gradient field"));
}
