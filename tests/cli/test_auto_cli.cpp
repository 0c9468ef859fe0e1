// `--gradient auto` in the commands that extract: the filter is chosen from the voxels, named on
// stderr and in the JSON, and smooths more when the same volume is noisier.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using isokit::test::run_cli;
using isokit::test::TempDir;
using json = nlohmann::json;

namespace {
json extract_auto(const std::string& volume, const TempDir& dir, const std::string& name) {
    const auto r = run_cli("extract " + volume + " --gradient auto --json -o '" + (dir / name) + "'");
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(r.err.find("--gradient auto chose") != std::string::npos);
    return json::parse(r.out);
}
}  // namespace

TEST_CASE("extract --gradient auto chooses a real filter, smoother for noisier data") {
    TempDir dir;
    const json clean = extract_auto("sample:torus:128x128x64", dir, "clean.ply");
    const json noisy = extract_auto("sample:torus:128x128x64 --noise 0.05 --seed 3", dir, "noisy.ply");
    const std::string a = clean["filter"], b = noisy["filter"];
    CHECK(a.rfind("goss:", 0) == 0);
    CHECK(a.find("+s") == std::string::npos);  // clean detail: sharp, no smoothing across
    // The noisy choice smooths across the axis: cross smoothing (+s...) or a filter built to.
    CHECK(a != b);
    const bool smooths =
        b.find("+s") != std::string::npos || b == "sobel" || b == "zucker-hummel" || b == "farid5" || b == "farid7";
    CHECK(smooths);
    CHECK(clean["vertices"].get<long>() > 0);
}

TEST_CASE("points --gradient auto works and usage errors still come first") {
    TempDir dir;
    const auto r = run_cli("points sample:sphere:48x48x48 --gradient auto --quiet -o '" + (dir / "p.ply") + "'");
    INFO(r.err);
    CHECK(r.code == 0);
    CHECK(r.err.find("--gradient auto chose") == std::string::npos);  // --quiet
    CHECK(run_cli("extract sample:sphere --gradient goss --taps 8 -o '" + (dir / "x.ply") + "'").code == 2);
}

TEST_CASE("compare's report lists the candidates auto weighed, as filter --gradient auto does", "[cli][auto]") {
    TempDir dir;
    const std::string volume = "sample:torus:64x64x32 --noise 0.02 --seed 4";
    const json filter = isokit::test::run_cli_json("filter --gradient auto " + volume + " --json");
    const json compare = isokit::test::run_cli_json("compare " + volume +
                                                    " --filters central,auto --size 32x32 --json -o " + dir / "cmp");
    REQUIRE(compare["filters"].size() == 2);
    const json& a = compare["filters"][1];
    CHECK(a["auto"] == true);
    CHECK(a["name"] == filter["name"]);
    const json& mine = a["auto_candidates"];
    const json& theirs = filter["candidates"];
    REQUIRE(mine.size() == theirs.size());
    REQUIRE(mine.size() > 100);  // every family, every candidate, not a short list
    for (std::size_t i = 0; i < mine.size(); ++i) {
        INFO(i);
        CHECK(mine[i]["name"] == theirs[i]["name"]);
        CHECK(mine[i]["predicted_error"].get<double>() == theirs[i]["predicted_error"].get<double>());
        CHECK(mine[i]["predicted_error"].get<double>() > 0);  // noisy data: every candidate has an error
    }
    const std::string html = isokit::test::read_text(dir / "cmp/index.html");
    CHECK(html.find("candidate auto weighed") != std::string::npos);
    CHECK(html.find("bias floor added") != std::string::npos);
    CHECK(html.find(theirs[1]["name"].get<std::string>()) != std::string::npos);
}

TEST_CASE("compare's report shows the rounding bootstrap's factors where it ran", "[cli][auto]") {
    // A clean u8 sphere: rounding is not dithered, so auto measured each candidate's noise, and
    // the report's table says by how much it differs from white noise's; on floats it does not.
    TempDir dir;
    const json u8 = isokit::test::run_cli_json(
        "compare sample:sphere:40x40x40:u8 --filters central,auto --size 32x32 "
        "--json -o " +
        dir / "u8");
    REQUIRE(u8["filters"].size() == 2);
    bool moved = false;
    for (const auto& k : u8["filters"][1]["auto_candidates"]) moved = moved || k["noise_factor"].get<double>() != 1.0;
    CHECK(moved);
    CHECK(isokit::test::read_text(dir / "u8/index.html").find("rounding noise over white") != std::string::npos);
    isokit::test::run_cli_json("compare sample:sphere:40x40x40 --filters central,auto --size 32x32 --json -o " +
                               dir / "f32");
    CHECK(isokit::test::read_text(dir / "f32/index.html").find("rounding noise over white") == std::string::npos);
}
