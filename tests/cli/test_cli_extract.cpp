// `isokit extract` and `isokit points` end to end: files written, JSON contract, thread counts,
// an iso outside the value range.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using isokit::test::read_text;
using isokit::test::run_cli;
using isokit::test::source_path;
using isokit::test::TempDir;
using nlohmann::json;

namespace {

json run_json(const std::string& args) { return isokit::test::run_cli_json(args); }

}  // namespace

TEST_CASE("extract writes PLY and GLB and reports them in JSON") {
    TempDir dir;
    const std::string ply = dir / "sphere.ply";
    const json j = run_json("extract sample:sphere:24x24x24 --gradient goss -o '" + ply + "' --json");
    CHECK(j.at("output") == ply);
    CHECK(j.at("vertices").get<std::size_t>() > 100);
    CHECK(j.at("triangles").get<std::size_t>() > 100);
    CHECK(j.at("seconds").get<double>() >= 0);
    CHECK(read_text(ply).rfind("ply\n", 0) == 0);

    const std::string glb = dir / "sphere.glb";
    const json g = run_json("extract sample:sphere:24x24x24 -o '" + glb + "' --json");
    CHECK(read_text(glb).rfind("glTF", 0) == 0);
    CHECK(g.at("vertices") == j.at("vertices"));  // same surface, another filter and format
    CHECK(g.at("triangles") == j.at("triangles"));

    const std::string draco = dir / "sphere-draco.glb";
    const json d = run_json("extract sample:sphere:24x24x24 --draco -o '" + draco + "' --json");
    CHECK(read_text(draco).find("KHR_draco_mesh_compression") != std::string::npos);

    // Text output without --json names the file.
    const auto text = run_cli("extract sample:sphere:24x24x24 -o '" + (dir / "t.ply") + "'");
    CHECK(text.code == 0);
    CHECK(text.out.find("t.ply") != std::string::npos);
    CHECK(text.err.empty());  // not a terminal: no progress
}

TEST_CASE("extract on a real file with an explicit iso gives the same bytes for any thread count") {
    TempDir dir;
    const std::string nucleon = source_path("samples/data/nucleon.nrrd");
    const json one = run_json("extract '" + nucleon + "' --iso 100 --threads 1 -o '" + (dir / "t1.ply") + "' --json");
    const json two = run_json("extract '" + nucleon + "' --iso 100 --threads 2 -o '" + (dir / "t2.ply") + "' --json");
    CHECK(one.at("triangles").get<std::size_t>() > 0);
    CHECK(read_text(dir.path / "t1.ply") == read_text(dir.path / "t2.ply"));
}

TEST_CASE("extract with --sync writes the same bytes, replacing an older file, for every output format") {
    // --sync only adds the wait for the disk (fsync) before each rename; the bytes and the
    // atomic replacement are the same.
    TempDir dir;
    for (const std::string ext : {"ply", "glb", "gltf", "obj"}) {
        const std::string plain = dir / ("plain." + ext), synced = dir / ("synced." + ext);
        isokit::test::write_bytes(synced, "old");
        run_json("extract sample:sphere:24x24x24 -g goss:4 -o '" + plain + "' --json");
        const json j = run_json("extract sample:sphere:24x24x24 -g goss:4 --sync -o '" + synced + "' --json");
        CHECK(j.at("triangles").get<std::size_t>() > 0);
        INFO(ext);
        std::string text = read_text(synced);
        if (ext == "gltf") text.replace(text.find("synced.bin"), 6, "plain");  // the .bin it names
        CHECK(text == read_text(plain));
    }
    // The .gltf's .bin, written alongside, too.
    CHECK(read_text(dir.path / "synced.bin") == read_text(dir.path / "plain.bin"));
}

TEST_CASE("an iso outside the value range warns and writes a valid empty output") {
    TempDir dir;
    for (const char* name : {"empty.ply", "empty.glb"}) {
        const std::string out = dir / name;
        const auto r = run_cli("extract sample:sphere:16x16x16 --iso 1000 -o '" + out + "' --json");
        INFO(r.err);
        REQUIRE(r.code == 0);
        CHECK(r.err.find("warning") != std::string::npos);
        const json j = json::parse(r.out);
        CHECK(j.at("vertices") == 0);
        CHECK(j.at("triangles") == 0);
        CHECK(std::filesystem::exists(out));
    }
}

TEST_CASE("points writes oriented points") {
    TempDir dir;
    const std::string ply = dir / "points.ply";
    const json j = run_json("points sample:sphere:24x24x24 -o '" + ply + "' --json");
    CHECK(j.at("points").get<std::size_t>() > 100);
    CHECK(j.at("output") == ply);
    CHECK(j.at("seconds").get<double>() >= 0);
    const std::string header = read_text(ply).substr(0, 300);
    CHECK(header.rfind("ply\n", 0) == 0);
    CHECK(header.find("element face") == std::string::npos);

    // Finer than one point per voxel edge: dividing cubes splits the cells.
    const json fine = run_json("points sample:sphere:24x24x24 --spacing 0.25 -o '" + (dir / "f.glb") + "' --json");
    CHECK(fine.at("points").get<std::size_t>() > 4 * j.at("points").get<std::size_t>());
    CHECK(fine.at("subdivisions").get<int>() >= 4);
    CHECK(read_text(dir.path / "f.glb").rfind("glTF", 0) == 0);
    CHECK(run_cli("points sample:sphere:24x24x24 --draco -o '" + (dir / "d.glb") + "'").code == 2);
}
