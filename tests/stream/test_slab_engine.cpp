// The slab contract (marching_cubes_slab.hpp) against the in-core extraction: the slabs of any
// split, their indices shifted by the exclusive scan of their counts, concatenate to
// marching_cubes' positions, normals and indices bit for bit. Filters of several reaches
// (central, 65-tap Goss, Zucker-Hummel's stencil, cross smoothing), noisy data (interior vertices,
// tunnels) and a binary volume (vanishing gradients: fallback normals at the seams).
#include <catch2/catch.hpp>

#include <cstring>

#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "isokit/surface/dividing_cubes_slab.hpp"
#include "isokit/surface/marching_cubes_slab.hpp"

using namespace isokit;

namespace {

// Planes [r.begin, r.end) of v as a volume with v's geometry (what a plane source gives).
Volume planes_of(const Volume& v, ZRange r) {
    Volume out = v;
    out.dims[2] = r.size();
    visit(v, [&](auto view) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(view.data)>>;
        std::vector<T> data(view.data + view.sz * r.begin, view.data + view.sz * r.end);
        out.voxels = std::move(data);
    });
    return out;
}

TriangleMesh by_slabs(const Volume& v, double iso, const GradientFilter& filter, const std::vector<ZRange>& slabs,
                      int threads) {
    TriangleMesh all;
    std::uint64_t base = 0;
    const std::size_t nz = v.dims[2];
    for (const ZRange& cells : slabs) {
        const ZRange need = slab_planes(cells, nz, filter.radius());
        const Volume planes = planes_of(v, need);
        const SlabCounts counts = marching_cubes_slab_count(planes, need.begin, nz, iso, cells, threads);
        const GradientField field(planes, filter, need.begin, nz);
        MarchingCubesOptions o;
        o.threads = threads;
        const TriangleMesh m = marching_cubes_slab(field, iso, cells, o);
        CHECK(m.vertex_count() == counts.vertices);
        CHECK(m.triangle_count() == counts.triangles);
        all.positions.insert(all.positions.end(), m.positions.begin(), m.positions.end());
        all.normals.insert(all.normals.end(), m.normals.begin(), m.normals.end());
        for (std::uint32_t i : m.indices) all.indices.push_back(std::uint32_t(i + base));
        base += m.vertex_count();
    }
    return all;
}

std::vector<ZRange> split(std::size_t nz, std::size_t per) {
    std::vector<ZRange> out;
    for (std::size_t b = 0; b + 1 < nz; b += per) out.push_back({b, std::min(nz - 1, b + per)});
    return out;
}

template <class V>
bool same_bytes(const V& a, const V& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

void check_all_splits(const Volume& v, double iso, const std::string& filter_name) {
    const GradientFilter filter = make_filter(parse_filter(filter_name));
    const GradientField whole(v, filter);
    const TriangleMesh ref = marching_cubes(v, iso, whole);
    REQUIRE(ref.triangle_count() > 100);
    for (std::size_t per : {std::size_t(1), std::size_t(2), std::size_t(5), std::size_t(17), v.dims[2]}) {
        for (int threads : {1, 2}) {
            INFO(filter_name << ", slabs of " << per << " cell rows, " << threads << " threads");
            const TriangleMesh m = by_slabs(v, iso, filter, split(v.dims[2], per), threads);
            CHECK(same_bytes(m.positions, ref.positions));
            CHECK(same_bytes(m.normals, ref.normals));
            CHECK(same_bytes(m.indices, ref.indices));
        }
    }
}

}  // namespace

TEST_CASE("slabs: a noisy torus gives the in-core bytes for every split and filter", "[stream]") {
    SampleSpec spec;
    spec.kind = SampleKind::torus;
    spec.dims = {53, 57, 31};
    spec.noise = 0.05;
    const Sample s = make_sample(spec);
    for (const char* f : {"central", "goss:4:65", "zucker-hummel", "sobel+s1.5"}) check_all_splits(s.volume, s.iso, f);
}

TEST_CASE("slabs: a binary volume (vanishing gradients) keeps its fallback normals across seams", "[stream]") {
    Volume v = make_volume({23, 19, 31}, VoxelType::u8);
    auto& d = std::get<std::vector<std::uint8_t>>(v.voxels);
    std::uint32_t x = 12345;
    for (auto& b : d) {
        x = x * 1664525u + 1013904223u;
        b = (x >> 24) < 110 ? 255 : 0;
    }
    v.directions = Mat3{{{0, 1, 0}, {1, 0, 0}, {0, 0, 1}}};  // a flip: winding reversed in world frame
    MarchingCubesStats st;
    const GradientField field(v, make_filter(parse_filter("central")));
    (void)marching_cubes(v, 128, field, {}, &st);
    REQUIRE(st.fallback_normals > 0);
    REQUIRE(st.interior_vertices > 0);
    check_all_splits(v, 128, "central");
}

TEST_CASE("slabs: the planes a slab reads follow the filter's reach", "[stream]") {
    CHECK(slab_planes({10, 20}, 100, 1) == ZRange{9, 22});
    CHECK(slab_planes({10, 20}, 100, 32) == ZRange{0, 53});
    CHECK(slab_planes({60, 99}, 100, 3) == ZRange{57, 100});
    const Volume v = make_volume({4, 4, 10}, VoxelType::u8);
    CHECK_THROWS_WITH(marching_cubes_slab_count(planes_of(v, {3, 6}), 3, 10, 1, {2, 5}),
                      Catch::Contains("needs planes 1..6"));
    CHECK_THROWS_WITH(marching_cubes_slab_count(v, 0, 10, 1, {5, 10}), Catch::Contains("does not fit"));
}

TEST_CASE("point slabs: any split of the cell layers gives dividing_cubes' points bit for bit", "[stream]") {
    SampleSpec spec;
    spec.kind = SampleKind::torus;
    spec.dims = {53, 57, 31};
    spec.noise = 0.05;
    const Sample s = make_sample(spec);
    const Volume& v = s.volume;
    const double iso = s.iso;
    for (const char* name : {"central", "goss:4:9"}) {
        const GradientFilter filter = make_filter(parse_filter(name));
        DividingCubesOptions o;
        o.spacing = 0.4 * v.spacing[0];
        o.project = true;
        const int n = dividing_cubes_subdivisions(v, o);
        REQUIRE(n >= 2);
        const PointCloud ref = dividing_cubes(v, iso, GradientField(v, filter), o);
        REQUIRE(ref.size() > 1000);
        for (std::size_t per : {std::size_t(1), std::size_t(3), std::size_t(8), std::size_t(11), v.dims[2]}) {
            for (int threads : {1, 2}) {
                INFO(name << ", slabs of " << per << " cell layers, " << threads << " threads");
                o.threads = threads;
                PointCloud all;
                std::uint64_t counted = 0;
                for (const ZRange& cells : split(v.dims[2], per)) {
                    const ZRange need = slab_planes(cells, v.dims[2], filter.radius());
                    const Volume planes = planes_of(v, need);
                    counted += dividing_cubes_slab_count(planes, need.begin, v.dims[2], iso, cells, n, threads).points;
                    const GradientField field(planes, filter, need.begin, v.dims[2]);
                    const PointCloud part = dividing_cubes_slab(field, iso, cells, n, o);
                    all.positions.insert(all.positions.end(), part.positions.begin(), part.positions.end());
                    all.normals.insert(all.normals.end(), part.normals.begin(), part.normals.end());
                    CHECK(part.spacing == ref.spacing);
                }
                CHECK(counted == ref.size());
                CHECK(same_bytes(all.positions, ref.positions));
                CHECK(same_bytes(all.normals, ref.normals));
            }
        }
    }
}
