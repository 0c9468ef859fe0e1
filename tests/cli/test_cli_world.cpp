// The world frame at the command line: info prints the transform, reader notes reach stderr,
// --frame chooses where extract puts the surface.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstring>

#include "cli_runner.hpp"

using isokit::test::read_text;
using isokit::test::run_cli;
using isokit::test::source_path;
using isokit::test::TempDir;
using isokit::test::write_bytes;
using nlohmann::json;

TEST_CASE("info --json prints directions, space and unit") {
    const auto r = run_cli("info '" + source_path("samples/data/KmeansTest_T1UCharRaw.nii.gz") + "' --json");
    REQUIRE(r.code == 0);
    const json j = json::parse(r.out);
    // Columns: index axis i runs along -x, j along +z, k along +y (nibabel's affine of the file).
    CHECK(j.at("directions") == json({{-1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}}));
    CHECK(j.at("space") == "RAS");
    CHECK(j.at("unit") == "mm");
    CHECK(j.at("spacing") == json({2.0, 2.0, 3.0}));
    CHECK(j.at("origin") == json({-0.0, -254.0, 0.0}));
    const json s = json::parse(run_cli("info sample:sphere:16x16x16 --json").out);
    CHECK(s.at("directions") == json({{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}));
    CHECK(s.at("space") == "");
}

TEST_CASE("reader notes are printed on stderr") {
    TempDir dir;
    const auto path = dir.path / "las.nrrd";
    write_bytes(path, std::string("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspace: LAS\n"
                                  "space directions: (1,0,0) (0,1,0) (0,0,1)\nencoding: raw\n\n") +
                          std::string(8, '\x05'));
    const auto r = run_cli("info '" + path.string() + "'");
    CHECK(r.code == 0);
    CHECK_THAT(r.err, Catch::Contains("isokit: note: ") && Catch::Contains("las.nrrd") && Catch::Contains("mirrored"));
}

TEST_CASE("extract --frame: world follows the file's orientation, index keeps the grid") {
    TempDir dir;
    const std::string nii = "'" + source_path("samples/data/anatomical.nii") + "'";
    const auto world = (dir.path / "world.ply").string(), index = (dir.path / "index.ply").string();
    REQUIRE(run_cli("extract " + nii + " --iso 10000 -o " + world + " --quiet").code == 0);
    REQUIRE(run_cli("extract " + nii + " --iso 10000 --frame index -o " + index + " --quiet").code == 0);
    const std::string a = read_text(world), b = read_text(index);
    REQUIRE(a.size() == b.size());
    CHECK(a != b);  // anatomical.nii flips x: the two frames differ
    const auto bad = run_cli("extract " + nii + " --iso 10000 --frame sideways -o " + (dir.path / "x.ply").string());
    CHECK(bad.code == 2);
    CHECK_THAT(bad.err, Catch::Contains("--frame"));
    CHECK_FALSE(std::filesystem::exists(dir.path / "x.ply"));
    // A volume without orientation gives the same bytes in both frames.
    const auto s1 = (dir.path / "s1.ply").string(), s2 = (dir.path / "s2.ply").string();
    REQUIRE(run_cli("extract sample:torus:56x52x32 -o " + s1 + " --quiet").code == 0);
    REQUIRE(run_cli("extract sample:torus:56x52x32 --frame index -o " + s2 + " --quiet").code == 0);
    CHECK(read_text(s1) == read_text(s2));
}
