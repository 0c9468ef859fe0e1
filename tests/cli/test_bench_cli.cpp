// `isokit bench` end to end: the JSON contract of DESIGN.md, the CSV and SVG outputs, usage errors.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <set>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

struct Run {
    int code = -1;
    std::string out;
};

Run run(const std::string& args) {
    const std::string cmd = std::string(ISOKIT_CLI) + " " + args + " 2>/dev/null";
    Run r;
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p);
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::filesystem::path temp_dir() {
    auto d = std::filesystem::temp_directory_path() / ("isokit_bench_cli_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
}

}  // namespace

TEST_CASE("bench --json follows the contract and measures the sample's error", "[cli][bench]") {
    const auto dir = temp_dir();
    const auto csv = dir / "bench.csv", svg = dir / "bench.svg";
    const Run r =
        run("bench sample:torus:64x64x32 --filters central,goss:4,sobel,goss:8:9+s0.8 --repeat 2 --json --csv " +
            csv.string() + " --plot " + svg.string());
    REQUIRE(r.code == 0);
    const auto j = nlohmann::json::parse(r.out);
    REQUIRE(j["filters"].is_array());
    REQUIRE(j["filters"].size() == 4);
    CHECK(j["filters"][1]["name"] == "goss:4:7");
    CHECK(j["filters"][3]["name"] == "goss:8:9+s0.8");
    std::size_t vertices = 0;
    int front = 0;
    for (const auto& f : j["filters"]) {
        CHECK(f["seconds"].get<double>() > 0);
        CHECK(f["normals_seconds"].get<double>() >= 0);
        CHECK(f["normals_seconds"].get<double>() <= f["seconds"].get<double>());
        CHECK(f["vertices"].get<std::size_t>() > 1000);
        if (vertices) CHECK(f["vertices"].get<std::size_t>() == vertices);  // same surface, other normals
        vertices = f["vertices"].get<std::size_t>();
        REQUIRE(f["error"].is_object());
        const double mean = f["error"]["mean"], rms = f["error"]["rms"], p95 = f["error"]["p95"],
                     mx = f["error"]["max"];
        CHECK(0 < mean);
        CHECK(mean <= rms);
        CHECK(rms <= mx);
        CHECK(p95 <= mx);
        front += f["pareto"].get<bool>();
    }
    CHECK(front >= 1);
    // The clean torus: Goss alpha 4 beats the center difference (the measured order, not timing).
    CHECK(j["filters"][1]["error"]["mean"].get<double>() < j["filters"][0]["error"]["mean"].get<double>());

    const std::string table = slurp(csv);
    CHECK(table.rfind("filter,seconds,normals_seconds,vertices", 0) == 0);
    CHECK(std::count(table.begin(), table.end(), '\n') == 5);
    const std::string plot = slurp(svg);
    CHECK(plot.rfind("<svg", 0) == 0);
    CHECK(plot.find("Pareto front") != std::string::npos);
    CHECK(plot.find("goss:4:7") != std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST_CASE("bench on a file without truth reports null errors", "[cli][bench]") {
    const std::string file = std::string(ISOKIT_SOURCE_DIR) + "/samples/data/nucleon.nrrd";
    REQUIRE(std::filesystem::exists(file));
    const Run r = run("bench " + file + " --iso 100 --filters central,goss:4 --repeat 1 --json");
    REQUIRE(r.code == 0);
    const auto j = nlohmann::json::parse(r.out);
    REQUIRE(j["filters"].size() == 2);
    for (const auto& f : j["filters"]) {
        CHECK(f["error"].is_null());
        CHECK_FALSE(f["pareto"].get<bool>());
    }
}

TEST_CASE("bench usage errors exit 2", "[cli][bench]") {
    CHECK(run("bench sample:sphere:32x32x32 --filters central,nonsense").code == 2);
    CHECK(run("bench sample:sphere:32x32x32 --filters goss:0:5").code == 2);  // not normalisable
    CHECK(run("bench sample:sphere:32x32x32 --repeat 0").code == 2);
    const std::string file = std::string(ISOKIT_SOURCE_DIR) + "/samples/data/nucleon.nrrd";
    CHECK(run("bench " + file + " --filters central").code == 2);            // a file needs --iso
    CHECK(run("bench " + file + " --iso 100 --plot /tmp/x.svg").code == 2);  // no truth to plot
}

TEST_CASE("filter --gradient auto prints the estimate and smooths more for a noisier sample", "[cli][auto]") {
    const Run clean = run("filter --gradient auto sample:torus:96x96x48 --json");
    const Run noisy = run("filter --gradient auto sample:torus:96x96x48 --noise 0.05 --json");
    REQUIRE(clean.code == 0);
    REQUIRE(noisy.code == 0);
    const auto a = nlohmann::json::parse(clean.out), b = nlohmann::json::parse(noisy.out);
    CHECK(a["estimate"]["sigma"].get<double>() < 1e-3);
    CHECK(b["estimate"]["relative_noise"].get<double>() > 0.3);
    // The clean choice would let more noise through on the noisy volume than the noisy choice does.
    CHECK(a["name"] != b["name"]);
    for (const auto& k : b["candidates"])
        if (k["name"] == a["name"])
            CHECK(k["noise_error"].get<double>() > b["candidates"][0]["noise_error"].get<double>());
    CHECK_FALSE(b["reason"].get<std::string>().empty());
    CHECK(run("filter --gradient auto").code == 2);                  // needs a VOLUME
    CHECK(run("filter --gradient central sample:torus").code == 2);  // only auto reads one
}

TEST_CASE("filter --gradient auto --json lists every candidate weighed with its estimated error", "[cli][auto]") {
    const Run r = run("filter --gradient auto sample:sphere:48x48x48 --noise 0.02 --seed 5 --json");
    REQUIRE(r.code == 0);
    const auto j = nlohmann::json::parse(r.out);
    const auto& c = j["candidates"];
    REQUIRE(c.size() > 100);
    CHECK(c[0]["name"] == j["name"]);
    CHECK(c[0]["predicted_error"].get<double>() == j["predicted_error"].get<double>());
    std::set<std::string> kinds;
    double last = 0;
    for (const auto& k : c) {
        const double e = k["predicted_error"], b = k["bias_error"], n = k["noise_error"];
        CHECK(e >= last);      // best first
        CHECK(e >= b - 1e-9);  // the whole error is at least either share alone
        CHECK(e >= n - 1e-9);
        // What the bias floor added is part of the error, never a subtraction from it.
        CHECK(k["floor_error"].get<double>() >= 0);
        CHECK(k["floor_error"].get<double>() <= e + 1e-9);
        last = e;
        const std::string name = k["name"];
        kinds.insert(name.substr(0, name.find_first_of(":+")));
    }
    CHECK(kinds == std::set<std::string>{"central", "goss", "sobel", "zucker-hummel", "farid5", "farid7"});
    CHECK(j["estimate"]["vertices"].get<int>() > 1000);
    // A fraction of the noisy value range, which the noise itself widens.
    CHECK(j["estimate"]["sigma_fraction"].get<double>() > 0.014);
    CHECK(j["estimate"]["sigma_fraction"].get<double>() < 0.022);
    // Floating-point voxels with fractions: no rounding floor, sigma is the residual's.
    CHECK(j["estimate"]["rounding_sigma"].get<double>() == 0);
    CHECK(j["estimate"]["sigma"].get<double>() == j["estimate"]["residual_sigma"].get<double>());
    // Nor a rounding bootstrap: every candidate's noise is white noise's.
    CHECK(j["estimate"]["rounding_draws"].get<int>() == 0);
    for (const auto& w : j["candidates"]) CHECK(w["noise_factor"].get<double>() == 1.0);

    // The same sphere, clean, stored as u8: rounding to the value step sets the floor, and the text
    // form says which estimate the choice used.
    const Run u = run("filter --gradient auto sample:sphere:48x48x48:u8 --json");
    REQUIRE(u.code == 0);
    const auto k = nlohmann::json::parse(u.out)["estimate"];
    CHECK(k["rounding_sigma"].get<double>() > 0);
    CHECK(k["sigma"].get<double>() == std::max(k["residual_sigma"].get<double>(), k["rounding_sigma"].get<double>()));
    // Clean, the rounding is not dithered: the bootstrap measured the candidates' noise, and the
    // text form says so.
    CHECK(k["rounding_draws"].get<int>() > 100);
    const auto candidates = nlohmann::json::parse(u.out)["candidates"];
    double farthest = 0;  // the factor farthest from white noise's 1
    for (const auto& w : candidates) farthest = std::max(farthest, std::abs(w["noise_factor"].get<double>() - 1));
    CHECK(farthest > 0.05);
    const Run text = run("filter --gradient auto sample:sphere:48x48x48:u8");
    REQUIRE(text.code == 0);
    CHECK_THAT(text.out, Catch::Contains(k["rounding_sigma"] > k["residual_sigma"] ? "rounding floor" : "Immerkaer"));
    CHECK_THAT(text.out, Catch::Contains("rounded again"));
    CHECK_THAT(text.out, Catch::Contains("held at least to what it shows on the data smoothed"));
    CHECK_THAT(text.out, Catch::Contains("noise      floor"));  // the table's column
}

TEST_CASE("bench of an empty surface reports no error values, not zeros", "[cli][bench]") {
    const Run r = run("bench sample:sphere:20x20x20 --iso 5 --filters central,goss:4 --repeat 1 --json");
    REQUIRE(r.code == 0);
    const auto j = nlohmann::json::parse(r.out);
    REQUIRE(j["filters"].size() == 2);
    for (const auto& f : j["filters"]) {
        CHECK(f["vertices"] == 0);
        CHECK(f["error"].is_null());
        CHECK(f["pareto"] == false);
    }
}
