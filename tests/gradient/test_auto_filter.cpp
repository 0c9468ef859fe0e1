// The filter benchmark's measured order on the samples, the noise estimate against the noise the
// samples were given, and `--gradient auto`: it smooths more for noisier versions of one volume and
// beats fixed choices on cases it was not calibrated on.
#include <catch2/catch.hpp>

#include <map>

#include "isokit/gradient/auto_filter.hpp"
#include "isokit/gradient/noise_estimate.hpp"
#include "isokit/metrics/filter_benchmark.hpp"
#include "isokit/samples/sample.hpp"

using namespace isokit;

namespace {

Sample sample(const char* spec, double noise, std::uint64_t seed = 1) {
    SampleSpec s = parse_sample_spec(spec);
    s.noise = noise;
    s.seed = seed;
    return make_sample(s);
}

std::map<std::string, double> mean_errors(const Sample& s, const char* filters) {
    FilterBenchmarkOptions o;
    o.repeat = 1;
    const FilterBenchmark b = benchmark_filters(s.volume, s.iso, parse_filter_list(filters), s.truth.gradient, o);
    std::map<std::string, double> out;
    for (const auto& r : b.rows) {
        REQUIRE(r.error);
        REQUIRE(r.error->count == r.vertices);  // every vertex of these samples has a true normal
        REQUIRE(r.vertices > 1000);
        out[r.name] = r.error->mean;
    }
    return out;
}

}  // namespace

TEST_CASE("default benchmark list leaves out the unnormalisable Goss filters", "[bench]") {
    const auto list = default_benchmark_filters();
    CHECK(list.size() == 5 + 4 * 5 - 2);
    for (const auto& s : list) CHECK_NOTHROW(make_filter(s));
    FilterSpec g;
    g.kind = FilterKind::goss;
    g.alpha = 0;
    for (int taps : {5, 9}) {
        g.taps = taps;
        CHECK_THROWS_AS(make_filter(g), Error);
    }
}

TEST_CASE("Pareto front: a row is on it unless another is faster and more accurate", "[bench]") {
    std::vector<FilterBenchmarkRow> rows(4);
    const double t[4] = {1, 2, 3, 4}, e[4] = {10, 5, 6, 1};
    for (int i = 0; i < 4; ++i) {
        rows[i].seconds = t[i];
        rows[i].error = AngularErrorStats{e[i], e[i], e[i], e[i], 1};
    }
    mark_pareto_front(rows);
    CHECK(rows[0].pareto);
    CHECK(rows[1].pareto);
    CHECK_FALSE(rows[2].pareto);  // slower and less accurate than rows[1]
    CHECK(rows[3].pareto);
}

TEST_CASE("clean torus: errors decrease from center difference to Goss alpha 4", "[bench]") {
    const Sample s = sample("sample:torus:128x128x64", 0.0);
    const auto e = mean_errors(s, "central,goss:2:7,goss:4:7,sobel");
    INFO("central " << e.at("central") << ", goss:4:7 " << e.at("goss:4:7") << ", sobel " << e.at("sobel"));
    CHECK(e.at("goss:4:7") < 0.75 * e.at("central"));
    // Smoothing across the axis costs detail on clean data.
    CHECK(e.at("central") < e.at("sobel"));
    // The sharpest window lets ripple through: alpha 4 is better than alpha 2 here.
    CHECK(e.at("goss:4:7") < e.at("goss:2:7"));
}

TEST_CASE("torus at 5 % noise: a higher alpha wins, smoothing across wins more", "[bench]") {
    const Sample s = sample("sample:torus:128x128x64", 0.05);
    const auto e = mean_errors(s, "goss:4:7,goss:8:7,goss:16:7,sobel,goss:16:7+s1.2");
    INFO("goss:4:7 " << e.at("goss:4:7") << ", goss:8:7 " << e.at("goss:8:7") << ", goss:16:7 " << e.at("goss:16:7"));
    CHECK(e.at("goss:16:7") < e.at("goss:8:7"));
    CHECK(e.at("goss:8:7") < e.at("goss:4:7"));
    CHECK(e.at("sobel") < e.at("goss:16:7"));
    CHECK(e.at("goss:16:7+s1.2") < e.at("goss:16:7"));
}

TEST_CASE("noise estimate recovers the samples' noise", "[auto]") {
    for (const char* spec : {"sample:torus:96x96x48", "sample:marschner-lobb:48x48x48", "sample:sphere:48x48x48"}) {
        const Sample clean = sample(spec, 0.0);
        const auto range = value_range(clean.volume);
        for (double noise : {0.01, 0.05}) {
            const Sample s = sample(spec, noise, 3);
            const NoiseEstimate e = estimate_noise(s.volume, s.iso);
            INFO(spec << " noise " << noise << ": sigma " << e.sigma);
            CHECK(e.sigma == Approx(noise * (range[1] - range[0])).epsilon(0.08));
            CHECK(e.relative_noise > 0);
            CHECK(e.crossings > 100);
        }
    }
    // Marschner-Lobb is a(x, y) + b(z): the 3-D residual annihilates it exactly, up to rounding.
    const Sample ml = sample("sample:marschner-lobb:48x48x48", 0.0);
    CHECK(residual_noise_sigma(ml.volume) < 1e-6);
}

TEST_CASE("noise gain of the filters", "[auto]") {
    CHECK(noise_gain(make_filter(parse_filter("central"))) == Approx(0.5));
    // Sobel: [1/2 0 -1/2] along, [1/4 1/2 1/4] across twice: 0.5 * 0.375^2.
    CHECK(noise_gain(make_filter(parse_filter("sobel"))) == Approx(0.5 * 0.375 * 0.375));
}

TEST_CASE("auto smooths more for noisier versions of the same volume", "[auto]") {
    for (const char* spec : {"sample:torus:128x128x64", "sample:marschner-lobb:64x64x64"}) {
        double last_gain = INFINITY, first_gain = 0;
        for (double noise : {0.0, 0.01, 0.05}) {
            const Sample s = sample(spec, noise, 5);
            const AutoFilterChoice c = choose_filter(s.volume, s.iso);
            const double gain = noise_gain(make_filter(c.spec));
            INFO(spec << " noise " << noise << ": " << c.name << " (noise gain " << gain << ")\n" << c.reason);
            CHECK(gain <= last_gain);
            if (noise == 0) first_gain = gain;
            if (noise == 0.05) CHECK(gain < 0.5 * first_gain);
            CHECK_FALSE(c.reason.empty());
            last_gain = gain;
        }
    }
}

TEST_CASE("auto beats fixed choices on held-out cases", "[auto]") {
    // Sizes, seed and noise levels none of which the model was calibrated on.
    const char* fixed = "central,sobel,zucker-hummel,farid5,goss:4:7,goss:8:9,goss:16:7,goss:4:7+s0.8,goss:16:7+s1.2";
    std::map<std::string, double> sum;
    double sum_auto = 0;
    int n = 0;
    for (const char* spec : {"sample:torus:96x96x48", "sample:marschner-lobb:56x56x56"})
        for (double noise : {0.0, 0.015, 0.04}) {
            const Sample s = sample(spec, noise, 11);
            const AutoFilterChoice c = choose_filter(s.volume, s.iso);
            const auto e = mean_errors(s, (std::string(fixed) + "," + c.name).c_str());
            for (const auto& name : parse_filter_list(fixed)) sum[filter_name(name)] += e.at(filter_name(name));
            sum_auto += e.at(c.name);
            ++n;
        }
    for (const auto& [name, total] : sum) {
        INFO(name << " averages " << total / n << " deg, auto " << sum_auto / n);
        CHECK(sum_auto < total);
    }
}
