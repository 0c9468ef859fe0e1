// Noise: reproducible from the seed, independent of the thread count, with the requested sigma.
#include <catch2/catch.hpp>

#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>

#include "isokit/samples/sample.hpp"

using namespace isokit;

namespace {

bool same_bytes(const Volume& a, const Volume& b) {
    return a.type() == b.type() && a.byte_size() == b.byte_size() &&
           std::memcmp(a.data(), b.data(), a.byte_size()) == 0;
}

SampleSpec noisy(const char* text, double noise, std::uint64_t seed) {
    SampleSpec s = parse_sample_spec(text);
    s.noise = noise;
    s.seed = seed;
    return s;
}

}  // namespace

TEST_CASE("gaussian_deviate is a standard normal", "[samples][noise]") {
    const int n = 400000;
    double sum = 0, sum2 = 0, sum4 = 0;
    int within1 = 0;
    for (int i = 0; i < n; ++i) {
        const double z = gaussian_deviate(7, static_cast<std::uint64_t>(i));
        REQUIRE(std::isfinite(z));
        sum += z;
        sum2 += z * z;
        sum4 += z * z * z * z;
        within1 += std::abs(z) < 1;
    }
    CHECK(sum / n == Approx(0).margin(0.01));
    CHECK(sum2 / n == Approx(1).epsilon(0.01));
    CHECK(sum4 / n == Approx(3).epsilon(0.03));  // Gaussian kurtosis
    CHECK(double(within1) / n == Approx(0.6827).margin(0.003));
    CHECK(gaussian_deviate(7, 5) == gaussian_deviate(7, 5));
    CHECK(gaussian_deviate(7, 5) != gaussian_deviate(8, 5));
}

TEST_CASE("noise has the requested sigma, a fraction of the value range", "[samples][noise]") {
    const Sample clean = make_sample(parse_sample_spec("sample:sphere:48x48x48:f64"));
    const Sample noise = make_sample(noisy("sample:sphere:48x48x48:f64", 0.05, 3));
    const auto range = value_range(clean.volume);
    const double sigma = 0.05 * (range[1] - range[0]);
    double sum = 0, sum2 = 0;
    const std::size_t n = clean.volume.voxel_count();
    const auto& a = std::get<std::vector<double>>(clean.volume.voxels);
    const auto& b = std::get<std::vector<double>>(noise.volume.voxels);
    for (std::size_t i = 0; i < n; ++i) {
        sum += b[i] - a[i];
        sum2 += (b[i] - a[i]) * (b[i] - a[i]);
    }
    CHECK(sum / n == Approx(0).margin(0.01 * sigma));
    CHECK(std::sqrt(sum2 / n) == Approx(sigma).epsilon(0.01));
    CHECK(noise.description.find("noise") != std::string::npos);
}

TEST_CASE("noise is reproducible from the seed and independent of threads", "[samples][noise]") {
    const char* spec = "sample:torus:64x64x32:u16";
    const Sample a = make_sample(noisy(spec, 0.02, 42));
    const Sample b = make_sample(noisy(spec, 0.02, 42));
    const Sample c = make_sample(noisy(spec, 0.02, 43));
    CHECK(same_bytes(a.volume, b.volume));
    CHECK(!same_bytes(a.volume, c.volume));
    Sample one;
    tbb::task_arena(1).execute([&] { one = make_sample(noisy(spec, 0.02, 42)); });
    CHECK(same_bytes(a.volume, one.volume));
    CHECK(a.volume.scale == one.volume.scale);
    CHECK(a.volume.offset == one.volume.offset);
    // Integer samples map the noisy range, so nothing is clipped: the extremes are the type's.
    const auto& v = std::get<std::vector<std::uint16_t>>(a.volume.voxels);
    CHECK(*std::min_element(v.begin(), v.end()) == 0);
    CHECK(*std::max_element(v.begin(), v.end()) == 65535);
}
