// render, compare and bench measure normal error with one library function (metrics/normal_error)
// and read their filters with one parser: the same surface gives the same numbers from each, and
// --reference is a filter of its own.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <string>

#include "cli_runner.hpp"

using isokit::test::read_text;
using isokit::test::run_cli;
using isokit::test::TempDir;

namespace {

nlohmann::json json_of(const std::string& args) { return isokit::test::run_cli_json(args + " --json"); }

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

}  // namespace

TEST_CASE("render, compare and bench give one surface one error against the truth", "[cli][agree]") {
    TempDir dir;
    const std::string volume = "sample:torus:56x56x30 --noise 0.03";
    const auto render = json_of("render " + volume + " -g goss:4 --color-by error --size 32x32 -o " + dir / "r.png");
    const auto compare = json_of("compare " + volume + " --filters central,goss:4 --size 32x32 -o " + dir / "cmp");
    const auto bench = json_of("bench " + volume + " --filters central,goss:4 --repeat 1");
    const auto& r = render["error"];
    const auto& c = compare["filters"][1]["error"];
    const auto& b = bench["filters"][1]["error"];
    REQUIRE(compare["filters"][1]["name"] == "goss:4:7");
    REQUIRE(bench["filters"][1]["name"] == "goss:4:7");
    CHECK(render["triangles"] == compare["extract"]["triangles"]);
    CHECK(bench["filters"][1]["vertices"] == compare["extract"]["vertices"]);
    for (const char* key : {"mean", "rms", "p95", "max"}) {
        INFO(key);
        CHECK(r[key].get<double>() == c[key].get<double>());
        CHECK(b[key].get<double>() == c[key].get<double>());
    }
    CHECK(r["mean"].get<double>() > 0.5);  // noise: a real error, not the 0 of an empty measurement
}

TEST_CASE("render and compare take --reference as a filter spec of its own", "[cli][agree]") {
    TempDir dir;
    const std::string volume = "sample:torus:56x56x30 --noise 0.05";
    // The example: goss:4 with cross smoothing, measured against plain central.
    const auto render = json_of("render " + volume +
                                " -g goss:4 --cross-sigma 1 --color-by error --reference central "
                                "--size 32x32 -o " +
                                dir / "r.png");
    const auto compare =
        json_of("compare " + volume + " --filters goss:4+s1 --reference central --size 32x32 -o " + dir / "cmp");
    const auto smoothed =
        json_of("compare " + volume + " --filters goss:4+s1 --reference central+s1 --size 32x32 -o " + dir / "cmp2");
    REQUIRE(render["filter"] == "goss:4:7+s1");
    const double mean = render["error"]["mean"].get<double>();
    CHECK(mean == compare["filters"][0]["error"]["mean"].get<double>());
    CHECK(render["error"]["p95"].get<double>() == compare["filters"][0]["error"]["p95"].get<double>());
    // Against central+s1 the numbers differ: the reference did not inherit --cross-sigma.
    CHECK(std::abs(mean - smoothed["filters"][0]["error"]["mean"].get<double>()) > 0.1);

    // --raw belongs to --gradient, not to the reference.
    const auto raw = run_cli("render " + volume +
                             " -g goss --raw --color-by error --reference central --size 16x16 -o " + dir / "raw.png");
    INFO(raw.err);
    CHECK(raw.code == 0);
}

TEST_CASE("bench and compare refuse an empty list item alike, naming --filters once", "[cli][agree]") {
    TempDir dir;
    const auto bench = run_cli("bench sample:sphere:16x16x16 --filters central,,goss:4");
    const auto compare = run_cli("compare sample:sphere:16x16x16 --filters central,,goss:4 -o " + dir / "cmp");
    CHECK(bench.code == 2);
    CHECK(compare.code == 2);
    for (const auto* r : {&bench, &compare}) {
        INFO(r->err);
        CHECK(count(r->err, "--filters") == 1);
        CHECK(r->err.find("item 2 is empty") != std::string::npos);
    }
    // A filter's parameter error names the option once, in library terms after it.
    const auto taps = run_cli("bench sample:sphere:16x16x16 --filters goss:4:300");
    CHECK(taps.code == 2);
    CHECK(count(taps.err, "--filters") == 1);
    CHECK(count(taps.err, "--taps") == 0);
}

TEST_CASE("compare plots every filter's response, Zucker-Hummel included", "[cli][agree]") {
    TempDir dir;
    const auto r =
        run_cli("compare sample:sphere:16x16x16 --filters central,zucker-hummel --size 16x16 -o " + dir / "cmp");
    INFO(r.err);
    REQUIRE(r.code == 0);
    const std::string svg = read_text(dir / "cmp/response.svg");
    CHECK(svg.find(">zucker-hummel<") != std::string::npos);
    CHECK(svg.find(">central<") != std::string::npos);
}
