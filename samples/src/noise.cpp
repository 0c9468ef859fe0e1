// Reproducible Gaussian noise for the samples.
//
// Each voxel's deviate is a pure function of (seed, voxel index): a counter-based generator
// (SplitMix64's finaliser as the hash) feeding the Box-Muller transform. That makes the noise
// independent of how voxels are shared among threads and of the order they are visited. Not
// std::normal_distribution: the standard leaves its algorithm to the implementation (libstdc++
// and libc++ give different numbers for the same engine state) and it caches the second value of
// a pair, so its output would depend on the library and on the draw order.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "isokit/counter_hash.hpp"
#include "isokit/samples/sample.hpp"

namespace isokit {

namespace {

// Uniform in (0, 1), never 0 (Box-Muller takes its logarithm): the top 53 bits plus half an ulp.
double open_unit(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

}  // namespace

double gaussian_deviate(std::uint64_t seed, std::uint64_t index) {
    constexpr std::uint64_t golden = kGoldenGamma;
    const std::uint64_t key = mix64(seed + golden);  // decorrelates neighbouring seeds
    const double u1 = open_unit(mix64(key + (2 * index + 1) * golden));
    const double u2 = open_unit(mix64(key + (2 * index + 2) * golden));
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
}

}  // namespace isokit
