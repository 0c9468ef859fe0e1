// extract --faces: decimated exports and the usage errors of --faces.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using isokit::test::run_cli;
using isokit::test::run_cli_json;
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
