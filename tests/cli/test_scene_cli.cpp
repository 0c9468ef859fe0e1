// isokit extract scenes end to end: several iso values in one glTF scene, the glTF frame (--unit,
// --up), --region, --largest / --min-triangles, and their usage errors.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <tuple>

#include "../surface/mesh_checks_mc.hpp"
#include "cli_runner.hpp"
#include "isokit/export/mesh_io.hpp"

using isokit::test::run_cli;
using isokit::test::TempDir;
using nlohmann::json;
using namespace isokit;

namespace {

std::string q(const std::string& s) { return "'" + s + "'"; }

using Key = std::tuple<float, float, float, float, float, float>;
Key key(const TriangleMesh& m, std::size_t i) {
    return {m.positions[i][0], m.positions[i][1], m.positions[i][2], m.normals[i][0], m.normals[i][1], m.normals[i][2]};
}

}  // namespace

TEST_CASE("extract --iso A,B: a GLB of two named meshes equal to two single-iso runs byte for byte", "[scene-cli]") {
    TempDir dir;
    const std::string vol = "sample:torus:64x64x32 -g goss:4";
    const auto r = run_cli("extract " + vol + " --iso 0.3,0.6 --json --quiet -o " + q(dir / "two.glb"));
    REQUIRE(r.code == 0);
    REQUIRE(run_cli("extract " + vol + " --iso 0.3 --quiet -o " + q(dir / "a.glb")).code == 0);
    REQUIRE(run_cli("extract " + vol + " --iso 0.6 --quiet -o " + q(dir / "b.glb")).code == 0);
    const MeshFile two = read_mesh_file(dir / "two.glb"), a = read_mesh_file(dir / "a.glb"),
                   b = read_mesh_file(dir / "b.glb");
    REQUIRE(two.parts.size() == 2);
    CHECK(two.parts[0].name == "iso 0.3");
    CHECK(two.parts[1].name == "iso 0.6");
    for (int k = 0; k < 2; ++k) {
        const TriangleMesh& one = (k == 0 ? a : b).parts.at(0).mesh;
        CHECK(two.parts[k].mesh.positions == one.positions);
        CHECK(two.parts[k].mesh.normals == one.normals);
        CHECK(two.parts[k].mesh.indices == one.indices);
    }
    const json j = json::parse(r.out);
    REQUIRE(j["surfaces"].size() == 2);
    CHECK(j["surfaces"][0]["iso"] == 0.3);
    CHECK(j["surfaces"][0]["vertices"] == a.parts[0].mesh.vertex_count());
    CHECK(j["surfaces"][1]["triangles"] == b.parts[0].mesh.triangle_count());
    CHECK(j["vertices"] == two.mesh.vertex_count());
}

TEST_CASE("extract -o out_%d.ply writes one PLY per iso value, in world units, saying so", "[scene-cli]") {
    TempDir dir;
    REQUIRE(run_cli("extract sample:sphere:24x24x24 --iso 0.3,0.6 --quiet -o " + q(dir / "s_%d.ply")).code == 0);
    CHECK(read_mesh(dir / "s_0.ply").vertex_count() > read_mesh(dir / "s_1.ply").vertex_count());
    CHECK(isokit::test::read_text(dir / "s_0.ply").find("comment frame world coordinates, unit 1\n") !=
          std::string::npos);
}

TEST_CASE("extract: the glTF root node in metres, +Y up; unit from the file, mm for scans, 1 for samples",
          "[scene-cli]") {
    TempDir dir;
    auto root_of = [&](const std::string& args) {
        const auto r = run_cli("extract " + args + " --json --quiet -o " + q(dir / "r.glb"));
        REQUIRE(r.code == 0);
        return json::parse(r.out);
    };
    const json sample = root_of("sample:sphere:16x16x16");
    CHECK(sample["unit"] == "1");
    // world (x, y, z) -> glTF (x, z, -y): +z up becomes +Y, -y faces the camera (+Z).
    CHECK(sample["root"] == json({1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0}));
    const json scan = root_of(q(isokit::test::source_path("samples/data/MRbrain.nhdr")) +
                              " --iso 1500 --region 100:140,100:140,40:60");
    CHECK(scan["unit"] == "mm");
    CHECK(scan["root"][0] == 0.001);
    CHECK(scan["root"][9] == 0.001);  // z -> +Y
    const json cm = root_of("sample:sphere:16x16x16 --unit cm --up +y");
    CHECK(cm["root"] == json({0.01, 0.0, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.0, 1.0}));
    // The reader applies the root: the stored millimetres come back in metres.
    const MeshFile f = read_mesh_file(dir / "r.glb");
    CHECK(f.parts.at(0).root[0] == 0.01);
}

TEST_CASE("extract --region equals the matching part of the full extraction, normals at the cut included",
          "[scene-cli]") {
    TempDir dir;
    // Goss alpha 4 with 9 taps reads 4 voxels beyond each grid point: the cut needs the voxels outside.
    const std::string vol = "sample:torus:64x64x32 --noise 0.02 -g goss:4:9 --quiet";
    REQUIRE(run_cli("extract " + vol + " -o " + q(dir / "full.ply")).code == 0);
    REQUIRE(run_cli("extract " + vol + " --region 7:30,0:40,5:18 -o " + q(dir / "part.ply")).code == 0);
    const TriangleMesh full = read_mesh(dir / "full.ply"), part = read_mesh(dir / "part.ply");
    REQUIRE(part.vertex_count() > 0);
    REQUIRE(part.vertex_count() < full.vertex_count());
    // The box in world coordinates, from the sample's geometry (origin + index * spacing): the
    // region holds exactly the full extraction's vertices inside it.
    const json info = json::parse(run_cli("info sample:torus:64x64x32 --json").out);
    const std::size_t lo[3] = {7, 0, 5}, hi[3] = {30, 40, 18};
    std::size_t inside = 0;
    for (const Vec3f& p : full.positions) {
        bool in = true;
        for (int a = 0; a < 3; ++a) {
            const double o = info["origin"][a].get<double>(), sp = info["spacing"][a].get<double>();
            in = in && p[a] >= float(o + lo[a] * sp) && p[a] <= float(o + (hi[a] - 1) * sp);
        }
        inside += in;
    }
    CHECK(part.vertex_count() == inside);
    std::set<Key> full_keys;
    for (std::size_t i = 0; i < full.vertex_count(); ++i) full_keys.insert(key(full, i));
    for (std::size_t i = 0; i < part.vertex_count(); ++i)
        if (!full_keys.count(key(part, i))) FAIL("region vertex " << i << " is not a vertex of the full extraction");
    // Triangles: each region triangle (as three positions) is a full triangle.
    auto tri_keys = [](const TriangleMesh& m) {
        std::set<std::array<float, 9>> s;
        for (std::size_t t = 0; t < m.triangle_count(); ++t) {
            std::array<float, 9> k{};
            for (int c = 0; c < 3; ++c)
                for (int a = 0; a < 3; ++a) k[3 * c + a] = m.positions[m.indices[3 * t + c]][a];
            s.insert(k);
        }
        return s;
    };
    const auto ft = tri_keys(full), pt = tri_keys(part);
    std::size_t missing = 0;
    for (const auto& k : pt) missing += !ft.count(k);
    CHECK(missing == 0);
}

TEST_CASE("extract --largest removes every speck of a noisy sphere and keeps the main body's Euler characteristic",
          "[scene-cli]") {
    TempDir dir;
    const std::string vol = "sample:sphere:48x48x48 --noise 0.1 --seed 3 --quiet";
    REQUIRE(run_cli("extract " + vol + " -o " + q(dir / "all.ply")).code == 0);
    const auto r = run_cli("extract " + vol + " --largest --json -o " + q(dir / "main.ply"));
    REQUIRE(r.code == 0);
    const TriangleMesh all = read_mesh(dir / "all.ply"), main = read_mesh(dir / "main.ply");
    Volume box;  // border checks do not matter for closed pieces
    box.dims = {48, 48, 48};
    const auto all_report = mc_test::check_mesh(all, box), main_report = mc_test::check_mesh(main, box);
    INFO(all_report << "\n" << main_report);
    const json j = json::parse(r.out);
    CHECK(all_report.components > 100);  // the specks
    CHECK(j["components"]["before"] == all_report.components);
    CHECK(j["components"]["after"] == 1);
    CHECK(main_report.components == 1);
    CHECK(main_report.closed_manifold());
    // The largest piece of the unfiltered surface, found here independently (vertex-sharing
    // triangles, flood fill): --largest must give exactly it, so its Euler characteristic too.
    std::vector<std::vector<std::size_t>> of_vertex(all.vertex_count());
    for (std::size_t t = 0; t < all.triangle_count(); ++t)
        for (int c = 0; c < 3; ++c) of_vertex[all.indices[3 * t + c]].push_back(t);
    std::vector<int> label(all.triangle_count(), -1);
    std::vector<std::size_t> sizes;
    for (std::size_t seed = 0; seed < all.triangle_count(); ++seed) {
        if (label[seed] >= 0) continue;
        const int id = int(sizes.size());
        sizes.push_back(0);
        std::vector<std::size_t> stack{seed};
        label[seed] = id;
        while (!stack.empty()) {
            const std::size_t t = stack.back();
            stack.pop_back();
            ++sizes[id];
            for (int c = 0; c < 3; ++c)
                for (std::size_t u : of_vertex[all.indices[3 * t + c]])
                    if (label[u] < 0) label[u] = id, stack.push_back(u);
        }
    }
    const int big = int(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    std::set<std::uint32_t> verts;
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (std::size_t t = 0; t < all.triangle_count(); ++t) {
        if (label[t] != big) continue;
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t a = all.indices[3 * t + c], b = all.indices[3 * t + (c + 1) % 3];
            verts.insert(a);
            edges.insert({std::min(a, b), std::max(a, b)});
        }
    }
    const long chi = long(verts.size()) - long(edges.size()) + long(sizes[big]);
    CHECK(main.triangle_count() == sizes[big]);
    CHECK(main_report.euler() == chi);
    const auto m = run_cli("extract " + vol + " --min-triangles 200 --json -o " + q(dir / "big.ply"));
    REQUIRE(m.code == 0);
    CHECK(json::parse(m.out)["components"]["after"].get<int>() >= 1);
    CHECK(json::parse(m.out)["triangles"].get<std::size_t>() >= main.triangle_count());
}

TEST_CASE("extract scene usage errors: exit 2, a clear message, nothing written", "[scene-cli]") {
    TempDir dir;
    const std::string out = dir / "x.glb";
    const std::pair<std::string, std::string> cases[] = {
        {"--region 0:100,:,:", "ends outside the volume"},
        {"--region 5:6,:,:", "empty"},
        {"--region 0:8,0:8", "X0:X1,Y0:Y1,Z0:Z1"},
        {"--iso 0.3,nan", "not a finite number"},
        {"--up +w", "+w"},
        {"--unit furlong", "furlong"},
        {"--iso 0.3,0.3", "twice"},
        {"--colors 12345", "#RRGGBB"},
    };
    for (const auto& [args, message] : cases) {
        INFO(args);
        const auto r = run_cli("extract sample:sphere:16x16x16 " + args + " --quiet -o " + q(out));
        CHECK(r.code == 2);
        CHECK(r.err.find(message) != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(out));
    }
    const auto ply = run_cli("extract sample:sphere:16x16x16 --iso 0.3,0.6 --quiet -o " + q(dir / "x.ply"));
    CHECK(ply.code == 2);
    CHECK(ply.err.find("%d") != std::string::npos);
    CHECK(std::filesystem::is_empty(dir.path));
}
