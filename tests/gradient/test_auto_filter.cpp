// The filter benchmark's measured order on the samples, the noise estimate against the noise the
// samples were given, and `--gradient auto`: it smooths more for noisier versions of one volume,
// estimates errors that match the measured ones, and decides the same for any thread count.
#include <catch2/catch.hpp>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "isokit/gradient/auto_filter.hpp"
#include "isokit/gradient/filter_risk.hpp"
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

// Each filter's estimated (by `--gradient auto`) and measured mean normal error, degrees, on a
// volume whose gradient is known.
std::map<std::string, std::pair<double, double>> estimated_and_measured(const Volume& v, double iso,
                                                                        const char* filters,
                                                                        const GradientFunction& truth) {
    const AutoFilterChoice c = choose_filter(v, iso);
    FilterBenchmarkOptions o;
    o.repeat = 1;
    const FilterBenchmark b = benchmark_filters(v, iso, parse_filter_list(filters), truth, o);
    std::map<std::string, std::pair<double, double>> out;
    for (const auto& r : b.rows) {
        REQUIRE(r.error);
        const auto it =
            std::find_if(c.ranking.begin(), c.ranking.end(), [&](const auto& q) { return q.name == r.name; });
        REQUIRE(it != c.ranking.end());
        out[r.name] = {it->predicted_error, r.error->mean};
    }
    return out;
}

// The measured mean normal error of one filter on a volume whose gradient is known.
// An f32 cube of `size` voxels holding a plane through its centre, slope 1 along the unit normal n,
// with Gaussian noise of sigma drawn from `seed`.
Volume noisy_tilted_plane(std::size_t size, const Vec3& n, double sigma, std::uint64_t seed) {
    Volume v = make_volume({size, size, size}, VoxelType::f32, "noisy tilted plane");
    auto& data = std::get<std::vector<float>>(v.voxels);
    const double c = double(size / 2);
    for (std::size_t k = 0; k < size; ++k)
        for (std::size_t j = 0; j < size; ++j)
            for (std::size_t i = 0; i < size; ++i) {
                const Vec3 p{double(i) - c, double(j) - c, double(k) - c};
                data[v.index(i, j, k)] = float(dot(n, p) + sigma * gaussian_deviate(seed, v.index(i, j, k)));
            }
    return v;
}

double measured_error(const Volume& v, double iso, const std::string& filter, const GradientFunction& truth) {
    FilterBenchmarkOptions o;
    o.repeat = 1;
    const FilterBenchmark b = benchmark_filters(v, iso, parse_filter_list(filter), truth, o);
    REQUIRE(b.rows.size() == 1);
    REQUIRE(b.rows[0].error);
    return b.rows[0].error->mean;
}

// A wavy height field z = 12 + 3 sin(x / 8) cos(y / 10) + 0.04 x, stored as u8 with no noise:
// rounding alone errs, and on so smooth a field not as white noise would.
struct HeightField {
    Volume volume;
    GradientFunction gradient;
};
// z = 12 + a sin(x / wx) cos(y / wy) + 0.04 x as the level set 0 of height - z, rounded to u8.
HeightField rounded_height_field(double a = 3, double wx = 8, double wy = 10) {
    const Dims d{56, 56, 40};
    const Vec3 spacing{1, 1, 0.8};
    auto f = [=](const Vec3& p) { return 12 + a * std::sin(p[0] / wx) * std::cos(p[1] / wy) + 0.04 * p[0] - p[2]; };
    HeightField h{make_volume(d, VoxelType::u8, "rounded height field"), [=](const Vec3& p) {
                      return Vec3{a / wx * std::cos(p[0] / wx) * std::cos(p[1] / wy) + 0.04,
                                  -a / wy * std::sin(p[0] / wx) * std::sin(p[1] / wy), -1.0};
                  }};
    h.volume.spacing = spacing;
    double lo = INFINITY, hi = -INFINITY;
    std::vector<double> values(h.volume.voxel_count());
    for (std::size_t k = 0; k < d[2]; ++k)
        for (std::size_t j = 0; j < d[1]; ++j)
            for (std::size_t i = 0; i < d[0]; ++i) {
                const double x = f(h.volume.position(double(i), double(j), double(k)));
                values[h.volume.index(i, j, k)] = x;
                lo = std::min(lo, x), hi = std::max(hi, x);
            }
    h.volume.scale = (hi - lo) / 255, h.volume.offset = lo;
    auto& data = std::get<std::vector<std::uint8_t>>(h.volume.voxels);
    for (std::size_t n = 0; n < values.size(); ++n)
        data[n] = std::uint8_t(std::round((values[n] - lo) / h.volume.scale));
    return h;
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

TEST_CASE("auto weighs every family and ranks them by the estimate", "[auto]") {
    const auto candidates = auto_filter_candidates();
    std::map<FilterKind, int> kinds;
    bool smoothed = false;
    for (const auto& c : candidates) {
        ++kinds[c.kind];
        smoothed = smoothed || c.cross_sigma >= 2.0;
        CHECK_NOTHROW(make_filter(c));
    }
    CHECK(kinds.size() == 6);  // central, goss, sobel, zucker-hummel, farid5, farid7
    CHECK(smoothed);
    const Sample s = sample("sample:torus:96x96x48", 0.02, 3);
    const AutoFilterChoice c = choose_filter(s.volume, s.iso);
    REQUIRE(c.ranking.size() == candidates.size());
    CHECK(c.ranking.front().name == c.name);
    for (std::size_t i = 1; i < c.ranking.size(); ++i)
        CHECK(c.ranking[i - 1].predicted_error <= c.ranking[i].predicted_error);
    CHECK(c.vertices == kAutoFilterVertices);
    const auto clean = value_range(sample("sample:torus:96x96x48", 0.0).volume);
    CHECK(c.sigma == Approx(0.02 * (clean[1] - clean[0])).epsilon(0.1));  // --noise is of the clean range
}

TEST_CASE("auto's choice does not depend on the thread count", "[auto]") {
    // Marschner-Lobb, and a noisy torus on anisotropic voxels, where the sigma refit and the
    // direction passes both come into play.
    Sample torus = sample("sample:torus:96x96x48", 0.03, 9);
    torus.volume.spacing = {0.8, 1.0, 1.5};
    const Sample ml = sample("sample:marschner-lobb:48x48x48", 0.02, 9);
    // And a clean rounded height field, where the rounding bootstrap runs.
    const HeightField rounded = rounded_height_field();
    const std::pair<const Volume*, double> volumes[] = {
        {&ml.volume, ml.iso}, {&torus.volume, torus.iso}, {&rounded.volume, 0.0}};
    for (const auto& [volume, iso] : volumes) {
        auto run = [&, volume = volume, iso = iso](int threads) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
            return choose_filter(*volume, iso);
        };
        const AutoFilterChoice one = run(1), two = run(2), four = run(4);
        CHECK(one.name == two.name);
        CHECK(one.name == four.name);
        CHECK(one.sigma == two.sigma);  // bit for bit
        CHECK(one.sigma == four.sigma);
        CHECK(one.surface_slope == four.surface_slope);
        REQUIRE(one.ranking.size() == two.ranking.size());
        REQUIRE(one.ranking.size() == four.ranking.size());
        for (std::size_t i = 0; i < one.ranking.size(); ++i) {
            CHECK(one.ranking[i].name == two.ranking[i].name);
            CHECK(one.ranking[i].name == four.ranking[i].name);
            CHECK(one.ranking[i].predicted_error == two.ranking[i].predicted_error);
            CHECK(one.ranking[i].predicted_error == four.ranking[i].predicted_error);
            CHECK(one.ranking[i].bias_error == four.ranking[i].bias_error);
            CHECK(one.ranking[i].noise_error == four.ranking[i].noise_error);
        }
    }
}

TEST_CASE("the risk estimate matches the measured error of noise-dominated filters", "[auto]") {
    // On a noisy sphere the error is almost all noise, whose share the estimate knows exactly.
    const Sample s = sample("sample:sphere:64x64x64", 0.02, 4);
    const AutoFilterChoice c = choose_filter(s.volume, s.iso);
    const auto measured = mean_errors(s, "central,sobel,farid7,goss:4:7+s1.2");
    for (const auto& [spec, error] : measured) {
        const std::string name = spec;  // a structured binding cannot be captured by clang 14
        const auto it = std::find_if(c.ranking.begin(), c.ranking.end(), [&](const auto& r) { return r.name == name; });
        REQUIRE(it != c.ranking.end());
        INFO(name << ": estimated " << it->predicted_error << " deg, measured " << error);
        CHECK(it->predicted_error == Approx(error).epsilon(0.3));
    }
}

TEST_CASE("the risk estimate counts the noise a vertex's selection adds along its edge", "[auto]") {
    // At relative noise above 1 a vertex exists where noise carried the edge's two values across
    // iso, so their difference is noisier there than anywhere else (1.4x along the edge for an
    // unsmoothed derivative). Without that share every filter's error was estimated about twice
    // too high (farid7 14.7 deg against 7.0 measured on this sphere), most of it read as bias.
    const Sample s = sample("sample:sphere:80x80x80", 0.03, 7);
    const AutoFilterChoice c = choose_filter(s.volume, s.iso);
    CHECK(c.relative_noise > 1);
    const auto measured = mean_errors(s, "central,zucker-hummel,farid7,goss:4:5+s0.8");
    for (const auto& [spec, error] : measured) {
        const std::string name = spec;  // a structured binding cannot be captured by clang 14
        const auto it = std::find_if(c.ranking.begin(), c.ranking.end(), [&](const auto& r) { return r.name == name; });
        REQUIRE(it != c.ranking.end());
        INFO(name << ": estimated " << it->predicted_error << " deg (bias " << it->bias_error << "), measured "
                  << error);
        CHECK(it->predicted_error == Approx(error).epsilon(0.2));
        CHECK(it->bias_error < 0.5 * it->noise_error);  // a sphere's normals carry almost no bias
    }
}

TEST_CASE("the selection term's slope is read beside the edge, where the crossing selects nothing", "[auto]") {
    // The ramp's selection term needs the clean field's slope along the edge. The slopes that read
    // the edge's own two voxels see it steepened by the very selection the term models: at relative
    // noise 1.3 the term came out 0.27 on average against the clean slope's 0.45, the differences'
    // noise along the edge ran 1.24x the model, and the refit took the noise level to 1.13-1.14
    // sigma^2 to make up for it. Read on the grid lines beside the edge, the model holds, and the
    // refitted level stays within 5 % of the residual estimate's sigma^2.
    for (const std::uint64_t seed : {7, 404}) {
        const Sample s = sample("sample:sphere:80x80x80", 0.03, seed);
        const double sigma = residual_noise_sigma(s.volume, kAutoFilterResidualSamples);  // as auto's choice
        std::vector<GradientFilter> filters;
        for (const FilterSpec& f : auto_filter_candidates()) filters.push_back(make_filter(f));
        const std::vector<SurfaceVertex> vertices = sample_surface_vertices(s.volume, s.iso, kAutoFilterVertices);
        const RiskEstimate r = estimate_filter_risks(s.volume, s.iso, vertices, filters, sigma, sigma, 0.0);
        REQUIRE(r.relative_noise > 1);
        const double level = (r.sigma * r.sigma) / (sigma * sigma);
        INFO("seed " << seed << ": refitted level " << level << " sigma^2");
        CHECK(level == Approx(1.0).epsilon(0.05));
    }
}

TEST_CASE("an excess within its standard error is not read as bias", "[auto]") {
    // The same sphere with another noise draw. Where noise moves the surface by more than a voxel,
    // the standard error of a candidate's mean excess over the level (its energy less the level
    // setter's) is as large as a smoother's whole noise variance. On this draw Farid7's excess was
    // 0.7 standard errors and read as 8.6 deg of bias (its noise share 7.6, measured 7.0 in all),
    // and auto took central+s2 (8.1 measured). Shrunk by its standard error, the excess is gone.
    const Sample s = sample("sample:sphere:80x80x80", 0.03, 404);
    const AutoFilterChoice c = choose_filter(s.volume, s.iso);
    CHECK(c.relative_noise > 1);
    const auto it = std::find_if(c.ranking.begin(), c.ranking.end(), [](const auto& r) { return r.name == "farid7"; });
    REQUIRE(it != c.ranking.end());
    INFO("farid7: estimated " << it->predicted_error << " deg (bias " << it->bias_error << ", noise " << it->noise_error
                              << "); auto picks " << c.name);
    CHECK(it->bias_error < 0.5 * it->noise_error);
    const auto measured = mean_errors(s, ("farid7," + c.name).c_str());
    CHECK(measured.at(c.name) < 1.1 * measured.at("farid7"));
}

TEST_CASE("with white noise the faces' own noise level keeps invented bias off the estimates", "[auto]") {
    // A noisy tilted plane meets every face: no filter has a bias worth a degree inside, and near
    // the faces the reference reads the volume continued by odd reflection, whose noise the white
    // model of a box inside the volume understated (1.44x on the vertices whose edge lies in a
    // face). With one noise level
    // for all vertices that excess read as 10-11 deg of bias on each of these smoothers at
    // relative noise 1 (the plane of evaluate_auto_filter sweep, whose draws are seeds 1-3; this
    // is another), and each was estimated at 1.8-2.2x its measured error (farid7 14.4 deg against
    // 6.5). Each face group now raises its own level.
    // Each candidate's own misfit there (its clamped reads and the reference's continued ones
    // share voxels differently) is now modelled by folding the weights (the next test); here
    // central+s2 reads 1.31x its measured error (bias 2.7 deg, 4.7 unfolded), farid7 1.19x and
    // farid5 1.22x.
    const Vec3 n = normalized_or_zero(Vec3{0.48, 0.6, 0.64});
    const Volume v = noisy_tilted_plane(72, n, 1.0, 11);
    const AutoFilterChoice c = choose_filter(v, 0.0);
    CHECK(c.relative_noise == Approx(1.0).epsilon(0.15));
    const auto errors = estimated_and_measured(v, 0.0, "farid7,farid5,central+s2", [&](const Vec3&) { return n; });
    for (const auto& [name, e] : errors) {
        const std::string spec = name;  // a structured binding cannot be captured by clang 14
        const auto it = std::find_if(c.ranking.begin(), c.ranking.end(), [&](const auto& q) { return q.name == spec; });
        INFO(name << ": estimated " << e.first << " deg (bias " << it->bias_error << "), measured " << e.second);
        CHECK(e.first < 1.5 * e.second);
        CHECK(e.first > 0.8 * e.second);
        CHECK(it->bias_error < it->noise_error);
    }
    CHECK(errors.at("farid7").first == Approx(errors.at("farid7").second).epsilon(0.3));
    CHECK(measured_error(v, 0.0, c.ranking[0].name, [&](const Vec3&) { return n; }) <
          1.1 * std::min({errors.at("farid7").second, errors.at("farid5").second, errors.at("central+s2").second}));
}

TEST_CASE("where the surface meets the faces the noise model reads past them as the filters do", "[auto]") {
    // A noisy tilted plane in a 24^3 volume: nearly every filter's box there reads past a face,
    // where the filters read the volume clamped and the reference continued by odd reflection.
    // No filter has a bias worth a degree on a plane, so each estimate must be about its noise
    // share, and that share the noise of the weights as they fall on the voxels read. With the
    // weights unfolded (the white model of a box inside the volume), the reference's excess noise
    // at the faces read as bias on every filter: 6.6-9.2 deg, and the smoothers were estimated at
    // 1.9-2.0x their measured errors (farid7 9.78 deg against 5.18). What is left: the sharp
    // filters' noise share reads 1.2-1.3x their measured error here (central 26.3 deg against
    // 21.6), far less than it separates them from the smoothers.
    const Vec3 n = normalized_or_zero(Vec3{0.48, 0.6, 0.64});
    const Volume v = noisy_tilted_plane(24, n, 0.5, 13);
    const AutoFilterChoice c = choose_filter(v, 0.0);
    const auto errors = estimated_and_measured(v, 0.0, "central,sobel,zucker-hummel,farid5,farid7,central+s2",
                                               [&](const Vec3&) { return n; });
    for (const auto& [name, e] : errors) {
        const std::string spec = name;  // a structured binding cannot be captured by clang 14
        const auto it = std::find_if(c.ranking.begin(), c.ranking.end(), [&](const auto& q) { return q.name == spec; });
        INFO(name << ": estimated " << e.first << " deg (bias " << it->bias_error << ", noise " << it->noise_error
                  << "), measured " << e.second);
        CHECK(e.first < 1.4 * e.second);
        CHECK(e.first > 0.8 * e.second);
        CHECK(it->bias_error < 0.5 * it->noise_error);
    }
    for (const char* smoother : {"farid5", "farid7", "central+s2"})
        CHECK(errors.at(smoother).first == Approx(errors.at(smoother).second).epsilon(0.25));
}

TEST_CASE("on a rounded tilted plane the estimates match the measured errors", "[auto]") {
    // A tilted plane stored as u8: inside the volume every filter is exact on the ramp and only the
    // rounding errs; where a filter reaches past a face it reads the face voxel repeated and is
    // biased. Rounding is not white noise (it depends on the value alone), yet the refitted noise
    // variance must keep every estimate near the measured error. Refitting it on the vertices far
    // from the faces only, tried for the rounded height field, broke this: central+s1.2 came out
    // at 2.4x its measured error.
    const Vec3 g{0.3, 0.5, 0.8};
    Volume v = make_volume({40, 40, 40}, VoxelType::u8, "rounded tilted plane");
    const double top = g[0] * 39 + g[1] * 39 + g[2] * 39;
    v.scale = top / 255, v.offset = 0;
    auto& data = std::get<std::vector<std::uint8_t>>(v.voxels);
    for (std::size_t k = 0; k < 40; ++k)
        for (std::size_t j = 0; j < 40; ++j)
            for (std::size_t i = 0; i < 40; ++i)
                data[v.index(i, j, k)] =
                    std::uint8_t(std::round((g[0] * double(i) + g[1] * double(j) + g[2] * double(k)) / v.scale));
    const auto errors = estimated_and_measured(v, 31.3, "central,sobel,farid7,goss:4:7,goss:8:11,central+s1.2",
                                               [&](const Vec3&) { return g; });
    for (const auto& [name, e] : errors) {
        INFO(name << ": estimated " << e.first << " deg, measured " << e.second);
        CHECK(e.first == Approx(e.second).epsilon(0.3));
    }
}

TEST_CASE("on rounded clean data the noise gains come from a bootstrap of the rounding", "[auto]") {
    // On a smooth field rounded to u8 without noise, the rounding error is a sawtooth of the value
    // and aliases to the frequencies the slope sets: a sharp filter's noise is not the sigma^2 |w|^2
    // of white noise, and the smoothers' differences from the reference would read as bias (before
    // the bootstrap auto took goss:16:9+s0.8 on such a field, 2.8x the best filter's error). The
    // bootstrap must run here, move the factors off 1, and bring every estimate within 40 % of the
    // measured error (white noise put sobel at 1.58x, farid5 1.46x; the bootstrap 1.36x and 1.30x)
    // and auto's pick within 10 % of the best of them.
    const HeightField h = rounded_height_field();
    const std::vector<SurfaceVertex> vertices = sample_surface_vertices(h.volume, 0.0, kAutoFilterVertices);
    const char* names = "central,sobel,farid5,farid7,goss:8:9,central+s1.2,central+s2";
    std::vector<GradientFilter> filters;
    for (const FilterSpec& s : parse_filter_list(names)) filters.push_back(make_filter(s));
    const double step = h.volume.scale, floor = step / std::sqrt(12.0);
    const RiskEstimate r = estimate_filter_risks(h.volume, 0.0, vertices, filters, floor, 0.5 * floor, step);
    CHECK(r.rounding_draws > 400);  // of 500: nearly every shifted edge still crosses
    CHECK(r.risks[3].noise_factor != 1.0);
    // Noise beyond the rounding that dithers it (sigma_low above a step) turns the bootstrap off.
    const RiskEstimate white = estimate_filter_risks(h.volume, 0.0, vertices, filters, 2 * step, 2 * step, step);
    CHECK(white.rounding_draws == 0);
    CHECK(white.risks[3].noise_factor == 1.0);

    const auto errors = estimated_and_measured(h.volume, 0.0, names, h.gradient);
    double best = INFINITY;
    for (const auto& [name, e] : errors) {
        INFO(name << ": estimated " << e.first << " deg, measured " << e.second);
        CHECK(e.first == Approx(e.second).epsilon(0.4));
        best = std::min(best, e.second);
    }
    const AutoFilterChoice c = choose_filter(h.volume, 0.0);
    INFO(c.reason);
    const double picked = measured_error(h.volume, 0.0, c.name, h.gradient);
    CHECK(picked <= 1.1 * best);
}

TEST_CASE("on rounded clean data the smoothers' biases survive the noise subtraction", "[auto]") {
    // Shorter waves than the bootstrap test's field, rounded to u8 with no noise: the smoothers are
    // biased (central+s2 1.8 deg, against 1.0 for central+s1.2), but their squared biases are a tenth
    // of the reference's rounding noise, which a noise level known to 15 % subtracts away. Without
    // the bias floor central+s2 was estimated at 0.99 deg, and auto took it (1.73x the best); the
    // floor, measured on the data smoothed, must hold a real share of both heavy smoothers'
    // estimates and bring them within 15 % of the measured error.
    const HeightField h = rounded_height_field(2.5, 4.5, 5.5);
    const char* names = "central,farid5,farid7,central+s1.2,central+s2,goss:16:5+s2,goss:8:9+s1.6";
    const auto errors = estimated_and_measured(h.volume, 0.0, names, h.gradient);
    const AutoFilterChoice c = choose_filter(h.volume, 0.0);
    REQUIRE(c.rounding_draws > 0);
    double best = INFINITY;
    for (const auto& [name, e] : errors) {
        const std::string n = name;  // a structured binding cannot be captured by clang 14
        const auto it = std::find_if(c.ranking.begin(), c.ranking.end(), [&](const auto& r) { return r.name == n; });
        REQUIRE(it != c.ranking.end());
        INFO(n << ": estimated " << e.first << " deg (bias " << it->bias_error << ", noise " << it->noise_error
               << ", floor " << it->floor_error << "), measured " << e.second);
        CHECK(e.first == Approx(e.second).epsilon(0.4));
        if (n == "central+s2" || n == "goss:16:5+s2") {
            CHECK(it->floor_error > 0.3);
            CHECK(e.first == Approx(e.second).epsilon(0.15));
        }
        best = std::min(best, e.second);
    }
    INFO(c.reason);
    CHECK(measured_error(h.volume, 0.0, c.name, h.gradient) <= 1.1 * best);
}

TEST_CASE("the rounding bootstrap stays finite on masks, tiny volumes and iso on a level", "[auto]") {
    auto finite = [](const AutoFilterChoice& c) {
        bool ok = std::isfinite(c.predicted_error) && !c.ranking.empty();
        for (const auto& r : c.ranking)
            ok = ok && std::isfinite(r.predicted_error) && std::isfinite(r.noise_factor) && r.noise_factor > 0;
        return ok;
    };
    // A binary mask (0 / 255): the smoothed field crosses iso within a voxel of the mask's edge.
    Volume mask = make_volume({24, 24, 24}, VoxelType::u8, "mask");
    auto& m = std::get<std::vector<std::uint8_t>>(mask.voxels);
    for (std::size_t k = 0; k < 24; ++k)
        for (std::size_t j = 0; j < 24; ++j)
            for (std::size_t i = 0; i < 24; ++i) {
                const double r2 = (i - 11.5) * (i - 11.5) + (j - 11.5) * (j - 11.5) + (k - 11.5) * (k - 11.5);
                m[mask.index(i, j, k)] = r2 < 64 ? 255 : 0;
            }
    const AutoFilterChoice a = choose_filter(mask, 127.5);
    INFO(a.reason);
    CHECK(finite(a));
    CHECK(a.rounding_draws > 0);
    // Two voxels a side: every read is clamped, and the 2 draws' errors are exactly 0, which
    // would zero every noise gain; under 100 draws the white model stays.
    Volume tiny = make_volume({2, 2, 2}, VoxelType::u8, "tiny");
    auto& t = std::get<std::vector<std::uint8_t>>(tiny.voxels);
    for (std::size_t n = 0; n < t.size(); ++n) t[n] = std::uint8_t(n & 1 ? 200 : 10);
    const AutoFilterChoice b = choose_filter(tiny, 100.0);
    INFO(b.reason);
    CHECK(finite(b));
    CHECK(b.rounding_draws == 0);
    for (const auto& q : b.ranking) CHECK(q.noise_factor == 1.0);
    // Iso exactly on a value level of a rounded ramp: the shifted edges' crossings (value >= iso
    // inside) are kept or not as the data's were, never divided by zero.
    Volume ramp = make_volume({16, 16, 16}, VoxelType::u8, "ramp");
    auto& r = std::get<std::vector<std::uint8_t>>(ramp.voxels);
    for (std::size_t k = 0; k < 16; ++k)
        for (std::size_t j = 0; j < 16; ++j)
            for (std::size_t i = 0; i < 16; ++i) r[ramp.index(i, j, k)] = std::uint8_t(3 * i + 2 * j + k);
    const AutoFilterChoice c = choose_filter(ramp, 40.0);
    INFO(c.reason);
    CHECK(finite(c));
    CHECK(c.rounding_draws > 0);
}

TEST_CASE("auto on clear-cut cases: sharp for clean detail, smooth for heavy noise", "[auto]") {
    // Clean torus: the waves reward a sharp filter; no cross smoothing, near the best measured.
    const Sample clean = sample("sample:torus:128x128x64", 0.0);
    const AutoFilterChoice a = choose_filter(clean.volume, clean.iso);
    INFO(a.reason);
    CHECK(a.spec.cross_sigma == 0);
    CHECK(a.spec.kind == FilterKind::goss);
    const auto ea = mean_errors(clean, ("central,sobel,farid7,goss:4:7,goss:8:9,goss:8:11," + a.name).c_str());
    double best = INFINITY;
    for (const auto& [name, e] : ea) best = std::min(best, e);
    CHECK(ea.at(a.name) <= 1.1 * best);
    // Sphere at 5 %: noise moves the surface by ~2 voxels; only heavy smoothing helps.
    const Sample noisy = sample("sample:sphere:64x64x64", 0.05, 2);
    const AutoFilterChoice b = choose_filter(noisy.volume, noisy.iso);
    INFO(b.reason);
    CHECK(noise_gain(make_filter(b.spec)) < 0.02 * noise_gain(make_filter(parse_filter("central"))));
    const auto eb = mean_errors(noisy, ("central,sobel,farid5,farid7,goss:16:5+s1.6,goss:8:7+s2," + b.name).c_str());
    best = INFINITY;
    for (const auto& [name, e] : eb) best = std::min(best, e);
    CHECK(eb.at(b.name) <= 1.1 * best);
}

TEST_CASE("the risk estimate sees what clamping at the faces costs each filter", "[auto]") {
    // A tilted plane through the whole box: every filter is exact on a ramp inside the volume, so
    // each one's whole error is where it reaches past a face and reads the face voxel repeated.
    // The reference reads the ramp continued (odd reflection is exact on a ramp), so the estimate
    // must match those errors. It does so to a few percent only if it keeps each vertex's own bias
    // (on clean data nothing blurs it: spread evenly over a group, the bias of the few vertices
    // that reach past a face would count for far more mean angle) and takes the slope there from
    // the reference (the clamped filter sees it too shallow).
    const Vec3 g{0.3, 0.5, 0.8};
    Volume v = make_volume({32, 32, 32}, VoxelType::f32, "tilted plane");
    auto& data = std::get<std::vector<float>>(v.voxels);
    for (std::size_t k = 0; k < 32; ++k)
        for (std::size_t j = 0; j < 32; ++j)
            for (std::size_t i = 0; i < 32; ++i)
                data[v.index(i, j, k)] = float(g[0] * double(i) + g[1] * double(j) + g[2] * double(k));
    // The plane crosses four faces' borders and runs near two more.
    const auto errors =
        estimated_and_measured(v, 25.3, "central,goss:4:7,goss:8:11,farid7", [&](const Vec3&) { return g; });
    for (const auto& [name, e] : errors) {
        INFO(name << ": estimated " << e.first << " deg, measured " << e.second);
        CHECK(e.second > 0.05);  // the faces cost every filter something
        CHECK(e.first == Approx(e.second).epsilon(0.05));
    }
    CHECK(errors.at("goss:8:11").first > 1.25 * errors.at("central").first);
}

TEST_CASE("rounding to the value step sets a floor under the noise", "[auto]") {
    Volume u8 = make_volume({8, 8, 8}, VoxelType::u8, "u8");
    u8.scale = 0.25;
    CHECK(rounding_sigma(u8) == Approx(0.25 / std::sqrt(12.0)));
    Volume whole = make_volume({8, 8, 8}, VoxelType::f32, "whole numbers in floats");
    auto& w = std::get<std::vector<float>>(whole.voxels);
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = float(int(i % 7) - 3);
    CHECK(rounding_sigma(whole) == Approx(1 / std::sqrt(12.0)));
    w[100] = 0.5f;  // one fraction: not rounded data
    CHECK(rounding_sigma(whole) == 0);

    // A clean ellipsoid on thick slices, stored as u8: the residual sees half the rounding error's
    // variance (the error depends on the value alone, so it is constant along the level sets), the
    // floor sees all of it. Without the floor auto took goss:2:7+s0.5 at 7x farid7's error.
    const Vec3 centre{32, 32, 40}, axes{24, 18, 32};
    auto radius = [&](const Vec3& p) {
        double r = 0;
        for (int i = 0; i < 3; ++i) r += (p[i] - centre[i]) * (p[i] - centre[i]) / (axes[i] * axes[i]);
        return std::sqrt(r);
    };
    Volume v = make_volume({64, 64, 32}, VoxelType::u8, "rounded ellipsoid");
    v.spacing = {1, 1, 2.5};
    const double lo = 1 - radius(v.position(0, 0, 0)), hi = 1;
    v.scale = (hi - lo) / 255, v.offset = lo;
    auto& u = std::get<std::vector<std::uint8_t>>(v.voxels);
    for (std::size_t k = 0; k < 32; ++k)
        for (std::size_t j = 0; j < 64; ++j)
            for (std::size_t i = 0; i < 64; ++i) {
                const double f = 1 - radius(v.position(double(i), double(j), double(k)));
                u[v.index(i, j, k)] = std::uint8_t(std::clamp(std::round((f - lo) / v.scale), 0.0, 255.0));
            }
    const AutoFilterChoice c = choose_filter(v, 0.0);
    INFO(c.reason);
    CHECK(c.rounding_sigma == Approx(v.scale / std::sqrt(12.0)));
    CHECK(c.residual_sigma < 0.9 * c.rounding_sigma);
    CHECK(c.sigma == c.rounding_sigma);
    FilterBenchmarkOptions o;
    o.repeat = 1;
    const auto specs = parse_filter_list("central,sobel,zucker-hummel,farid5,farid7,goss:4:7,goss:8:11," + c.name);
    const FilterBenchmark b = benchmark_filters(
        v, 0.0, specs,
        [&](const Vec3& p) {
            const double r = std::max(radius(p), 1e-12);
            Vec3 g;
            for (int i = 0; i < 3; ++i) g[i] = -(p[i] - centre[i]) / (axes[i] * axes[i] * r);
            return g;
        },
        o);
    std::map<std::string, double> e;
    for (const auto& r : b.rows) {
        REQUIRE(r.error);
        e[r.name] = r.error->mean;
    }
    double best = INFINITY;
    for (const auto& [name, err] : e) best = std::min(best, err);
    INFO(c.name << " " << e.at(c.name) << " deg, best " << best);
    CHECK(e.at(c.name) <= 1.1 * best);
}

TEST_CASE("the surface sample is every crossing, in order, on any shape of volume", "[auto]") {
    // Against a plain scan of every grid edge: rows that end inside, on and past 64-bit words,
    // thin and single-voxel volumes. With room for all, the sample is all of them, axis by axis in
    // memory order; with room for fewer, every n-th of that list.
    for (const Dims d : {Dims{1, 1, 1}, Dims{2, 1, 1}, Dims{3, 3, 1}, Dims{63, 2, 3}, Dims{64, 3, 2}, Dims{65, 2, 2},
                         Dims{130, 3, 4}}) {
        Volume v = make_volume(d, VoxelType::u8, "random");
        auto& u = std::get<std::vector<std::uint8_t>>(v.voxels);
        for (std::size_t n = 0; n < u.size(); ++n) u[n] = std::uint8_t((n * 2654435761u >> 13) % 200);
        const double iso = 99.5;
        std::vector<SurfaceVertex> all;
        for (int e = 0; e < 3; ++e)
            for (std::size_t k = 0; k < d[2]; ++k)
                for (std::size_t j = 0; j < d[1]; ++j)
                    for (std::size_t i = 0; i < d[0]; ++i) {
                        std::size_t c[3] = {i, j, k};
                        if (c[e] + 1 >= d[e]) continue;
                        const double a = v.value(i, j, k);
                        ++c[e];
                        const double b = v.value(c[0], c[1], c[2]);
                        if ((a >= iso) != (b >= iso)) all.push_back({i, j, k, e, (iso - a) / (b - a)});
                    }
        INFO(d[0] << "x" << d[1] << "x" << d[2] << ": " << all.size() << " crossings");
        const auto same = [](const SurfaceVertex& p, const SurfaceVertex& q) {
            return p.i == q.i && p.j == q.j && p.k == q.k && p.axis == q.axis && p.t == q.t;
        };
        const std::vector<SurfaceVertex> got = sample_surface_vertices(v, iso, all.size() + 5);
        REQUIRE(got.size() == all.size());
        for (std::size_t n = 0; n < all.size(); ++n) CHECK(same(got[n], all[n]));
        if (all.size() >= 10) {
            const std::vector<SurfaceVertex> some = sample_surface_vertices(v, iso, all.size() / 3);
            REQUIRE(some.size() == all.size() / 3);
            for (std::size_t n = 0; n < some.size(); ++n)
                CHECK(
                    same(some[n], all[static_cast<std::size_t>(double(n) * double(all.size()) / double(some.size()))]));
        }
        // The whole choice works on every one of them (no surface: the paper's filter).
        const AutoFilterChoice c = choose_filter(v, iso);
        CHECK(c.vertices == std::min(all.size(), kAutoFilterVertices));
        if (all.empty()) CHECK((c.spec.kind == FilterKind::goss && c.spec.taps == 7 && c.spec.alpha == 4));
    }
}
