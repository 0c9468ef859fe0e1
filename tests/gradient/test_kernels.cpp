// Kernel designs against the paper's printed coefficients and the extremes of alpha and M.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <numbers>
#include <vector>

#include "isokit/error.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/frequency_response.hpp"
#include "isokit/gradient/kernel.hpp"

using namespace isokit;

namespace {
void require_taps(const Kernel& k, const std::vector<double>& expected, double tol) {
    REQUIRE(k.taps.size() == expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        INFO("tap " << i << " (offset " << int(i) - k.radius() << ")");
        CHECK(k.taps[i] == Approx(expected[i]).margin(tol));
    }
}
// The kernel applied, as g(i) = sum_m h(-m) v(i + m), to the ramp v(i) = 3 + i at i = 7: an oracle
// independent of the library's ramp_slope.
double applied_to_ramp(const Kernel& k) {
    double g = 0;
    for (int m = -k.radius(); m <= k.radius(); ++m) g += k.at(-m) * (3.0 + 7 + m);
    return g;
}
}  // namespace

TEST_CASE("center difference is [1/2, 0, -1/2]") { require_taps(central_difference(), {0.5, 0, -0.5}, 0); }

TEST_CASE("Goss filter reproduces the paper's printed coefficients (M = 6)") {
    // Figure 2: plain truncation; figures 5-7: the Kaiser-windowed filters.
    SECTION("truncated, alpha = 0") {
        require_taps(goss(6, 0, false), {1.0 / 3, -0.5, 1, 0, -1, 0.5, -1.0 / 3}, 1e-12);
    }
    SECTION("alpha = 4") {
        require_taps(goss(6, 4, false), {0.1086, -0.3167, 0.8964, 0, -0.8964, 0.3167, -0.1086}, 0.5e-4);
    }
    SECTION("alpha = 8") {
        require_taps(goss(6, 8, false), {0.0276, -0.1845, 0.7888, 0, -0.7888, 0.1845, -0.0276}, 0.5e-4);
    }
    SECTION("alpha = 16") {
        require_taps(goss(6, 16, false), {0.0018, -0.0631, 0.6116, 0, -0.6116, 0.0631, -0.0018}, 0.5e-4);
    }
}

TEST_CASE("the Kaiser window taken literally (N = M + 1) does not give the printed taps") {
    // Documents why isokit uses N = M + 3: with 2n/(N-1) = n/3 the outer tap would be I0(0)/I0(4).
    const double literal_outer = std::cyl_bessel_i(0.0, 0.0) / std::cyl_bessel_i(0.0, 4.0) / 3.0;
    CHECK(std::abs(literal_outer - 0.1086) > 0.05);
    CHECK(goss_window(3, 6, 4) == Approx(0.1086 * 3).margin(2e-4));
}

TEST_CASE("normalised kernels give the exact slope of a linear ramp") {
    for (int M = 2; M <= 64; M += 2)
        for (double alpha : {0.0, 1.0, 4.0, 8.0, 16.0, 100.0}) {
            if (M % 4 == 0 && alpha == 0) continue;  // no ramp response at all: refused, tested below
            INFO("M = " << M << ", alpha = " << alpha);
            CHECK(applied_to_ramp(goss(M, alpha)) == Approx(1.0).epsilon(1e-12));
        }
    for (const char* name : {"central", "sobel", "farid5", "farid7", "goss", "goss:0:3", "goss:16:65"}) {
        INFO(name);
        const GradientFilter f = make_filter(parse_filter(name));
        CHECK(applied_to_ramp(f.derivative) == Approx(1.0).epsilon(1e-12));
        double sum = 0;
        for (double t : f.smoothing.taps) sum += t;
        CHECK(sum == Approx(1.0).epsilon(1e-12));
    }
}

TEST_CASE("Goss taps are finite, odd-symmetric and normalised for every alpha, up to DBL_MAX") {
    const std::vector<double> alphas{0.0, 1e-300, 1e-10, 0.5, 4,   100,  699,   700,   701,    712,
                                     713, 714,    1e3,   1e4, 1e5, 1e10, 1e100, 1e300, DBL_MAX};
    for (int M : {2, 4, 6, 8, 16, 32, 64})
        for (double alpha : alphas) {
            INFO("M = " << M << ", alpha = " << alpha);
            for (bool normalized : {false, true}) {
                if (normalized && M % 4 == 0 && alpha < 1) {
                    // (M/2 even) the truncation cancels its own ramp response; refused, not blown up.
                    const Kernel raw = goss(M, alpha, false);
                    double slope = 0, weight = 0;
                    for (int n = -M / 2; n <= M / 2; ++n) slope -= raw.at(n) * n, weight += std::abs(raw.at(n));
                    if (std::abs(slope) <= 1e-3 * weight) {
                        CHECK_THROWS_WITH(goss(M, alpha, true), Catch::Contains("raw (unnormalised) taps"));
                        continue;
                    }
                }
                const Kernel k = goss(M, alpha, normalized);
                REQUIRE(k.taps.size() == static_cast<std::size_t>(M + 1));
                for (int n = 0; n <= M / 2; ++n) {
                    REQUIRE(std::isfinite(k.at(n)));
                    CHECK(k.at(n) == -k.at(-n));
                }
                if (normalized) CHECK(applied_to_ramp(k) == Approx(1.0).epsilon(1e-12));
            }
        }
}

TEST_CASE("as alpha grows the normalised Goss kernel converges to the center difference") {
    double previous = 1e9;
    for (double alpha : {16.0, 100.0, 1e3, 1e5, 1e300}) {
        const Kernel k = goss(6, alpha);
        double dist = 0;
        for (int n = -3; n <= 3; ++n) {
            const double cd = n == -1 ? 0.5 : n == 1 ? -0.5 : 0.0;
            dist = std::max(dist, std::abs(k.at(n) - cd));
        }
        INFO("alpha = " << alpha << ": max distance to center difference " << dist);
        CHECK(dist <= previous);
        previous = dist;
        if (alpha >= 1e3) CHECK(dist < 1e-6);
    }
    require_taps(
        goss(64, 1e300),
        [] {
            std::vector<double> t(65, 0.0);
            t[31] = 0.5;
            t[33] = -0.5;
            return t;
        }(),
        0);
}

TEST_CASE("log I0 is finite and accurate across the overflow point of I0") {
    for (double x : {0.0, 1e-8, 0.5, 3.0, 50.0, 300.0, 699.0})
        CHECK(log_bessel_i0(x) == Approx(std::log(std::cyl_bessel_i(0.0, x))).epsilon(1e-13));
    // Both branches agree where they meet.
    CHECK(log_bessel_i0(700.0) == Approx(std::log(std::cyl_bessel_i(0.0, 700.0))).epsilon(1e-13));
    CHECK(std::isfinite(log_bessel_i0(713.0)));
    CHECK(std::isfinite(log_bessel_i0(DBL_MAX)));
    CHECK_THROWS_AS(log_bessel_i0(-1.0), Error);
}

TEST_CASE("I0 by its series matches the library's Bessel function below 30") {
    for (double x : {0.0, 1e-8, 0.5, 3.0, 9.0, 17.5, 29.9})
        CHECK(bessel_i0(x) == Approx(std::cyl_bessel_i(0.0, x)).epsilon(1e-14));
    CHECK_THROWS_AS(bessel_i0(30.0), Error);
    CHECK_THROWS_AS(bessel_i0(-1e-9), Error);
}

TEST_CASE("frequency response of the center difference is |sin(2 pi f)|") {
    const auto r = frequency_response(central_difference(), 64);
    REQUIRE(r.size() == 65);
    CHECK(r.front().frequency == 0);
    CHECK(r.back().frequency == Approx(0.5));
    for (const auto& s : r) {
        CHECK(s.magnitude == Approx(std::abs(std::sin(2 * std::numbers::pi * s.frequency))).margin(1e-12));
        CHECK(s.ideal == Approx(2 * std::numbers::pi * s.frequency));
    }
}

TEST_CASE("higher alpha lowers the high-frequency response toward the center difference") {
    // The paper's figure 4 (its taps as printed): from 0.25 cycles/sample up to near Nyquist,
    // alpha = 4 > 8 > 16 > center difference. (Below 0.25, alpha = 8 briefly exceeds alpha = 4: the
    // last of the truncation ripple that alpha = 4 has not quite smoothed out.)
    const auto cd = frequency_response(central_difference(), 20);
    const auto g4 = frequency_response(goss(6, 4, false), 20);
    const auto g8 = frequency_response(goss(6, 8, false), 20);
    const auto g16 = frequency_response(goss(6, 16, false), 20);
    for (int s = 10; s <= 19; ++s) {
        INFO("f = " << cd[s].frequency);
        CHECK(g4[s].magnitude > g8[s].magnitude);
        CHECK(g8[s].magnitude > g16[s].magnitude);
        CHECK(g16[s].magnitude > cd[s].magnitude);
    }
    // Normalised (the default): at 0.4 cycles/sample (0.8 of Nyquist) alpha = 4 keeps over twice the
    // center difference's response, and it follows the ideal derivative at low frequencies.
    const auto n4 = frequency_response(goss(6, 4), 20);
    CHECK(n4[16].magnitude > 2 * cd[16].magnitude);
    CHECK(n4[1].magnitude == Approx(n4[1].ideal).epsilon(0.05));
    CHECK(n4[0].magnitude == Approx(0).margin(1e-15));
}

TEST_CASE("filter names parse and bad parameters are refused") {
    const FilterSpec g = parse_filter("goss:8:9");
    CHECK(g.kind == FilterKind::goss);
    CHECK(g.alpha == 8);
    CHECK(g.taps == 9);
    CHECK(filter_name(g) == "goss:8:9");
    CHECK(parse_filter("goss:4").taps == 7);
    CHECK(parse_filter("zucker-hummel").kind == FilterKind::zucker_hummel);
    CHECK(parse_filter("goss:4:7+s0.8").cross_sigma == Approx(0.8));
    for (const char* bad : {"", "gauss", "goss:-1", "goss:nan", "goss:inf", "goss:4:8", "goss:4:1", "goss:4:-7",
                            "central:3", "goss:4:7:9", "goss:x", "goss:4:7+s-1", "zucker-hummel+s1"}) {
        INFO(bad);
        CHECK_THROWS_AS(parse_filter(bad), Error);
    }
    CHECK_THROWS_WITH(goss(5, 4), Catch::Contains("tap count must be odd"));
    CHECK_THROWS_WITH(goss(6, -1), Catch::Contains("alpha must be finite and >= 0"));
    CHECK_THROWS_WITH(goss(6, std::nan("")), Catch::Contains("alpha must be finite and >= 0"));
}

TEST_CASE("filter lists: items in order, an empty item or list refused with its position") {
    const auto specs = parse_filter_list("central,goss:4:9,zucker-hummel");
    REQUIRE(specs.size() == 3);
    CHECK(filter_name(specs[1]) == "goss:4:9");
    CHECK(specs[2].kind == FilterKind::zucker_hummel);
    CHECK(split_filter_list("auto,central") == std::vector<std::string>{"auto", "central"});
    CHECK_THROWS_WITH(parse_filter_list("central,,goss:4"), "filter list 'central,,goss:4': item 2 is empty");
    CHECK_THROWS_WITH(split_filter_list("central,"), Catch::Contains("item 2 is empty"));
    CHECK_THROWS_WITH(split_filter_list(""), "the filter list is empty");
    CHECK_THROWS_WITH(parse_filter_list("central,nonsense"), Catch::Contains("unknown filter 'nonsense'"));
}

TEST_CASE("derivative_kernel: a stencil seen along one axis, with the ramp slope of the filter") {
    // Zucker-Hummel: the 3x3x3 stencil summed over y and z is a center difference, slope 1.
    const Kernel zh = derivative_kernel(make_filter(parse_filter("zucker-hummel")));
    require_taps(zh, {0.5, 0, -0.5}, 1e-12);
    CHECK(ramp_slope(zh) == Approx(1.0).epsilon(1e-12));
    // A separable filter's own derivative taps; raw Goss taps keep the paper's slope.
    const GradientFilter g = make_filter(parse_filter("goss:4"));
    CHECK(derivative_kernel(g).taps == g.derivative.taps);
    CHECK(ramp_slope(central_difference()) == 1.0);
    CHECK(ramp_slope(goss(6, 4, false)) != Approx(1.0).epsilon(1e-3));
}
