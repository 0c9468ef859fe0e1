// A volume over external memory extracts exactly as one owning the same voxels; the cell of each
// triangle, the cell mask and the per-vertex value spread (the Python module's mask and values).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "isokit/error.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "isokit/surface/triangle_cells.hpp"

using namespace isokit;

namespace {

TriangleMesh extract(const Volume& v, double iso) {
    const GradientField field(v, make_filter(parse_filter("goss:4")));
    return marching_cubes(v, iso, field);
}

Sample small_sphere() {
    SampleSpec spec;
    spec.kind = SampleKind::sphere;
    spec.dims = {20, 22, 24};
    return make_sample(spec);
}

}  // namespace

TEST_CASE("external voxels: the same mesh, byte for byte, and never written", "[external_volume]") {
    const Sample s = small_sphere();
    const auto& voxels = std::get<std::vector<float>>(s.volume.voxels);
    auto owner = std::make_shared<std::vector<float>>(voxels);
    Volume ext = external_volume(owner->data(), s.volume.dims, owner, "array");
    ext.spacing = s.volume.spacing;
    ext.origin = s.volume.origin;
    CHECK(ext.type() == VoxelType::f32);
    CHECK(std::as_const(ext).data() == static_cast<const void*>(owner->data()));
    CHECK(visit(ext, [](auto view) { return static_cast<const void*>(view.data); }) == owner->data());
    const TriangleMesh a = extract(s.volume, s.iso), b = extract(ext, s.iso);
    REQUIRE(a.vertex_count() == b.vertex_count());
    CHECK(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3f)) == 0);
    CHECK(std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(Vec3f)) == 0);
    CHECK(a.indices == b.indices);
    CHECK_THROWS_AS(ext.data(), Error);  // the mutable accessor: external memory is read-only
    // the volume keeps its owner alive
    const float* p = owner->data();
    owner.reset();
    CHECK(static_cast<const Volume&>(ext).data() == p);
    CHECK(extract(ext, s.iso).indices == a.indices);
    CHECK_THROWS_AS(external_volume(static_cast<const float*>(nullptr), Dims{2, 2, 2}, nullptr), Error);
    CHECK_THROWS_AS(external_volume(p, Dims{0, 2, 2}, nullptr), Error);
}

TEST_CASE("triangle cells, the cell mask and the value spread", "[triangle_cells]") {
    const Sample s = small_sphere();
    const Volume& v = s.volume;
    const TriangleMesh m = extract(v, s.iso);
    REQUIRE(m.triangle_count() > 100);
    // every vertex of a triangle lies in the closed box of its cell
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const Dims c = triangle_cell(v, m, t);
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) {
                const double index = (m.positions[m.indices[3 * t + k]][a] - v.origin[a]) / v.spacing[a];
                CHECK(index >= static_cast<double>(c[a]) - 1e-4);
                CHECK(index <= static_cast<double>(c[a]) + 1 + 1e-4);
            }
    }
    Volume all = make_volume(v.dims, VoxelType::u8);
    std::memset(all.data(), 1, all.byte_size());
    const TriangleMesh kept = keep_masked_cells(m, v, all);
    CHECK(kept.indices == m.indices);
    CHECK(kept.positions == m.positions);
    const Volume none = make_volume(v.dims, VoxelType::u8);
    CHECK(keep_masked_cells(m, v, none).vertex_count() == 0);
    // half the mask (upper corners with k <= nz / 2): about half the surface, every kept cell below
    Volume half = make_volume(v.dims, VoxelType::u8);
    auto* bytes = static_cast<std::uint8_t*>(half.data());
    for (std::size_t k = 0; k <= v.dims[2] / 2; ++k)
        std::memset(bytes + k * v.dims[0] * v.dims[1], 1, v.dims[0] * v.dims[1]);
    const TriangleMesh lower = keep_masked_cells(m, v, half);
    CHECK(lower.triangle_count() > m.triangle_count() / 3);
    CHECK(lower.triangle_count() < 2 * m.triangle_count() / 3);
    for (std::size_t t = 0; t < lower.triangle_count(); ++t) CHECK(triangle_cell(v, lower, t)[2] + 1 <= v.dims[2] / 2);
    CHECK_THROWS_AS(keep_masked_cells(m, v, make_volume({2, 2, 2}, VoxelType::u8)), Error);
    // spread: at least the jump across the vertex's own edge, at most the volume's range
    const std::vector<float> spread = cell_value_spread(m, v);
    const auto range = value_range(v);
    REQUIRE(spread.size() == m.vertex_count());
    for (float x : spread) {
        CHECK(x > 0);
        CHECK(x <= range[1] - range[0] + 1e-5);
    }
}

namespace {

// The value spread by its definition: each triangle's cell (triangle_cell), the range of its 8
// voxel values, the largest over a vertex's triangles.
std::vector<float> spread_by_definition(const TriangleMesh& m, const Volume& v) {
    std::vector<float> out(m.vertex_count(), 0.0f);
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const Dims c = triangle_cell(v, m, t);
        double lo = v.value(c[0], c[1], c[2]), hi = lo;
        for (int corner = 1; corner < 8; ++corner) {
            const double x = v.value(c[0] + (corner & 1), c[1] + ((corner >> 1) & 1), c[2] + ((corner >> 2) & 1));
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
        for (int q = 0; q < 3; ++q) out[m.indices[3 * t + q]] = std::max(out[m.indices[3 * t + q]], float(hi - lo));
    }
    return out;
}

}  // namespace

TEST_CASE("value spread: exactly its definition, in any frame and for stored values with a map", "[triangle_cells]") {
    SampleSpec spec;
    spec.kind = SampleKind::sphere;
    spec.dims = {61, 64, 67};  // many pipeline chunks of triangles
    Sample s = make_sample(spec);
    s.volume.spacing = {0.7, 1.3, 2.1};
    s.volume.origin = {-3.25, 5.0, 0.125};
    const TriangleMesh m = extract(s.volume, s.iso);
    REQUIRE(m.triangle_count() > 15000);
    const std::vector<float> by_definition = spread_by_definition(m, s.volume);
    for (int threads : {0, 1, 3}) CHECK(cell_value_spread(m, s.volume, threads) == by_definition);
    CHECK_THROWS_AS(cell_value_spread(m, s.volume, -1), Error);
    // u16 voxels with a decreasing map (value = -0.5 * stored + 7): extremes swap
    Volume u = make_volume(s.volume.dims, VoxelType::u16);
    u.spacing = s.volume.spacing;
    u.origin = s.volume.origin;
    u.scale = -0.5;
    u.offset = 7;
    const auto& f = std::get<std::vector<float>>(s.volume.voxels);
    auto* stored = static_cast<std::uint16_t*>(u.data());
    for (std::size_t q = 0; q < f.size(); ++q) stored[q] = std::uint16_t(std::lround(2000 + 300 * f[q]));
    const TriangleMesh mu = extract(u, -0.5 * (2000 + 300 * s.iso) + 7);
    REQUIRE(mu.triangle_count() > 15000);
    const std::vector<float> spread = cell_value_spread(mu, u);
    CHECK(spread == spread_by_definition(mu, u));
    CHECK(*std::min_element(spread.begin(), spread.end()) > 0);
}
