// isokit bake end to end: the JSON contract, bad input (exit 2 for usage, 1 for data, nothing
// written), an empty surface, and the same file for 1 and 2 threads.
#include <catch2/catch.hpp>

#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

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
          Case{"--supersample 0", "--supersample", 2}, Case{"--decimator qslim", "--decimator", 2},
          Case{"--faces 0%", "--faces", 2}, Case{"--faces 150%", "--faces", 2}, Case{"--faces -5", "--faces", 2},
          Case{"--faces 2.5", "--faces", 2}, Case{"--texture-size 0", "--texture-size", 2},
          Case{"--texture-size abc", "--texture-size", 2}, Case{"--texture-size 8", "--texture-size", 2},
          Case{"--iso 0.3,nan", "--iso", 2}, Case{"--iso 0.3,0.3", "--iso", 2},
          Case{"--min-triangles abc", "--min-triangles", 2}, Case{"--region 0:100,0:10,0:10", "--region", 2}}) {
        INFO(c.args);
        const auto r = run_cli(base + c.args + " -o " + out);
        CHECK(r.code == c.code);
        CHECK(r.err.find(c.option) != std::string::npos);
        CHECK(!std::filesystem::exists(out));
    }
    // The largest power of two isokit accepts, refused for the memory its bake would need.
    const auto huge = run_cli(base + "--texture-size 16384 -o " + out);
    CHECK(huge.err.find("memory") != std::string::npos);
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

namespace {

// The JSON chunk of a GLB file.
nlohmann::json glb_json(const std::string& glb) {
    REQUIRE(glb.size() >= 20);
    REQUIRE(glb.substr(0, 4) == "glTF");
    std::uint32_t length = 0;
    std::memcpy(&length, glb.data() + 12, 4);
    return nlohmann::json::parse(glb.substr(20, length));
}

}  // namespace

TEST_CASE("bake --iso V1,V2: one named mesh per iso, each its own map, counts as single runs", "[cli][bake]") {
    TempDir dir;
    const std::string base = "bake sample:sphere:48x48x48 --faces 5% --texture-size 256 --json ";
    const auto two = run_cli(base + "--iso 0.3,0.7 -o " + (dir.path / "two.glb").string());
    REQUIRE(two.code == 0);
    const auto j = nlohmann::json::parse(two.out);
    REQUIRE(j["surfaces"].size() == 2);
    std::size_t faces = 0;
    for (int k = 0; k < 2; ++k) {
        const double iso = k ? 0.7 : 0.3;
        const auto one = run_cli(base + "--iso " + std::to_string(iso) + " -o " + (dir.path / "one.glb").string());
        REQUIRE(one.code == 0);
        const auto s = nlohmann::json::parse(one.out);
        const auto& t = j["surfaces"][k];
        CHECK(t["iso"] == s["iso"]);
        for (const char* key : {"faces", "vertices", "fine_triangles", "charts", "texture_size", "error"})
            CHECK(t[key] == s[key]);
        // A smooth sphere: the coarse normals are already close; the map holds them to 8 bits.
        CHECK(t["error"]["mean"].get<double>() < 1.0);
        faces += t["faces"].get<std::size_t>();
    }
    CHECK(j["faces"] == faces);
    const auto doc = glb_json(read_text(dir.path / "two.glb"));
    REQUIRE(doc["meshes"].size() == 2);
    CHECK(doc["meshes"][0]["name"] == "iso 0.3");
    CHECK(doc["meshes"][1]["name"] == "iso 0.7");
    // A material, a normal texture and an image per mesh; each primitive carries its own TANGENT.
    CHECK(doc["materials"].size() == 2);
    CHECK(doc["images"].size() == 2);
    std::set<int> textures;
    for (int k = 0; k < 2; ++k) {
        const auto& p = doc["meshes"][k]["primitives"][0];
        CHECK(p["attributes"].contains("TANGENT"));
        CHECK(p["attributes"].contains("TEXCOORD_0"));
        CHECK(p["material"] == k);
        textures.insert(doc["materials"][k]["normalTexture"]["index"].get<int>());
        CHECK(doc["accessors"][p["indices"].get<int>()]["count"] == 3 * j["surfaces"][k]["faces"].get<int>());
    }
    CHECK(textures.size() == 2);
}

TEST_CASE("bake --min-triangles / --largest drop specks before the decimation", "[cli][bake]") {
    TempDir dir;
    const std::string base =
        "bake sample:torus:96x96x48 --noise 0.05 --seed 3 -g goss:4 --faces 2% --texture-size 512 --json -o " +
        (dir.path / "n.glb").string();
    const auto all = run_cli(base);
    const auto kept = run_cli(base + " --min-triangles 200");
    const auto largest = run_cli(base + " --largest");
    REQUIRE(all.code == 0);
    REQUIRE(kept.code == 0);
    REQUIRE(largest.code == 0);
    const auto a = nlohmann::json::parse(all.out), k = nlohmann::json::parse(kept.out),
               l = nlohmann::json::parse(largest.out);
    CHECK_FALSE(a.contains("components"));
    const std::size_t before = k["components"]["before"];
    CHECK(before > 10);  // the noise leaves specks around the torus
    CHECK(k["components"]["after"].get<std::size_t>() < before);
    CHECK(l["components"]["after"] == 1);
    CHECK(l["components"]["before"] == before);
    CHECK(l["fine_triangles"].get<std::size_t>() < a["fine_triangles"].get<std::size_t>());
    // Fewer pieces to hold: fewer charts, and the map still does its work.
    CHECK(l["charts"].get<int>() < a["charts"].get<int>());
    CHECK(l["error"]["mean"].get<double>() < 0.5 * l["error_without_map"]["mean"].get<double>());
}
