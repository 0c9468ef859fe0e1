// The isokit command end to end: exit codes, `info` and `filter` output (DESIGN.md's JSON contract),
// usage and data errors, progress only on a terminal.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>

#include "cli_runner.hpp"

using isokit::test::run_cli;
using isokit::test::source_path;
using isokit::test::TempDir;
using nlohmann::json;

namespace {

json parse_stdout(const isokit::test::RunResult& r) {
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    REQUIRE(r.code == 0);
    return json::parse(r.out);  // one object, nothing else on stdout
}

double round4(double v) { return std::round(v * 1e4) / 1e4; }

}  // namespace

TEST_CASE("exit codes of the command itself") {
    CHECK(run_cli("").code == 2);  // a subcommand is required
    CHECK(run_cli("--help").code == 0);
    CHECK(run_cli("info --help").code == 0);
    const auto version = run_cli("--version");
    CHECK(version.code == 0);
    CHECK_FALSE(version.out.empty());
    CHECK(run_cli("no-such-command").code == 2);
    CHECK(run_cli("info").code == 2);  // VOLUME missing
    CHECK(run_cli("info sample:sphere --no-such-option").code == 2);
}

TEST_CASE("info --json on the real nucleon volume") {
    const json j = parse_stdout(run_cli("info '" + source_path("samples/data/nucleon.nrrd") + "' --json"));
    CHECK(j.at("dims") == json({41, 41, 41}));
    CHECK(j.at("type") == "u8");
    CHECK(j.at("spacing") == json({1.0, 1.0, 1.0}));
    CHECK(j.at("origin") == json({0.0, 0.0, 0.0}));
    CHECK(j.at("range") == json({0.0, 249.0}));
    const double iso = j.at("suggested_iso");
    // Integer data: Otsu's threshold falls half-way between two values, inside the range.
    CHECK(iso > 0);
    CHECK(iso < 249);
    CHECK(iso - std::floor(iso) == 0.5);
    CHECK(j.at("voxels") == 41 * 41 * 41);
}

TEST_CASE("info on a sample, text and JSON") {
    const json j = parse_stdout(run_cli("info sample:sphere:32x32x24 --json"));
    CHECK(j.at("dims") == json({32, 32, 24}));
    CHECK(j.at("type") == "f32");
    for (const char* key : {"spacing", "origin", "range", "suggested_iso"}) CHECK(j.contains(key));
    const double lo = j["range"][0], hi = j["range"][1], iso = j["sample_iso"], otsu = j["suggested_iso"];
    CHECK(lo < iso);
    CHECK(iso < hi);
    CHECK(lo < otsu);
    CHECK(otsu < hi);

    const json u8 = parse_stdout(run_cli("info sample:sphere:16x16x16:u8 --json"));
    CHECK(u8.at("type") == "u8");

    const auto text = run_cli("info sample:sphere:16x16x16");
    CHECK(text.code == 0);
    CHECK(text.out.find("16 x 16 x 16") != std::string::npos);
    CHECK(text.out.find("suggested iso") != std::string::npos);
}

TEST_CASE("info on a headerless raw file and on a slice stack") {
    TempDir dir;
    std::string bytes;
    for (int i = 0; i < 4 * 3 * 2; ++i) bytes.push_back(static_cast<char>(10 + i));
    isokit::test::write_bytes(dir / "cube.raw", bytes);
    const json raw =
        parse_stdout(run_cli("info '" + (dir / "cube.raw") + "' --dims 4,3,2 --type u8 --spacing 0.5,1,2 --json"));
    CHECK(raw.at("dims") == json({4, 3, 2}));
    CHECK(raw.at("range") == json({10.0, 33.0}));
    CHECK(raw.at("spacing") == json({0.5, 1.0, 2.0}));

    // Three slices of 2x2 big-endian u16, named s.1 .. s.3.
    for (int z = 1; z <= 3; ++z) {
        std::string slice;
        for (int i = 0; i < 4; ++i) {
            const std::uint16_t v = static_cast<std::uint16_t>(1000 * z + i);
            slice.push_back(static_cast<char>(v >> 8));
            slice.push_back(static_cast<char>(v & 0xff));
        }
        isokit::test::write_bytes(dir / ("s." + std::to_string(z)), slice);
    }
    const json stack =
        parse_stdout(run_cli("info '" + (dir / "s.%d") + "' --slices 1..3 --dims 2,2 --type u16 --endian big --json"));
    CHECK(stack.at("dims") == json({2, 2, 3}));
    CHECK(stack.at("type") == "u16");
    CHECK(stack.at("range") == json({1000.0, 3003.0}));
}

TEST_CASE("filter --json: the center difference and the paper's Goss taps") {
    const json c = parse_stdout(run_cli("filter --gradient central --json"));
    CHECK(c.at("name") == "central");
    CHECK(c.at("offsets") == json({-1, 0, 1}));
    CHECK(c.at("taps") == json({0.5, 0.0, -0.5}));
    CHECK(c.at("normalized") == true);

    const json g = parse_stdout(run_cli("filter --gradient goss --alpha 4 --raw --json"));
    CHECK(g.at("offsets") == json({-3, -2, -1, 0, 1, 2, 3}));
    const std::vector<double> paper{0.1086, -0.3167, 0.8964, 0, -0.8964, 0.3167, -0.1086};
    const std::vector<double> taps = g.at("taps");
    REQUIRE(taps.size() == paper.size());
    for (std::size_t k = 0; k < taps.size(); ++k) CHECK(round4(taps[k]) == Approx(paper[k]).margin(1e-12));
    CHECK(g.at("normalized") == false);

    // The paper's alpha = 8 taps (figure 7a) through the compact form, raw.
    const json g8 = parse_stdout(run_cli("filter --gradient goss:8 --raw --json"));
    const std::vector<double> paper8{0.0276, -0.1845, 0.7888, 0, -0.7888, 0.1845, -0.0276};
    const std::vector<double> taps8 = g8.at("taps");
    REQUIRE(taps8.size() == paper8.size());
    for (std::size_t k = 0; k < taps8.size(); ++k) CHECK(round4(taps8[k]) == Approx(paper8[k]).margin(1e-12));

    // Normalised (the default): a unit ramp gets slope 1, g = sum_m h(-m) m.
    const json n = parse_stdout(run_cli("filter --gradient goss --taps 9 --json"));
    const std::vector<double> t9 = n.at("taps");
    const std::vector<int> o9 = n.at("offsets");
    REQUIRE(t9.size() == 9);
    double slope = 0;
    for (std::size_t k = 0; k < t9.size(); ++k) slope += t9[k] * -o9[k];
    CHECK(slope == Approx(1.0).epsilon(1e-12));
    CHECK(n.at("normalized") == true);

    for (const char* name : {"sobel", "zucker-hummel", "farid5", "farid7"}) {
        const json f = parse_stdout(run_cli(std::string("filter --json --gradient ") + name));
        CHECK(f.at("normalized") == true);
        CHECK(f.at("taps").size() == f.at("offsets").size());
    }
}

TEST_CASE("bad gradient options are usage errors (exit 2) naming the option") {
    struct Case {
        const char* args;
        const char* option;
    };
    for (const Case& c :
         {Case{"--gradient goss --taps 6", "--taps"}, Case{"--gradient goss --taps -7", "--taps"},
          Case{"--gradient goss --taps 1", "--taps"}, Case{"--gradient goss --alpha -1", "--alpha"},
          Case{"--gradient goss --alpha nan", "--alpha"}, Case{"--gradient goss --alpha inf", "--alpha"},
          Case{"--gradient nosuch", "--gradient"}, Case{"--gradient central --taps 9", "--taps"},
          Case{"--gradient sobel --alpha 2", "--alpha"}, Case{"--gradient goss:x", "--gradient"}}) {
        const auto r = run_cli(std::string("filter ") + c.args);
        INFO(c.args << " -> " << r.err);
        CHECK(r.code == 2);
        CHECK(r.err.find(c.option) != std::string::npos);
        CHECK(r.out.empty());
    }
    CHECK(run_cli("extract sample:sphere:16x16x16 --gradient goss --taps 4 -o x.ply").code == 2);
}

TEST_CASE("usage errors of volumes and outputs exit 2") {
    TempDir dir;
    CHECK(run_cli("info sample:sphere --dims 4,4,4").code == 2);  // raw options on a sample
    CHECK(run_cli("info sample:no-such-sample").code == 2);
    CHECK(run_cli("info sample:sphere --max-memory lots").code == 2);
    CHECK(run_cli("info sample:sphere --quiet --progress").code == 2);  // exclusive
    CHECK(run_cli("extract sample:sphere:16x16x16").code == 2);         // -o missing
    CHECK(run_cli("extract '" + source_path("samples/data/nucleon.nrrd") + "' -o '" + (dir / "a.ply") + "'").code ==
          2);  // a file needs --iso
    CHECK(run_cli("extract sample:sphere:16x16x16 --draco -o '" + (dir / "a.ply") + "'").code == 2);
    CHECK(run_cli("extract sample:sphere:16x16x16 -o '" + (dir / "a.xyz") + "'").code == 2);
    CHECK(run_cli("points sample:sphere:16x16x16 --spacing 1 --image-size 64 -o '" + (dir / "a.ply") + "'").code == 2);
    CHECK(run_cli("filter --response '" + (dir / "r.txt") + "'").code == 2);
    CHECK_FALSE(std::filesystem::exists(dir.path / "a.ply"));
}

TEST_CASE("data errors exit 1 with 'isokit: error:' and the file name") {
    TempDir dir;
    const auto missing = run_cli("info '" + (dir / "missing.nrrd") + "'");
    CHECK(missing.code == 1);
    CHECK(missing.err.find("isokit: error:") != std::string::npos);
    CHECK(missing.err.find("missing.nrrd") != std::string::npos);

    isokit::test::write_bytes(dir / "short.raw", std::string(100, '\x01'));
    const auto short_raw = run_cli("info '" + (dir / "short.raw") + "' --dims 10,10,10 --type u8");
    CHECK(short_raw.code == 1);
    CHECK(short_raw.err.find("isokit: error:") != std::string::npos);
    CHECK(short_raw.err.find("short.raw") != std::string::npos);

    isokit::test::write_bytes(dir / "garbage.nrrd", "this is not a NRRD header\n");
    const auto garbage = run_cli("extract '" + (dir / "garbage.nrrd") + "' --iso 1 -o '" + (dir / "g.ply") + "'");
    CHECK(garbage.code == 1);
    CHECK(garbage.err.find("garbage.nrrd") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir.path / "g.ply"));

    const auto unwritable = run_cli("filter --response '" + (dir / "no/folder.csv") + "'");
    CHECK(unwritable.code == 1);
    CHECK(unwritable.err.find("isokit: error:") != std::string::npos);
}

TEST_CASE("progress: silent when stderr is not a terminal, shown with --progress") {
    const auto quiet = run_cli("info sample:sphere:16x16x16");
    CHECK(quiet.code == 0);
    CHECK(quiet.err.empty());
    const auto shown = run_cli("info sample:sphere:16x16x16 --progress --json");
    CHECK(shown.code == 0);
    CHECK(shown.err.find("isokit: ") != std::string::npos);
    CHECK_NOTHROW(json::parse(shown.out));  // progress never reaches stdout
    CHECK(run_cli("info sample:sphere:16x16x16 --quiet").err.empty());
}

TEST_CASE("filter writes its frequency response as CSV and SVG") {
    TempDir dir;
    const auto csv = run_cli("filter --gradient goss --response '" + (dir / "r.csv") + "' --response-points 10");
    REQUIRE(csv.code == 0);
    const std::string table = isokit::test::read_text(dir.path / "r.csv");
    CHECK(table.rfind("frequency,ideal,goss:4:7\n", 0) == 0);
    CHECK(std::count(table.begin(), table.end(), '\n') == 12);  // header + 11 frequencies

    const auto svg = run_cli("filter --response-set paper --response '" + (dir / "paper.svg") + "'");
    REQUIRE(svg.code == 0);
    const std::string plot = isokit::test::read_text(dir.path / "paper.svg");
    CHECK(plot.find("<svg") != std::string::npos);
    for (const char* label : {"ideal", "center difference", "alpha 0", "alpha 4", "alpha 8", "alpha 16"})
        CHECK(plot.find(label) != std::string::npos);
}
