#include "isokit/bake/bake_pipeline.hpp"

#include <cmath>

#include "isokit/bake/tangents.hpp"
#include "isokit/error.hpp"
#include "isokit/metrics/angular_error.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "isokit/world_frame.hpp"

namespace isokit {

namespace {

// The angle between a mesh's interpolated vertex normals (what a client shades) and truth, at
// `count` points spread uniformly over its area: point k lies at area fraction (k + 1/2) / count
// along the triangles, at barycentric coordinates from the R2 sequence. Area-uniform, like the
// texel samples of normal_map_error, so that the two figures compare.
AngularErrorStats shaded_truth_error(const TriangleMesh& m, const std::function<Vec3(const Vec3&)>& truth,
                                     std::size_t count) {
    std::vector<double> cumulative(m.triangle_count());
    double total = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const std::uint32_t* v = &m.indices[3 * t];
        const Vec3 a = to_double(m.positions[v[0]]);
        total += 0.5 * length(cross(to_double(m.positions[v[1]]) - a, to_double(m.positions[v[2]]) - a));
        cumulative[t] = total;
    }
    std::vector<double> angles;
    angles.reserve(count);
    std::size_t t = 0;
    for (std::size_t k = 0; k < count; ++k) {
        const double at = (double(k) + 0.5) / double(count) * total;
        while (t + 1 < cumulative.size() && cumulative[t] < at) ++t;
        double r1 = std::fmod(0.5 + 0.7548776662466927 * double(k), 1.0);
        double r2 = std::fmod(0.5 + 0.5698402909980532 * double(k), 1.0);
        if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
        const double b[3] = {1 - r1 - r2, r1, r2};
        Vec3 p{0, 0, 0}, n{0, 0, 0};
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = m.indices[3 * t + c];
            p = p + b[c] * to_double(m.positions[v]);
            n = n + b[c] * to_double(m.normals[v]);
        }
        angles.push_back(angle_degrees(n, truth(p)));
    }
    return summarize(std::move(angles));
}

// Working memory of the bake per texel: the float map, its mask, the pull-push pyramid, the bytes
// and the PNG.
constexpr double kBakeBytesPerTexel = 80;
}  // namespace

BakeResult bake_surface(const Volume& volume, double iso, const GradientField& field, const BakePipelineOptions& o) {
    if (o.texture_size) check_texture_size(o.texture_size, kBakeBytesPerTexel);
    if (o.supersample < 1 || o.supersample > 8)
        throw Error("supersample: " + std::to_string(o.supersample) + " is outside 1..8");
    BakeResult r;
    Timer t;
    MarchingCubesOptions mc;
    mc.threads = o.threads;
    // The bake samples the field on the index grid, so the surface is baked in the index frame and
    // moved into the world at the end.
    mc.frame = Frame::index;
    mc.region = o.region;
    TriangleMesh fine = marching_cubes(volume, iso, field, mc);
    // Specks go before the decimation: each closed speck keeps at least a tetrahedron there, and
    // thousands of them would hold the face count and the atlas's charts.
    r.components_filtered = o.components.active();
    if (r.components_filtered) fine = filter_components(fine, o.components, &r.components_before, &r.components_after);
    r.fine_triangles = fine.triangle_count();
    r.seconds.extract = t.seconds();

    t.reset();
    TriangleMesh coarse;
    DecimateOptions dec = o.decimate;
    dec.threads = o.threads;
    if (r.fine_triangles) coarse = decimate(fine, resolve_face_target(o.faces, r.fine_triangles), dec, &r.decimation);
    r.seconds.decimate = t.seconds();
    if (o.truth && r.fine_triangles) {
        r.fine_truth_error = shaded_truth_error(fine, o.truth, o.error_samples);
    }

    t.reset();
    AtlasOptions ao;
    ao.texture_size = o.texture_size;
    ao.voxel_spacing = std::min({volume.spacing[0], volume.spacing[1], volume.spacing[2]});
    r.atlas = build_atlas(coarse, ao);
    if (!o.texture_size) check_texture_size(r.atlas.texture_size, kBakeBytesPerTexel);
    r.seconds.atlas = t.seconds();

    t.reset();
    r.tangents = mikktspace_tangents(r.atlas);
    r.seconds.tangents = t.seconds();

    t.reset();
    const BakeMesh mesh{&r.atlas.mesh, &r.atlas.uvs, &r.tangents};
    r.search_distance = bake_search_distance(r.atlas.mesh, field, iso);
    BakeOptions bo;
    bo.size = r.atlas.texture_size;
    bo.supersample = o.supersample;
    bo.threads = o.threads;
    bo.search_distance = r.search_distance;
    r.map = bake_normal_map(mesh, field, iso, bo, &r.bake);
    r.png = encode_png(r.map);
    r.seconds.bake = t.seconds();

    t.reset();
    NormalMapErrorOptions eo;
    eo.search_distance = r.search_distance;
    eo.max_samples = o.error_samples;
    eo.threads = o.threads;
    eo.truth = o.truth;
    r.error = normal_map_error(mesh, r.map, field, iso, eo);
    r.seconds.measure = t.seconds();

    // Into the world frame. A tangent-space map is unchanged by a rotation, flip or permutation of the
    // axes as long as the tangents are those of the moved mesh, which is what every client computes
    // (MikkTSpace on the final data), so they are computed again there. A sheared grid bends the
    // tangent frame as well: the map is then an approximation (README).
    if (!frames_coincide(volume)) {
        to_world(volume, r.atlas.mesh);
        r.tangents = mikktspace_tangents(r.atlas);
    }
    return r;
}

}  // namespace isokit
