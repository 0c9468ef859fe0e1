#pragma once
// Counter-based random numbers: each a pure function of its key, so what they feed does not depend
// on how work is shared among threads or on the order it is visited (the samples' noise, the
// rounding bootstrap of `--gradient auto`). std::mt19937 and <random>'s distributions would make
// the numbers depend on the draw order (and the distributions on the standard library).
#include <cstdint>

namespace isokit {

// The golden-ratio increment of SplitMix64's counter.
inline constexpr std::uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ULL;

// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix with full avalanche.
inline std::uint64_t mix64(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

// SplitMix64 itself: a stream of mix64 over a counter stepped by kGoldenGamma.
struct SplitMix64 {
    std::uint64_t state;
    std::uint64_t next() { return mix64(state += kGoldenGamma); }
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1), 53 bits
};

}  // namespace isokit
