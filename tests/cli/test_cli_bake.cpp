// isokit bake end to end: the JSON contract, bad input (exit 2 for usage, 1 for data, nothing
// written), an empty surface, and the same file for 1 and 2 threads.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using isokit::test::read_text;
using isokit::test::run_cli;
using isokit::test::run_cli_json;
using isokit::test::TempDir;

TEST_CASE("bake writes a GLB and reports its figures", "[cli][bake]") {
    TempDir dir;
    const auto out = (dir.path / "s.glb").string();
    const auto j = run_cli_json("bake sample:torus:96x96x48 -g goss:4 --faces 2% --texture-size 512 --json -o " + out);
    for (const char* key : {"faces", "vertices", "fine_triangles", "texture_size", "charts", "atlas_fill", "seconds",
                            "stages", "error", "error_without_map", "truth_error", "truth_error_without_map"})
        CHECK(j.contains(key));
    for (const char* stage : {"extract", "decimate", "atlas", "tangents", "bake", "write"})
        CHECK(j["stages"].contains(stage));
    CHECK(j["texture_size"] == 512);
    CHECK(j["faces"].get<double>() <= 0.03 * j["fine_triangles"].get<double>());
    CHECK(j["error"]["mean"].get<double>() < 1.5);
    CHECK(j["error_without_map"]["mean"].get<double>() > 3 * j["error"]["mean"].get<double>());
    CHECK(read_text(out).substr(0, 4) == "glTF");
}

TEST_CASE("bake: the same bytes for 1 and 2 threads", "[cli][bake]") {
    TempDir dir;
    const auto a = (dir.path / "a.glb").string(), b = (dir.path / "b.glb").string();
    REQUIRE(run_cli("bake sample:sphere:40x40x40 --texture-size 256 --threads 1 -o " + a).code == 0);
    REQUIRE(run_cli("bake sample:sphere:40x40x40 --texture-size 256 --threads 2 -o " + b).code == 0);
    CHECK(read_text(a) == read_text(b));
}

TEST_CASE("bake: bad options and outputs are refused, nothing is written", "[cli][bake]") {
    TempDir dir;
    const auto out = (dir.path / "s.glb").string();
    const std::string base = "bake sample:sphere:24x24x24 ";
    struct Case {
        std::string args, option;
        int code;
    };
    for (const Case& c :
         {Case{"--faces 0", "--faces", 2}, Case{"--faces abc", "--faces", 2}, Case{"--faces 99999999", "--faces", 2},
          Case{"--texture-size 1000", "--texture-size", 2}, Case{"--texture-size 16384", "--texture-size", 2},
          Case{"--supersample 0", "--supersample", 2}, Case{"--decimator qslim", "--decimator", 2}}) {
        INFO(c.args);
        const auto r = run_cli(base + c.args + " -o " + out);
        CHECK(r.code == c.code);
        CHECK(r.err.find(c.option) != std::string::npos);
        CHECK(!std::filesystem::exists(out));
    }
    const auto ply = run_cli(base + "-o " + (dir.path / "s.ply").string());
    CHECK(ply.code == 2);
    CHECK(ply.err.find(".glb") != std::string::npos);
    const auto unwritable = run_cli(base + "-o " + (dir.path / "missing" / "s.glb").string());
    CHECK(unwritable.code == 1);
    CHECK(unwritable.err.find("missing") != std::string::npos);
    CHECK(!std::filesystem::exists(dir.path / "missing"));
}

TEST_CASE("bake: an empty surface gives a valid empty file and a warning", "[cli][bake]") {
    TempDir dir;
    const auto out = (dir.path / "e.glb").string();
    const auto r = run_cli("bake sample:sphere:24x24x24 --iso 5 --texture-size 64 -o " + out);
    CHECK(r.code == 0);
    CHECK(r.err.find("empty") != std::string::npos);
    CHECK(read_text(out).substr(0, 4) == "glTF");
}
