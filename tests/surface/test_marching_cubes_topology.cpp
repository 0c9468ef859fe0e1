// Marching cubes topology: every cell configuration, random volumes full of ambiguous cells, ties
// with the iso value, tunnels, surfaces cut by the volume border.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <random>

#include "../../libextract/src/surface/case_table.hpp"
#include "../../libextract/src/surface/cube_topology.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "mesh_checks_mc.hpp"

using namespace isokit;
using mc_test::check_mesh;
using mc_test::volume_from;

namespace {

TriangleMesh extract(const Volume& v, double iso, MarchingCubesStats* st = nullptr, const char* filter = "central") {
    const GradientField field(v, make_filter(parse_filter(filter)));
    return marching_cubes(v, iso, field, {}, st);
}

// Number of grid edges whose ends are on different sides (value >= iso is inside).
std::size_t crossed_edges(const Volume& v, double iso) {
    std::size_t n = 0;
    const auto& d = v.dims;
    for (std::size_t k = 0; k < d[2]; ++k)
        for (std::size_t j = 0; j < d[1]; ++j)
            for (std::size_t i = 0; i < d[0]; ++i) {
                const bool a = v.value(i, j, k) >= iso;
                if (i + 1 < d[0] && a != (v.value(i + 1, j, k) >= iso)) ++n;
                if (j + 1 < d[1] && a != (v.value(i, j + 1, k) >= iso)) ++n;
                if (k + 1 < d[2] && a != (v.value(i, j, k + 1) >= iso)) ++n;
            }
    return n;
}

}  // namespace

// Within one cell: contour segments (vertex pairs on one face) in exactly one triangle, every other
// edge in exactly two, each direction once.
bool cell_manifold(const surface_detail::CellTriangles& ct) {
    std::map<std::pair<int, int>, int> undirected, directed;
    for (int i = 0; i < ct.count; ++i)
        for (int k = 0; k < 3; ++k) {
            const int a = ct.tri[i][k], b = ct.tri[i][(k + 1) % 3];
            ++undirected[{std::min(a, b), std::max(a, b)}];
            if (++directed[{a, b}] > 1) return false;
        }
    for (const auto& [e, n] : undirected) {
        const bool segment = e.first < 12 && e.second < 12 && surface_detail::edges_share_face(e.first, e.second);
        if (n != (segment ? 1 : 2)) return false;
    }
    return true;
}

TEST_CASE("the case table built into the program is the one the derivation gives", "[marching_cubes]") {
    // case_table() is constant data written at build time by case_table_generator; derive it again.
    const surface_detail::DerivedCaseTable d = surface_detail::build_case_table();
    const auto& t = surface_detail::case_table();
    CHECK(t.ambiguous_face_count == d.table.ambiguous_face_count);
    CHECK(t.ambiguous_faces == d.table.ambiguous_faces);
    CHECK(t.first_entry == d.table.first_entry);
    REQUIRE(t.entries.size() == d.entries.size());
    REQUIRE(t.tubes.size() == d.tubes.size());
    CHECK(std::equal(t.entries.begin(), t.entries.end(), d.entries.begin()));
    CHECK(std::equal(t.tubes.begin(), t.tubes.end(), d.tubes.begin()));
    CHECK(t.forced_face_diagonals == d.table.forced_face_diagonals);
    CHECK(t.centre_cycles == d.table.centre_cycles);
    CHECK(t.dropped_tubes == d.table.dropped_tubes);
    CHECK(d.table.centre_cycles > 0);  // the derivation did run: MC33's 13th-vertex cases exist
}

TEST_CASE("derived case table needs no triangle diagonal inside a cube face", "[marching_cubes]") {
    const auto& t = surface_detail::case_table();
    CHECK(t.forced_face_diagonals == 0);
    CHECK(t.dropped_tubes == 0);
    std::size_t bad = 0;
    for (const auto& e : t.entries) bad += !cell_manifold(e.disks);
    for (const auto& tube : t.tubes) bad += !cell_manifold(tube);
    CHECK(bad == 0);
    CHECK(t.entries.size() > 256);  // ambiguous faces add entries
    // Case 0 and 255 have nothing; a single corner gives one triangle.
    CHECK(t.entries[t.first_entry[0]].disks.count == 0);
    CHECK(t.entries[t.first_entry[255]].disks.count == 0);
    CHECK(t.entries[t.first_entry[1]].disks.count == 1);
    CHECK(t.entries[t.first_entry[1 | 2]].disks.count == 2);
}

TEST_CASE("every configuration of a 2x2x2 volume is a manifold open only on the border", "[marching_cubes]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> mag(0.05, 1.0);
    std::size_t tunnels = 0, interior = 0;
    for (int cs = 0; cs < 256; ++cs) {
        for (int trial = 0; trial < 24; ++trial) {
            double val[8];
            for (int c = 0; c < 8; ++c) val[c] = ((cs >> c) & 1) ? mag(rng) : -mag(rng);
            const Volume v =
                volume_from<float>({2, 2, 2}, [&](auto i, auto j, auto k) { return val[i + 2 * j + 4 * k]; });
            MarchingCubesStats st;
            const TriangleMesh m = extract(v, 0.0, &st);
            const auto r = check_mesh(m, v);
            INFO(r);
            INFO("case " << cs << " trial " << trial);
            REQUIRE(r.bordered_manifold());
            REQUIRE(m.vertex_count() == crossed_edges(v, 0.0) + st.interior_vertices);
            // Each contour cycle is one boundary loop: a disk (chi 1) or a tube (chi 0).
            REQUIRE(r.euler() == long(r.components) - long(2 * st.tunnels) + long(st.tunnels));
            tunnels += st.tunnels;
            interior += st.interior_vertices;
        }
    }
    CHECK(tunnels > 0);
    CHECK(interior > 0);
}

TEST_CASE("the interior test opens a tunnel between opposite corners only when the interpolant has one",
          "[marching_cubes]") {
    // Corners 0 and 7 inside, the rest outside (MC case 4). Strongly inside corners join through
    // the centre (trilinear value there > 0): a tube of 6 triangles; weak ones stay two triangles.
    for (const double in : {0.2, 5.0}) {
        const Volume v = volume_from<float>({2, 2, 2}, [&](auto i, auto j, auto k) {
            const int c = int(i + 2 * j + 4 * k);
            return (c == 0 || c == 7) ? in : -1.0;
        });
        MarchingCubesStats st;
        const TriangleMesh m = extract(v, 0.0, &st);
        const auto r = check_mesh(m, v);
        INFO(r);
        CHECK(r.bordered_manifold());
        CHECK(m.vertex_count() == 6);
        // Centre value of the trilinear interpolant: mean of the corners.
        const double centre = (2 * in - 6.0) / 8;
        if (centre > 0) {
            CHECK(st.tunnels == 1);
            CHECK(m.triangle_count() == 6);
            CHECK(r.components == 1);
            CHECK(r.euler() == 0);
        } else {
            CHECK(st.tunnels == 0);
            CHECK(m.triangle_count() == 2);
            CHECK(r.components == 2);
        }
    }
}

TEST_CASE("random small volumes are crack-free; padded ones give closed oriented manifolds", "[marching_cubes]") {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::size_t tunnels = 0, checked = 0, unresolved = 0;
    for (const std::size_t n : {3u, 4u, 5u}) {
        for (int trial = 0; trial < (n == 5 ? 60 : 200); ++trial) {
            std::vector<double> vals(n * n * n);
            for (auto& x : vals) x = u(rng);
            for (const bool padded : {false, true}) {
                // Padded: a layer of outside voxels all around, so every surface closes.
                const std::size_t m = padded ? n + 2 : n;
                const Volume v = volume_from<float>({m, m, m}, [&](std::size_t i, std::size_t j, std::size_t k) {
                    if (!padded) return vals[i + n * (j + n * k)];
                    if (i == 0 || j == 0 || k == 0 || i == m - 1 || j == m - 1 || k == m - 1) return -1.0;
                    return vals[(i - 1) + n * ((j - 1) + n * (k - 1))];
                });
                MarchingCubesStats st;
                const TriangleMesh mesh = extract(v, 0.0, &st);
                const auto r = check_mesh(mesh, v);
                INFO(r);
                INFO("n " << n << " trial " << trial << " padded " << padded);
                REQUIRE(r.bordered_manifold());
                REQUIRE(mesh.vertex_count() == crossed_edges(v, 0.0) + st.interior_vertices);
                if (padded) {
                    REQUIRE(r.closed_manifold());
                    // A closed orientable surface: chi = 2 (components - genus), even and <= 2 c.
                    REQUIRE(r.euler() % 2 == 0);
                    REQUIRE(r.euler() <= long(2 * r.components));
                }
                tunnels += st.tunnels;
                unresolved += st.unresolved_tunnels;
                ++checked;
            }
        }
    }
    CHECK(checked > 900);
    CHECK(tunnels > 0);
    WARN("random volumes: " << tunnels << " tubes, " << unresolved << " tunnels left as disks");
}

TEST_CASE("iso values equal to voxel values give no duplicate vertices or zero-area triangles", "[marching_cubes]") {
    std::mt19937 rng(99);
    std::uniform_int_distribution<int> u(0, 3);
    for (int trial = 0; trial < 150; ++trial) {
        std::vector<int> vals(6 * 6 * 6);
        for (auto& x : vals) x = u(rng);
        const Volume v =
            volume_from<std::uint8_t>({6, 6, 6}, [&](auto i, auto j, auto k) { return vals[i + 6 * (j + 6 * k)]; });
        for (const double iso : {1.0, 2.0, 3.0}) {
            const TriangleMesh m = extract(v, iso);
            const auto r = check_mesh(m, v);
            INFO(r);
            INFO("trial " << trial << " iso " << iso);
            REQUIRE(r.bordered_manifold());  // includes no duplicates, no zero area
        }
    }
    // A plateau exactly at the iso value counts as inside: the surface wraps it.
    const Volume plateau = volume_from<std::uint8_t>({5, 5, 5}, [](auto i, auto j, auto k) {
        return (i >= 1 && i <= 3 && j >= 1 && j <= 3 && k >= 1 && k <= 3) ? 100 : 0;
    });
    const TriangleMesh m = extract(plateau, 100.0);
    const auto r = check_mesh(m, plateau);
    INFO(r);
    CHECK(r.closed_manifold());
    CHECK(r.euler() == 2);
    // Vertices sit at the clamp distance outside the plateau, not on its voxels.
    for (const auto& p : m.positions) {
        const float d = std::max({std::abs(p[0] - 2.f), std::abs(p[1] - 2.f), std::abs(p[2] - 2.f)});
        CHECK(d > 1.0f);
        CHECK(d < 1.01f);
    }
}

TEST_CASE("a sphere cut by the volume border is open exactly along the border", "[marching_cubes]") {
    // Gaussian centred near a corner: the surface leaves through three faces.
    for (const std::size_t n : {3u, 6u, 17u}) {
        const double c = 0.2 * double(n - 1);
        const double rad = 0.6 * double(n - 1);
        const Volume v = volume_from<float>({n, n + 1, n + 2}, [&](double i, double j, double k) {
            return std::exp(-((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c)) / (rad * rad));
        });
        const TriangleMesh m = extract(v, std::exp(-1.0));
        const auto r = check_mesh(m, v);
        INFO(r);
        INFO("n " << n);
        CHECK(r.bordered_manifold());
        CHECK(r.open_edges_border > 0);
        CHECK(r.components == 1);
        CHECK(r.euler() == 1);  // a disk
    }
}

namespace {

// Components of {F >= 0} and {F < 0} for the trilinear interpolant of one cell, sampled on an
// n^3 lattice (6-connected flood fill).
std::size_t trilinear_regions(const double f[8], int n) {
    std::vector<int> label(std::size_t(n) * n * n, -1);
    std::vector<char> in(label.size());
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double u = double(x) / (n - 1), v = double(y) / (n - 1), w = double(z) / (n - 1);
                double val = 0;
                for (int c = 0; c < 8; ++c)
                    val += f[c] * ((c & 1) ? u : 1 - u) * ((c & 2) ? v : 1 - v) * ((c & 4) ? w : 1 - w);
                in[std::size_t(x + n * (y + n * z))] = val >= 0;
            }
    std::size_t regions = 0;
    std::vector<int> stack;
    for (std::size_t s = 0; s < label.size(); ++s) {
        if (label[s] >= 0) continue;
        label[s] = int(regions);
        stack.assign(1, int(s));
        while (!stack.empty()) {
            const int p = stack.back();
            stack.pop_back();
            const int x = p % n, y = (p / n) % n, z = p / (n * n);
            const int nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z},
                                  {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
            for (const auto& q : nb) {
                if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n || q[1] >= n || q[2] >= n) continue;
                const int id = q[0] + n * (q[1] + n * q[2]);
                if (label[id] < 0 && in[id] == in[p]) {
                    label[id] = int(regions);
                    stack.push_back(id);
                }
            }
        }
        ++regions;
    }
    return regions;
}

}  // namespace

TEST_CASE("cell topology matches the trilinear interpolant (sampled)", "[marching_cubes]") {
    // k surface pieces (disks, tubes) in a cell split it into k + 1 regions of the two signs.
    // Counted on a 25^3 lattice, and on 81^3 where they disagree (thin features).
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int cells = 0, mismatches = 0, with_tunnel = 0, tunnel_mismatch = 0;
    std::size_t unresolved = 0, mismatch_unresolved = 0;
    for (int trial = 0; trial < 1200; ++trial) {
        double f[8];
        for (double& x : f) x = u(rng);
        // Bias towards the ambiguous: flip signs into a checkerboard now and then.
        if (trial % 3 == 0)
            for (int c = 0; c < 8; ++c) f[c] = std::abs(f[c]) * (((c & 1) ^ ((c >> 1) & 1) ^ ((c >> 2) & 1)) ? 1 : -1);
        const Volume v = volume_from<double>({2, 2, 2}, [&](auto i, auto j, auto k) { return f[i + 2 * j + 4 * k]; });
        MarchingCubesStats st;
        const TriangleMesh m = extract(v, 0.0, &st);
        if (m.triangle_count() == 0) continue;
        const auto r = check_mesh(m, v);
        // A coarse lattice first; only disagreements are sampled finely.
        const bool ok = trilinear_regions(f, 25) == r.components + 1 || trilinear_regions(f, 81) == r.components + 1;
        ++cells;
        unresolved += st.unresolved_tunnels;
        mismatch_unresolved += !ok && st.unresolved_tunnels > 0;
        mismatches += !ok;
        with_tunnel += st.tunnels > 0;
        tunnel_mismatch += st.tunnels > 0 && !ok;
    }
    INFO(cells << " cells, " << mismatches << " disagree; " << with_tunnel << " with a tunnel, " << tunnel_mismatch
               << " of those disagree; " << unresolved << " tunnels left as disks, " << mismatch_unresolved
               << " disagreements among them");
    CHECK(cells > 1000);
    CHECK(with_tunnel > 0);
    // The only disagreements are the counted tunnels into a region bounded by several contours
    // (some MC case 13 configurations), which stay separate disks.
    CHECK(std::size_t(mismatches) == mismatch_unresolved);
    CHECK(unresolved <= std::size_t(cells) / 100);
}
