// The normal-map bake: what a glTF client decodes from the map matches the filter's normal at the
// iso-surface far better than the coarse mesh's own normals; same bytes for any thread count.
#include <catch2/catch.hpp>

#include "isokit/bake/atlas.hpp"
#include "isokit/bake/bake_pipeline.hpp"
#include "isokit/bake/decimate.hpp"
#include "isokit/bake/normal_map_bake.hpp"
#include "isokit/bake/tangents.hpp"
#include "isokit/error.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"

using namespace isokit;

namespace {

struct Baked {
    AtlasMesh atlas;
    std::vector<Vec4f> tangents;
    NormalMap map;
    BakeStats stats;
    NormalMapError error;
};

Baked bake_sample(const Sample& s, const GradientField& field, std::size_t faces, int size, int threads) {
    const TriangleMesh fine = marching_cubes(s.volume, s.iso, field);
    const TriangleMesh coarse = decimate(fine, faces);
    Baked b;
    AtlasOptions ao;
    ao.texture_size = size;
    b.atlas = build_atlas(coarse, ao);
    b.tangents = mikktspace_tangents(b.atlas);
    const BakeMesh bm{&b.atlas.mesh, &b.atlas.uvs, &b.tangents};
    BakeOptions o;
    o.size = size;
    o.threads = threads;
    o.search_distance = bake_search_distance(b.atlas.mesh, field, s.iso);
    b.map = bake_normal_map(bm, field, s.iso, o, &b.stats);
    NormalMapErrorOptions eo;
    eo.search_distance = o.search_distance;
    eo.threads = threads;
    const AnalyticField truth = s.truth;
    eo.truth = [truth](const Vec3& p) {
        const Vec3 g = truth.gradient(p);
        return (-1.0 / length(g)) * g;
    };
    b.error = normal_map_error(bm, b.map, field, s.iso, eo);
    return b;
}

}  // namespace

TEST_CASE("a baked torus map restores the filter's normals on a 1 % mesh", "[bake]") {
    const Sample s = make_sample(parse_sample_spec("sample:torus:128x128x64"));
    const GradientField field(s.volume, make_filter(parse_filter("goss:4")));
    const Baked b = bake_sample(s, field, 1500, 1024, 0);
    INFO("map " << b.error.error.mean << " / " << b.error.error.p95 << ", without " << b.error.error_without_map.mean
                << " / " << b.error.error_without_map.p95 << ", truth " << b.error.truth_error->mean << " / "
                << b.error.truth_error_without_map->mean << ", misses " << b.stats.misses << " of " << b.stats.samples);
    CHECK(b.error.samples > 10000);
    CHECK(b.error.error.mean < 1.5);
    CHECK(b.error.error.p95 < 3.0);
    CHECK(b.error.error_without_map.mean > 4 * b.error.error.mean);
    CHECK(b.error.truth_error->mean < 0.5 * b.error.truth_error_without_map->mean);
    CHECK(b.stats.misses < b.stats.samples / 1000);
    // Blue above 0.5 everywhere: every texel decodes to the front side.
    std::size_t back = 0;
    for (std::size_t t = 2; t < b.map.rgb.size(); t += 3) back += b.map.rgb[t] <= 127;
    CHECK(back == 0);
    CHECK(encode_png(b.map).size() > 1000);
}

TEST_CASE("the bake gives the same bytes for 1 and 2 threads", "[bake]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:48x48x48"));
    const GradientField field(s.volume, make_filter(parse_filter("central")));
    const Baked one = bake_sample(s, field, 400, 256, 1);
    const Baked two = bake_sample(s, field, 400, 256, 2);
    CHECK(one.map.rgb == two.map.rgb);
    CHECK(one.error.error.mean == two.error.error.mean);
    CHECK(one.error.error.mean < 1.5);
}

TEST_CASE("bake: bad options are refused", "[bake]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:16x16x16"));
    const GradientField field(s.volume, make_filter(parse_filter("central")));
    const TriangleMesh m = marching_cubes(s.volume, s.iso, field);
    AtlasMesh a = build_atlas(m, AtlasOptions{64, 1, 2});
    const auto tangents = mikktspace_tangents(a);
    const BakeMesh bm{&a.mesh, &a.uvs, &tangents};
    BakeOptions o;
    o.size = 64;
    o.search_distance = 1;
    CHECK_NOTHROW(bake_normal_map(bm, field, s.iso, o));
    o.size = 100;
    CHECK_THROWS_AS(bake_normal_map(bm, field, s.iso, o), Error);
    o.size = 64;
    o.supersample = 0;
    CHECK_THROWS_WITH(bake_normal_map(bm, field, s.iso, o), Catch::Contains("supersample 0 is outside 1..8"));
    o.supersample = 2;
    o.search_distance = 0;
    CHECK_THROWS_AS(bake_normal_map(bm, field, s.iso, o), Error);
}

TEST_CASE("bake_surface: figures on a sample, and an empty surface", "[bake]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:64x64x64"));
    const GradientField field(s.volume, make_filter(parse_filter("goss:4")));
    BakePipelineOptions o;
    o.faces = parse_face_target("1%");
    o.texture_size = 512;
    const AnalyticField truth = s.truth;
    o.truth = [truth](const Vec3& p) {
        const Vec3 g = truth.gradient(p);
        return (-1.0 / length(g)) * g;
    };
    const BakeResult r = bake_surface(s.volume, s.iso, field, o);
    INFO("error " << r.error.error.mean << " without " << r.error.error_without_map.mean << " truth "
                  << r.error.truth_error->mean << " fine " << r.fine_truth_error->mean);
    CHECK(r.atlas.mesh.triangle_count() <= r.fine_triangles / 50);
    CHECK(r.tangents.size() == r.atlas.mesh.vertex_count());
    CHECK(r.png.size() > 100);
    CHECK(r.error.error.mean < 1.0);
    // A Gaussian blob's normals interpolate well even on 1 % of the faces: the map adds only its
    // 8-bit quantisation (about 0.3 degrees), and stays within 1 degree of the fine mesh.
    CHECK(std::abs(r.error.truth_error->mean - r.fine_truth_error->mean) < 1.0);

    const BakeResult empty = bake_surface(s.volume, 2.0, field, o);  // above the maximum
    CHECK(empty.fine_triangles == 0);
    CHECK(empty.atlas.mesh.triangle_count() == 0);
    CHECK(empty.error.samples == 0);
    CHECK(empty.png.size() > 0);
    o.texture_size = 1000;
    CHECK_THROWS_WITH(bake_surface(s.volume, s.iso, field, o), Catch::StartsWith("texture_size: "));
    o.texture_size = 0;
    o.supersample = 9;
    CHECK_THROWS_WITH(bake_surface(s.volume, s.iso, field, o), Catch::StartsWith("supersample: 9 is outside"));
}
