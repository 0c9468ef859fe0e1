// extract --faces: decimated exports and the usage errors of --faces.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "isokit/bake/decimate.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/mesh_components.hpp"

using isokit::test::run_cli;
using isokit::test::run_cli_json;
using isokit::test::source_path;
using isokit::test::TempDir;

TEST_CASE("extract --faces decimates the export", "[cli][decimate]") {
    TempDir dir;
    const auto out = (dir.path / "t.ply").string();
    const auto j = run_cli_json("extract sample:sphere:48x48x48 --faces 2% --json -o " + out);
    const std::size_t fine = j["fine_triangles"], faces = j["triangles"];
    CHECK(faces <= fine / 40);
    CHECK(faces >= fine / 100);
    CHECK(std::filesystem::exists(out));
}

TEST_CASE("extract --faces: bad values are usage errors and write nothing", "[cli][decimate]") {
    TempDir dir;
    const auto out = (dir.path / "t.ply").string();
    for (const char* faces : {"0", "abc", "-3", "0%", "150%", "99999999"}) {
        INFO(faces);
        const auto r = run_cli(std::string("extract sample:sphere:24x24x24 --faces ") + faces + " -o " + out);
        CHECK(r.code == 2);
        CHECK(r.err.find("--faces") != std::string::npos);
        CHECK(!std::filesystem::exists(out));
    }
}

TEST_CASE("extract --faces on MRbrain: the topological floor, said in JSON and a warning; --close-handles",
          "[cli][decimate][mrbrain]") {
    TempDir dir;
    const auto fine_path = (dir.path / "fine.ply").string(), coarse_path = (dir.path / "coarse.ply").string();
    const std::string brain = source_path("samples/data/MRbrain.nhdr") + " --iso 1600 -g goss:4";
    (void)run_cli_json("extract " + brain + " --json -o " + fine_path);
    const isokit::MeshTopology fine = isokit::mesh_topology(isokit::read_mesh(fine_path));
    // 1 % of 1.09 M triangles is below what 6,159 pieces and ~3,300 handles allow.
    const auto r = run_cli("extract " + brain + " --faces 1% --json -o " + coarse_path);
    REQUIRE(r.code == 0);
    const auto j = nlohmann::json::parse(r.out);
    const auto& d = j["decimation"];
    const std::size_t faces = j["triangles"], target = d["target"], floor = d["floor"];
    INFO(d.dump());
    CHECK(target == 10850);
    CHECK(floor > target);
    CHECK(floor > 4 * 6000);  // each closed speck needs a tetrahedron
    CHECK(faces >= floor);
    CHECK(faces < 3 * floor);
    CHECK_FALSE(d["reached"].get<bool>());
    CHECK(d["reason"].get<std::string>().find("topology needs at least " + std::to_string(floor)) != std::string::npos);
    CHECK(r.err.find("not the 10850 asked for") != std::string::npos);
    const isokit::TriangleMesh coarse = isokit::read_mesh(coarse_path);
    const isokit::MeshTopology t = isokit::mesh_topology(coarse);
    CHECK(t.euler == fine.euler);
    CHECK(t.manifold);
    CHECK(t.boundary_edges == fine.boundary_edges);
    // Closing the inside by 2 voxels fills tunnels (and merges specks): another Euler characteristic,
    // far fewer handles (pieces - X / 2 = the sum of genera plus half the border loops), a lower floor.
    const auto c = run_cli_json("extract " + brain + " --close-handles 2 --faces 1% --json -o " + coarse_path);
    const isokit::TriangleMesh closed_mesh = isokit::read_mesh(coarse_path);
    const isokit::MeshTopology closed = isokit::mesh_topology(closed_mesh);
    INFO(c["decimation"].dump());
    CHECK(c["close_handles"] == 2.0);
    CHECK(closed.manifold);
    CHECK(closed.euler != t.euler);
    auto handles = [](const isokit::TriangleMesh& m, long euler) {
        return double(isokit::connected_components(m).count()) - double(euler) / 2;
    };
    CHECK(handles(closed_mesh, closed.euler) < handles(coarse, t.euler) / 4);
    CHECK(c["decimation"]["floor"].get<std::size_t>() < floor);
    CHECK(c["triangles"].get<std::size_t>() < faces);
}
