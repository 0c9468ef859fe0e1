#include "isokit/gradient/filter_risk.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>

#include "isokit/counter_hash.hpp"
#include "isokit/error.hpp"
#include "isokit/gradient/kernel.hpp"
#include "isokit/uninitialized_buffer.hpp"

namespace isokit {

namespace {

constexpr double kPi = std::numbers::pi;

// Every evaluation at a vertex reads one box of voxels around its edge, in the edge's own frame:
// local axis 0 runs along the edge (offsets -7..8 from its lower end), axes 1 and 2 across it
// (offsets -7..7). The reference needs all of it; a filter may reach 7 voxels each way.
constexpr int kReach = 7;
constexpr int kAlong = 2 * kReach + 2;   // offsets -7 .. 8
constexpr int kAcross = 2 * kReach + 1;  // offsets -7 .. 7
// The reference's Kaiser window reaches zero 8 voxels out (one beyond the box, as Goss's window
// does beyond his taps) with alpha 9: its derivative's response stays within 0.32 % of the ideal up
// to 0.64 pi (`isokit filter --gradient goss:9:15 --response r.csv`), where the 8-lobe Lanczos
// derivative it replaces was 2-7 % low from 0.06 pi on (tests/bench/reference_checks.py) -- an error
// as large as the best filters' on smooth clean data, which the estimate then could not see past.
constexpr double kWindowHalf = kReach + 1;
constexpr double kReferenceAlpha = 9.0;
// A bias is a fixed offset, not a spread: its mean angle is |b| / |grad f|, where a Gaussian error
// of the same variance gives sqrt(pi / 4) of that (the mean of a Rayleigh variable). Counting the
// squared bias 4 / pi-fold in the variance the mean-angle table takes makes both right when one
// dominates (the mean of |b + noise|, a Rice variable, lies within 4.5 % of
// sqrt(b^2 + pi/4 T_noise) in between: tests/bench/reference_checks.py).
constexpr double kBiasWeight = 4.0 / kPi;
// Relative uncertainty of the noise variance sigma^2 from the residual estimate (its MAD scale
// meets structure and non-Gaussian noise, such as quantisation, as well as noise).
constexpr double kSigmaUncertainty = 0.15;
// The rounding bootstrap draws once at every kRoundingEvery-th vertex (500 of the 1,500 auto
// samples: each factor's relative standard error is then about 1 / sqrt(500), 4.5 %, and mostly
// common to every filter, since they all read the same draws), and tries at most kRoundingAttempts
// shifts for one whose rounded edge crosses iso.
constexpr std::size_t kRoundingEvery = 3;
constexpr int kRoundingAttempts = 16;
constexpr std::size_t kMinRoundingDraws = 100;  // each factor then within about 10 %
// The smoothing of the data the bootstrap rounds again: enough to leave the rounding's sawtooth
// far below a step (its response at pi is 1.5e-5), little enough to keep the field's curvature
// (96 % of it on a wave of 31 voxels, the evaluation's height field).
constexpr double kFieldSmoothing = 1.5;
// The bias floor is measured at every kFloorEvery-th vertex (125 of 1,500): each a second
// evaluation of every filter, on a smoothed box, which at all 1,500 would more than double the
// choice's cost (+19 ms on the 256x256x128 torus, one extraction being 20-24 ms); every 6th gave
// the same 168 picks of evaluate_auto_filter at twice the cost. What raising the biases there adds
// is added, so where no estimate is below its floor it adds no sampling noise.
constexpr std::size_t kFloorEvery = 12;
// The refit of the noise level takes the least of about a hundred candidates' upper bounds, each
// counted with this many standard errors of its own share. At two, one bound in 44 falls below the
// level by chance: on a sphere far from the faces at relative noise 0.26 (evaluate_auto_filter
// sweep, draw 1) one fell 2.8 standard errors below Farid7's, and every smoother read 3 deg of
// bias. Three fixed that but lost real biases the level then absorbed (the torus and
// Marschner-Lobb 80^3 at 3 %, seed 7, 1.12x the best each).
constexpr double kRefitMargin = 2.0;

struct Box {
    std::array<double, kAlong * kAcross * kAcross> v;
    double& at(int x, int y, int z) { return v[((x + kReach) * kAcross + (y + kReach)) * kAcross + (z + kReach)]; }
    double at(int x, int y, int z) const { return v[((x + kReach) * kAcross + (y + kReach)) * kAcross + (z + kReach)]; }
};

// The Kaiser window at any offset u (Goss's window, continued between the taps), times I0(alpha):
// left unnormalised, since every weight built from it is normalised anyway.
double window(double u) {
    const double s = u / kWindowHalf;
    if (std::abs(s) >= 1) return 0.0;
    return bessel_i0(kReferenceAlpha * std::sqrt(1 - s * s));
}

// The reference at fraction t along the edge: interpolation weights St(x) and derivative weights
// Dt(x) for x = -7..8 along the edge (the windowed sinc and the windowed ideal derivative, made a
// partition of unity and exact on linear ramps), and the derivative weights D0(m), m = -7..7,
// across it at the grid line (Goss's filter with 15 taps: the same windowed ideal derivative at t = 0).
struct Reference {
    std::array<double, kAlong> st{}, dt{};
};

std::array<double, kAcross> reference_across() {
    const Kernel k = goss(2 * kReach, kReferenceAlpha);
    std::array<double, kAcross> d{};
    for (int m = -kReach; m <= kReach; ++m) d[static_cast<std::size_t>(m + kReach)] = k.at(-m);  // weight of v(i + m)
    return d;
}

Reference reference_along(double t) {
    Reference r;
    // sinc(u) and its derivative (cos(pi u) - sinc(u)) / u at u = t - x: for integer x,
    // sin(pi (t - x)) = (-1)^x sin(pi t) and likewise the cosine, so one sine and cosine serve every
    // tap. The weights are normalised below, so the window's 1 / I0(alpha) is left out.
    const double sin_t = std::sin(kPi * t), cos_t = std::cos(kPi * t);
    double sum = 0, dsum = 0;
    for (int x = -kReach; x <= kReach + 1; ++x) {
        const std::size_t i = static_cast<std::size_t>(x + kReach);
        const double u = t - x, sign = (x % 2 == 0) ? 1.0 : -1.0, w = window(u);
        const double sinc = u == 0 ? 1.0 : sign * sin_t / (kPi * u);
        r.st[i] = sinc * w;
        r.dt[i] = (u == 0 ? 0.0 : (sign * cos_t - sinc) / u) * w;
        sum += r.st[i];
    }
    for (double& w : r.st) w /= sum;
    for (double w : r.dt) dsum += w;
    double slope = 0;
    for (int x = -kReach; x <= kReach + 1; ++x) {
        const std::size_t i = static_cast<std::size_t>(x + kReach);
        r.dt[i] -= dsum * r.st[i];  // no response to a constant
        slope += r.dt[i] * x;
    }
    for (double& w : r.dt) w /= slope;  // the exact slope of a ramp
    return r;
}

double tap(const Kernel& k, int n) { return std::abs(n) > k.radius() ? 0.0 : k.at(n); }

double sum_squares(const Kernel& k) {
    double s = 0;
    for (double t : k.taps) s += t * t;
    return s;
}
double lag_one(const Kernel& k) {
    double s = 0;
    for (int n = -k.radius(); n < k.radius(); ++n) s += k.at(n) * k.at(n + 1);
    return s;
}

// What each filter needs at every vertex, computed once per filter.
struct Prepared {
    const GradientFilter* filter;
    int smoothing = -1;                                 // index into the distinct smoothing kernels (separable filters)
    int derivative = -1;                                // and into the distinct derivative kernels
    double h0 = 0, h1 = 0, s0 = 0, s1 = 0, centre = 0;  // sum h^2, sum h(n)h(n+1), same for s, s(0)
    double across_inner = 0;                            // sum_m h(-m) D0(m)
};

// Gradient components (local axes) at the vertex and the squared weight norm of each: the filter's
// own (noise of the filter) and the difference with the reference (noise of the difference), per
// component (along the edge, across 1, across 2: the two across differ only where the box reads
// past a face).
struct Evaluation {
    std::array<double, 3> g{};
    std::array<double, 3> own{}, diff{};
    double edge_step = 0;  // the along component's weight on the edge's far voxel less that on its near one
};

// The two voxels of a vertex's edge are the ones its existence selects (SelectionTable); the grid
// lines beside the edge, (x, +-1, 0) and (x, 0, +-1), are not. Their mean slope along the edge,
// with Farid7's derivative taps interpolated to the vertex (the least noise: under a thirtieth of
// sigma^2 for the mean of the four), stands in for the clean field's slope there. (Where the edge
// lies in a face, the box clamped there repeats the edge's own line for one of them.)
struct EdgeLines {
    double slope = 0;     // the lines' mean slope along the edge (voxel units)
    double variance = 0;  // its white-noise variance per sigma^2
};

// A table built on first use and immutable after (the static's initialisation is thread-safe).
template <class Table>
const Table& built_once() {
    static const Table table;
    return table;
}

// The weights that turn noise variances of a vertex's three local components (along its edge,
// axis e, and across it), per voxel, into their share perpendicular to the surface direction u, in
// physical units: a variance along axis a projects by 1 - u_a^2 and divides by its squared spacing.
std::array<double, 3> perpendicular_weights(const Vec3& u, int e, const Vec3& spacing) {
    auto weight = [&](int a) { return (1 - u[a] * u[a]) / (spacing[a] * spacing[a]); };
    return {weight(e), weight((e + 1) % 3), weight((e + 2) % 3)};
}

// Per-component variances c weighted by w.
template <class C>
double weighted(const std::array<C, 3>& c, const std::array<double, 3>& w) {
    return double(c[0]) * w[0] + double(c[1]) * w[1] + double(c[2]) * w[2];
}

// |d|^2 across the unit direction u: what tilts a normal along u.
double perpendicular_energy(const Vec3& d, const Vec3& u) {
    const double along = dot(d, u);
    return dot(d, d) - along * along;
}

// Linear interpolation in a table at fractional index p, 0 < p < N - 1.
template <std::size_t N>
double interpolate(const std::array<double, N>& table, double p) {
    const std::size_t i = static_cast<std::size_t>(p);
    const double f = p - double(i);
    return (1 - f) * table[i] + f * table[i + 1];
}

// Mean angle (radians) between a unit vector and itself plus an isotropic Gaussian error whose two
// perpendicular components have total variance T: tabulated in log T, interpolated. With
// s = sqrt(T / 2), the error's component along the vector x s and across it rho s (rho Rayleigh),
// the angle is atan2(rho s, c), c = 1 + x s, and its mean over rho has a closed form (integrate by
// parts): pi/2 e^(a^2/2) erfc(a / sqrt 2) with a = |c| / s, or pi minus that for c < 0. So only
// x is integrated numerically. Below the table the angle is proportional to sqrt(T) (it is
// sqrt(T / 2) sqrt(pi / 2) (1 + O(T)), within 0.05 % at the first entry).
class MeanAngleTable {
public:
    MeanAngleTable() {
        std::array<double, 2 * kHalfGrid + 1> weight{};  // the Gaussian along the vector, on a 0.05 grid
        double weights = 0;
        for (int a = -kHalfGrid; a <= kHalfGrid; ++a)
            weights += weight[static_cast<std::size_t>(a + kHalfGrid)] = std::exp(-0.5 * (kDx * a) * (kDx * a));
        for (int i = 0; i < kEntries; ++i) {
            const double s = std::sqrt(std::pow(10.0, kLogMin + i * kStep) / 2);
            double sum = 0;
            for (int a = -kHalfGrid; a <= kHalfGrid; ++a) {
                const double c = 1.0 + s * kDx * a, m = across_mean(std::abs(c) / s);
                sum += weight[static_cast<std::size_t>(a + kHalfGrid)] * (c >= 0 ? m : kPi - m);
            }
            table_[static_cast<std::size_t>(i)] = sum / weights;
        }
        for (std::size_t n = 0; n < fine_.size(); ++n) {
            const int octave = kFineFirstOctave + static_cast<int>(n / kPerOctave);
            fine_[n] = logarithmic(std::ldexp(1.0 + double(n % kPerOctave) / kPerOctave, octave));
        }
    }
    // The table is read for every filter and vertex in each pass, so it is read without a
    // logarithm: T's exponent and leading mantissa bits index a table at kPerOctave steps an octave,
    // interpolated linearly in T by the remaining bits (steps of at most 6 %: within 2e-4 of the
    // table in log T, taken from it once). std::log10 took a tenth of the estimate's time.
    double operator()(double T) const {
        if (!(T > 0)) return 0.0;
        if (T < kFineMin) return fine_[0] * std::sqrt(T / kFineMin);  // proportional to sqrt(T)
        if (T >= kFineMax) return fine_.back();
        const std::uint64_t bits = std::bit_cast<std::uint64_t>(T);
        const std::size_t n = static_cast<std::size_t>((bits >> kFractionBits) - kFirstIndex);
        const double f = double(bits & kFractionMask) * (1.0 / double(kFractionMask + 1));
        return fine_[n] + f * (fine_[n + 1] - fine_[n]);
    }

private:
    // The table proper, in log10 T.
    double logarithmic(double T) const {
        const double p = (std::log10(T) - kLogMin) / kStep;
        if (p <= 0) return table_[0] * std::sqrt(T / std::pow(10.0, kLogMin));  // proportional to sqrt(T)
        if (p >= kEntries - 1) return table_.back();
        return interpolate(table_, p);
    }
    // The mean over rho of atan(rho / a): pi/2 e^(a^2/2) erfc(a / sqrt 2), asymptotically
    // sqrt(pi/2) / a (1 - 1/a^2 + 3/a^4 - 15/a^6) where e^(a^2/2) would overflow.
    static double across_mean(double a) {
        if (a > 30) {
            const double r = 1 / (a * a);
            return std::sqrt(kPi / 2) / a * (1 - r * (1 - r * (3 - 15 * r)));
        }
        return kPi / 2 * std::exp(0.5 * a * a) * std::erfc(a / std::sqrt(2.0));
    }
    static constexpr int kEntries = 91, kHalfGrid = 160;
    static constexpr double kLogMin = -3.0, kStep = 0.1, kDx = 0.05;
    // The fast table: 2^-10 (just below the log table's first entry) to 2^20 (past its last).
    static constexpr int kFineFirstOctave = -10, kFineOctaves = 30, kOctaveBits = 4;
    static constexpr std::size_t kPerOctave = std::size_t(1) << kOctaveBits;
    static constexpr int kFractionBits = 52 - kOctaveBits;
    static constexpr std::uint64_t kFractionMask = (std::uint64_t(1) << kFractionBits) - 1;
    static constexpr double kFineMin = 1.0 / 1024, kFineMax = 1024.0 * 1024.0;
    static constexpr std::uint64_t kFirstIndex = std::bit_cast<std::uint64_t>(kFineMin) >> kFractionBits;
    std::array<double, kEntries> table_{};
    std::array<double, kFineOctaves * kPerOctave + 1> fine_{};
};

// The noise the selection of a vertex adds along its edge. A vertex exists only where the noisy
// values of the edge's two voxels straddle iso, and that selects their noises n0 and n1: their
// difference tends to carry the values across, so at the vertices its variance exceeds the
// 2 sigma^2 of any other pair of voxels, while their sum stays free. Measured (`evaluate_auto_filter
// explain`, "noise at the vertices"): an unsmoothed derivative's noise along the edge is 1.15x the
// unconditional at relative noise 0.4 and 1.4x from 1.4 on; across the edge it is 1.0x. Counted
// as bias, that excess had doubled every estimate at relative noise above 1.
// With the field a ramp of slope g per voxel along the edge, crossing at an offset spread evenly
// over the line, and Gaussian noise: E[(n1 - n0)^2 | crossing] = 2 sigma^2 (1 + 2 k(r)),
// r = sigma / |g|, so weights w0 on n0 and w1 on n1 gain k (w1 - w0)^2 sigma^2 (k(0) = 0,
// k(inf) = 1/2; a Monte Carlo of the ramp agrees to 0.003: tests/bench/reference_checks.py). At
// a = u g (sigma = 1, b = g - a for the crossing offset u), E[(n1 - n0)^2; crossing] and
// P(crossing) are sums of truncated Gaussian moments; k integrates them over a, tabulated in log r.
class SelectionTable {
public:
    SelectionTable() {
        for (int i = 0; i < kEntries; ++i)
            table_[static_cast<std::size_t>(i)] = k_at(std::pow(10.0, kLogMin + kStep * i));
    }
    double operator()(double r) const {
        if (!(r > 0)) return 0.0;
        if (!std::isfinite(r)) return 0.5;
        const double p = (std::log10(r) - kLogMin) / kStep;
        if (p <= 0) return table_[0];
        if (p >= kEntries - 1) return table_.back();
        return interpolate(table_, p);
    }

private:
    static double k_at(double r) {
        const double g = 1 / r;
        auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
        auto pdf = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * kPi); };
        // Both voxels' noises independent: the crossing is n0 < a, n1 > -b or n0 > a, n1 < -b, and
        // E[n^2; n < x] = cdf(x) - x pdf(x). Simpson's rule over a in [-8, g + 8], beyond which no
        // crossing has weight (64 intervals agree with 600 to 1e-14, reference_checks.py).
        const double lo = -8, hi = g + 8, h = (hi - lo) / kPoints;
        double moment = 0, mass = 0;
        for (int q = 0; q <= kPoints; ++q) {
            const double a = lo + h * q, b = g - a, w = (q == 0 || q == kPoints) ? 1 : (q % 2 ? 4 : 2);
            const double pa = cdf(a), pb = cdf(b), qa = cdf(-a), qb = cdf(-b), fa = pdf(a), fb = pdf(b);
            moment +=
                w * ((pa - a * fa) * pb + pa * (pb - b * fb) + (qa + a * fa) * qb + qa * (qb + b * fb) + 4 * fa * fb);
            mass += w * (pa * pb + qa * qb);
        }
        return std::max(0.0, (moment / mass / 2 - 1) / 2);
    }
    static constexpr int kEntries = 41, kPoints = 64;
    static constexpr double kLogMin = -1.0, kStep = 0.075;  // r from 0.1 (k 1e-6) to 100 (k 0.49998)
    std::array<double, kEntries> table_{};
};

// The box smoothed by gaussian_smoothing(kFieldSmoothing) along each axis, the kernel truncated
// at the box's faces and renormalised there: a smooth field with the data's slope and curvature,
// to round again in the rounding bootstrap, and to measure the bias floor on. The weights for
// every position on a line of the box's two lengths are formed once.
class BoxSmoothing {
public:
    BoxSmoothing() : r_(gaussian_smoothing(kFieldSmoothing).radius()) {
        const Kernel g = gaussian_smoothing(kFieldSmoothing);
        for (int L = 0; L < 2; ++L) {
            const int n = L == 0 ? kAlong : kAcross;
            weights_[std::size_t(L)].assign(std::size_t(n * (2 * r_ + 1)), 0.0);
            for (int i = 0; i < n; ++i) {
                double sum = 0;
                for (int j = std::max(0, i - r_); j <= std::min(n - 1, i + r_); ++j) sum += g.at(j - i);
                for (int j = std::max(0, i - r_); j <= std::min(n - 1, i + r_); ++j)
                    weights_[std::size_t(L)][std::size_t(i * (2 * r_ + 1) + j - i + r_)] = g.at(j - i) / sum;
            }
        }
    }
    // Along x (in to out), y (out to tmp) and z (tmp to out). The first two run their innermost
    // loop over whole contiguous rows, which the compiler vectorises; only the pass along z (rows
    // of 15) is a plain dot product a voxel.
    void operator()(const Box& in, Box& out) const {
        // Cell (x, y, z) sits at (x * kAcross + y) * kAcross + z.
        constexpr int plane = kAcross * kAcross;
        Box tmp;
        for (int x = 0; x < kAlong; ++x) {
            double* row = out.v.data() + x * plane;
            std::fill(row, row + plane, 0.0);
            for (int j = std::max(0, x - r_); j <= std::min(kAlong - 1, x + r_); ++j) {
                const double w = weight(0, x, j);
                const double* src = in.v.data() + j * plane;
                for (int c = 0; c < plane; ++c) row[c] += w * src[c];
            }
        }
        for (int x = 0; x < kAlong; ++x)
            for (int y = 0; y < kAcross; ++y) {
                double* row = tmp.v.data() + x * plane + y * kAcross;
                std::fill(row, row + kAcross, 0.0);
                for (int j = std::max(0, y - r_); j <= std::min(kAcross - 1, y + r_); ++j) {
                    const double w = weight(1, y, j);
                    const double* src = out.v.data() + x * plane + j * kAcross;
                    for (int z = 0; z < kAcross; ++z) row[z] += w * src[z];
                }
            }
        for (int xy = 0; xy < kAlong * kAcross; ++xy) {
            const double* src = tmp.v.data() + xy * kAcross;
            for (int z = 0; z < kAcross; ++z) {
                double sum = 0;
                for (int j = std::max(0, z - r_); j <= std::min(kAcross - 1, z + r_); ++j)
                    sum += weight(1, z, j) * src[j];
                out.v[std::size_t(xy * kAcross + z)] = sum;
            }
        }
    }

private:
    // The weight of cell j in the smoothed value of cell i on a line along the edge (L = 0) or across it.
    double weight(int L, int i, int j) const {
        return weights_[std::size_t(L)][std::size_t(i * (2 * r_ + 1) + j - i + r_)];
    }
    int r_;
    std::array<std::vector<double>, 2> weights_;
};

// Which voxels are at or above iso, one bit each, rows along x padded to whole 64-bit words: the
// crossings of every grid edge are then the bits where a row differs from its neighbour along the
// edge's axis, counted and found a word at a time (1/32 of a float volume's memory, one read of it).
struct InsideMask {
    Dims dims;
    std::size_t words = 0;  // per row
    std::vector<std::uint64_t> bits;
    const std::uint64_t* row(std::size_t j, std::size_t k) const { return &bits[(k * dims[1] + j) * words]; }
};

template <class T>
InsideMask inside_mask(const VolumeView<T>& v, double iso) {
    InsideMask m;
    m.dims = v.dims;
    m.words = (v.dims[0] + 63) / 64;
    m.bits.resize(m.words * v.dims[1] * v.dims[2]);  // every word is written below
    tbb::parallel_for(std::size_t(0), v.dims[2], [&](std::size_t k) {
        for (std::size_t j = 0; j < v.dims[1]; ++j) {
            const T* in = v.data + v.sy * j + v.sz * k;
            std::uint64_t* out = &m.bits[(k * v.dims[1] + j) * m.words];
            for (std::size_t w = 0; w < m.words; ++w) {
                const std::size_t end = std::min(v.dims[0], 64 * w + 64);
                std::uint64_t bits = 0;
                for (std::size_t i = 64 * w; i < end; ++i)
                    bits |= std::uint64_t(v.scale * static_cast<double>(in[i]) + v.offset >= iso) << (i % 64);
                out[w] = bits;
            }
        }
    });
    return m;
}

// The crossing bits of word w of row (j, k) along axis e: bit b is set when the edge from
// (64 w + b, j, k) to its neighbour along e crosses iso.
std::uint64_t crossing_word(const InsideMask& m, int e, std::size_t j, std::size_t k, std::size_t w) {
    const std::uint64_t* r = m.row(j, k);
    std::uint64_t x;
    if (e == 0) {
        const std::uint64_t next = (r[w] >> 1) | (w + 1 < m.words ? r[w + 1] << 63 : 0);
        x = r[w] ^ next;
        const std::size_t last = m.dims[0] - 1;  // edges start at i < dims[0] - 1
        if (w == last / 64) x &= (std::uint64_t(1) << (last % 64)) - 1;
        else if (w > last / 64) x = 0;
    } else {
        x = r[w] ^ (e == 1 ? m.row(j + 1, k) : m.row(j, k + 1))[w];
    }
    return x;
}

// The rows of grid edges along axis e: (j, k) with j < rows_j and k < rows_k (an edge's far end
// must lie in the volume). No rows when the axis has a single voxel.
std::array<std::size_t, 2> edge_rows(const Dims& d, int e) {
    if (d[e] < 2) return {0, 0};
    return {e == 1 ? d[1] - 1 : d[1], e == 2 ? d[2] - 1 : d[2]};
}

// The crossings in every row of edges, axis by axis, rows in memory order (counted in parallel:
// the counts do not depend on who counts them).
std::vector<std::uint32_t> crossings_per_row(const InsideMask& m) {
    const Dims& d = m.dims;
    std::vector<std::uint32_t> counts(3 * d[1] * d[2], 0);
    for (int e = 0; e < 3; ++e) {
        const auto [rows_j, rows_k] = edge_rows(d, e);
        tbb::parallel_for(std::size_t(0), rows_k, [&, e = e, rows_j = rows_j](std::size_t k) {
            for (std::size_t j = 0; j < rows_j; ++j) {
                std::uint32_t n = 0;
                for (std::size_t w = 0; w < m.words; ++w)
                    n += static_cast<std::uint32_t>(std::popcount(crossing_word(m, e, j, k, w)));
                counts[(std::size_t(e) * d[2] + k) * d[1] + j] = n;
            }
        });
    }
    return counts;
}

template <class T>
void fill_box(const VolumeView<T>& v, const SurfaceVertex& s, Box& box) {
    const int e = s.axis, a1 = (e + 1) % 3, a2 = (e + 2) % 3;
    const long base[3] = {long(s.i), long(s.j), long(s.k)};
    const std::size_t stride[3] = {1, v.sy, v.sz};
    // Voxel offsets along each local axis, the index clamped to the volume once per axis.
    auto offsets = [&](int axis, int lo, int hi, std::size_t* out) {
        for (int x = lo; x <= hi; ++x)
            out[x - lo] =
                static_cast<std::size_t>(std::clamp(base[axis] + x, 0L, long(v.dims[axis]) - 1)) * stride[axis];
    };
    std::size_t ox[kAlong], oy[kAcross], oz[kAcross];
    offsets(e, -kReach, kReach + 1, ox);
    offsets(a1, -kReach, kReach, oy);
    offsets(a2, -kReach, kReach, oz);
    double* out = box.v.data();
    for (int x = 0; x < kAlong; ++x)
        for (int y = 0; y < kAcross; ++y) {
            const T* row = v.data + ox[x] + oy[y];
            for (int z = 0; z < kAcross; ++z) *out++ = v.scale * static_cast<double>(row[oz[z]]) + v.offset;
        }
}

// How near a vertex's edge lies to a face of the volume, in voxels, at most kReach: below kReach
// its box reads past a face.
std::size_t face_distance(const Dims& dims, const SurfaceVertex& s) {
    const std::size_t c[3] = {s.i, s.j, s.k};
    std::size_t d = kReach;
    for (int a = 0; a < 3; ++a) {
        const std::size_t far = dims[a] - 1 - c[a] - (a == s.axis ? 1 : 0);  // the edge's far end
        d = std::min({d, c[a], far});
    }
    return d;
}

// Where a vertex's box lies against the volume's faces: per local axis (0 along the edge), the
// index of the edge's lower end and the grid's size. The box holds the volume read clamped, as the
// filters read it (the face voxel repeated past a face).
struct FacePlace {
    struct Axis {
        long base = 0, size = 0;
        long clamped(int o) const { return std::clamp(base + o, 0L, size - 1) - base; }  // offset o's voxel
    };
    std::array<Axis, 3> axes;
    bool past_faces = false;  // whether any read of the box lies past a face
};

FacePlace face_place(const Dims& dims, const SurfaceVertex& s) {
    FacePlace p;
    const long base[3] = {long(s.i), long(s.j), long(s.k)};
    for (int L = 0; L < 3; ++L) {
        const int axis = (s.axis + L) % 3;
        FacePlace::Axis& a = p.axes[std::size_t(L)];
        a = {base[axis], long(dims[std::size_t(axis)])};
    }
    p.past_faces = face_distance(dims, s) < std::size_t(kReach);
    return p;
}

// The box's value at offsets o, the volume continued beyond its faces by odd reflection about the
// face voxel (f(-n) = 2 f(0) - f(n), and likewise at the far face): the continuation keeps value and
// slope at the face, so the reference's derivative stays right next to it, where a clamped
// continuation would halve it. Reflected indices beyond a small volume's far face are clamped. A
// mirrored offset stays within the box's reach, so the clamped box holds every voxel it needs.
double continued(const Box& box, const FacePlace& place, std::array<int, 3> o) {
    for (std::size_t L = 0; L < 3; ++L) {
        const FacePlace::Axis& a = place.axes[L];
        const long i = a.base + o[L], last = a.size - 1;
        if (i >= 0 && i <= last) continue;
        const long face = i < 0 ? 0 : last;
        std::array<int, 3> at_face = o, mirrored = o;
        at_face[L] = int(face - a.base);
        mirrored[L] = int(std::clamp(2 * face - i, 0L, last) - a.base);
        return 2 * continued(box, place, at_face) - continued(box, place, mirrored);
    }
    return box.at(o[0], o[1], o[2]);
}

// A box made up voxel by voxel (the rounding bootstrap's error field) read as fill_box reads the
// volume: every offset past a face takes the voxel it clamps to.
void clamp_past_faces(Box& box, const FacePlace& place) {
    const auto& ax = place.axes;
    for (int x = -kReach; x <= kReach + 1; ++x)
        for (int y = -kReach; y <= kReach; ++y)
            for (int z = -kReach; z <= kReach; ++z) {
                const int cx = int(ax[0].clamped(x)), cy = int(ax[1].clamped(y)), cz = int(ax[2].clamped(z));
                if (cx != x || cy != y || cz != z) box.at(x, y, z) = box.at(cx, cy, cz);
            }
}

// Weights w(o) at offsets lo..hi along one local axis, folded onto the voxels they read: clamped
// (the filters) or continued by odd reflection (the reference). Index o - kFoldLow holds the voxel
// at offset o; every read lands within kFoldLow..kFoldHigh.
constexpr int kFoldLow = -kReach - 1, kFoldHigh = kReach + 1;
using Folded = std::array<double, kFoldHigh - kFoldLow + 1>;

template <class W>
Folded fold(const FacePlace::Axis& axis, int lo, int hi, bool reflect, W w) {
    Folded out{};
    auto add = [&](long offset, double x) { out[std::size_t(offset - kFoldLow)] += x; };
    for (int o = lo; o <= hi; ++o) {
        const double x = w(o);
        const long i = axis.base + o, last = axis.size - 1;
        if (x == 0) continue;
        if (i >= 0 && i <= last) {
            add(o, x);
        } else if (!reflect) {
            add(axis.clamped(o), x);
        } else {
            const long face = i < 0 ? 0 : last;
            add(face - axis.base, 2 * x);
            add(std::clamp(2 * face - i, 0L, last) - axis.base, -x);
        }
    }
    return out;
}

double folded_dot(const Folded& a, const Folded& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
}

// A smoothing kernel applied across the component's axis, reduced from the box once per vertex:
// along[x] = sum s(j)s(k) box(x, j, k) (for the component along the edge), across1[p][m] =
// sum s(n)s(k) box(p + n, m, k) and across2[p][m] = sum s(n)s(j) box(p + n, j, m) (the components
// across it, at the edge's two ends p = 0, 1). `reach` bounds the offsets the filters using this
// smoothing read (their derivative's and the smoothing's radius): entries beyond it are not
// computed and never read.
struct Reduced {
    std::array<double, kAlong> along{};
    std::array<std::array<double, kAcross>, 2> across1{}, across2{};
};

struct Smoothing {
    Kernel kernel;
    int reach = 0;  // max over its filters of max(derivative radius, smoothing radius)
};

// sum_n s(n) b(n) for a symmetric kernel s of radius r: its taps pair up around the centre.
template <class At>
double symmetric_sum(const Kernel& s, int r, At b) {
    double acc = s.at(0) * b(0);
    for (int n = 1; n <= r; ++n) acc += s.at(n) * (b(n) + b(-n));
    return acc;
}

void reduce(const Box& box, const Smoothing& sm, Reduced& out, std::vector<double>& y, std::vector<double>& z) {
    const Kernel& s = sm.kernel;
    const int r = s.radius(), R = sm.reach;
    y.resize(kAlong * kAcross);  // the entries within the reach are written below
    z.resize(kAlong * kAcross);
    auto cell = [](int x, int a) { return static_cast<std::size_t>((x + kReach) * kAcross + a + kReach); };
    // y (smoothed along local axis 2) is read at a = -r..r for every x (the component along the
    // edge) and at every a for x = -r..r + 1 (across it, at either end); z (along local axis 1) only
    // there. Only those entries are formed: a narrow kernel skips most of the box.
    for (int x = -R; x <= R + 1; ++x) {
        const bool near = x >= -r && x <= r + 1;
        for (int a = near ? -R : -r; a <= (near ? R : r); ++a)
            y[cell(x, a)] = symmetric_sum(s, r, [&](int n) { return box.at(x, a, n); });
        if (near)
            for (int a = -R; a <= R; ++a) z[cell(x, a)] = symmetric_sum(s, r, [&](int n) { return box.at(x, n, a); });
    }
    for (int x = -R; x <= R + 1; ++x)
        out.along[static_cast<std::size_t>(x + kReach)] = symmetric_sum(s, r, [&](int n) { return y[cell(x, n)]; });
    for (int p = 0; p < 2; ++p)
        for (int m = -R; m <= R; ++m) {
            double a1 = 0, a2 = 0;
            for (int n = -r; n <= r; ++n) {  // p + n stays within -R .. R + 1
                a1 += s.at(n) * y[cell(p + n, m)];
                a2 += s.at(n) * z[cell(p + n, m)];
            }
            out.across1[static_cast<std::size_t>(p)][static_cast<std::size_t>(m + kReach)] = a1;
            out.across2[static_cast<std::size_t>(p)][static_cast<std::size_t>(m + kReach)] = a2;
        }
}

// <filter, reference> along the edge: the interpolated derivative A(x) = (1-t) h(-x) + t h(1-x)
// against Dt. It depends on the derivative kernel alone, so each distinct one is met once a vertex.
double inner_along(const Kernel& h, double t, const Reference& ref) {
    double sum = 0;
    for (int x = -h.radius(); x <= h.radius() + 1; ++x)
        sum += ((1 - t) * tap(h, -x) + t * tap(h, 1 - x)) * ref.dt[static_cast<std::size_t>(x + kReach)];
    return sum;
}

// The same across it: the interpolated smoothing B(x) = (1-t) s(x) + t s(x-1) against St.
double inner_across(const Kernel& s, double t, const Reference& ref) {
    double sum = 0;
    for (int x = -s.radius(); x <= s.radius() + 1; ++x)
        sum += ((1 - t) * tap(s, x) + t * tap(s, x - 1)) * ref.st[static_cast<std::size_t>(x + kReach)];
    return sum;
}

// a_dt and b_st: inner_along of the filter's derivative and inner_across of its smoothing.
Evaluation evaluate_separable(const Prepared& f, const Reduced& red, double t, double a_dt, double b_st,
                              double ref_along2, double ref_across2) {
    const Kernel& h = f.filter->derivative;
    const int rd = h.radius();
    Evaluation ev;
    double g0[2] = {0, 0}, g1[2] = {0, 0}, g2[2] = {0, 0};
    for (int p = 0; p < 2; ++p)
        for (int m = -rd; m <= rd; ++m) {
            const double w = h.at(-m);
            g0[p] += w * red.along[static_cast<std::size_t>(p + m + kReach)];
            g1[p] += w * red.across1[static_cast<std::size_t>(p)][static_cast<std::size_t>(m + kReach)];
            g2[p] += w * red.across2[static_cast<std::size_t>(p)][static_cast<std::size_t>(m + kReach)];
        }
    ev.g = {(1 - t) * g0[0] + t * g0[1], (1 - t) * g1[0] + t * g1[1], (1 - t) * g2[0] + t * g2[1]};
    const double same = (1 - t) * (1 - t) + t * t, cross = 2 * t * (1 - t);
    const double own_along = (same * f.h0 + cross * f.h1) * f.s0 * f.s0;
    const double own_across = (same * f.s0 + cross * f.s1) * f.h0 * f.s0;
    const double diff_along = own_along + ref_along2 - 2 * a_dt * f.centre * f.centre;
    ev.edge_step =
        (((1 - t) * tap(h, -1) + t * tap(h, 0)) - ((1 - t) * tap(h, 0) + t * tap(h, 1))) * f.centre * f.centre;
    const double diff_across = own_across + ref_across2 - 2 * b_st * f.across_inner * f.centre;
    ev.own = {own_along, own_across, own_across};
    ev.diff = {diff_along, diff_across, diff_across};
    return ev;
}

// A 3x3x3 stencil w[dz][dy][dx] (derivative along dx); component along local axis L at end p reads
// box offsets (p + along, ...). Its weights interpolated to the vertex span 4 x 3 x 3 offsets.
Evaluation evaluate_stencil(const GradientFilter& f, const Box& box, double t, const Reference& ref,
                            const std::array<double, kAcross>& d0, double ref_along2, double ref_across2) {
    const auto& w = f.stencil;
    Evaluation ev;
    for (int p = 0; p < 2; ++p) {
        const double wp = p == 0 ? 1 - t : t;
        for (int c = 0; c < 3; ++c)
            for (int b = 0; b < 3; ++b)
                for (int a = 0; a < 3; ++a) {
                    const double k = wp * w[c][b][a];
                    ev.g[0] += k * box.at(p + a - 1, b - 1, c - 1);
                    ev.g[1] += k * box.at(p + b - 1, a - 1, c - 1);
                    ev.g[2] += k * box.at(p + b - 1, c - 1, a - 1);
                }
    }
    // Interpolated weights: along-edge offset x in -1..2.
    double along2 = 0, across2 = 0, inner_along = 0, inner_across = 0;
    for (int x = -1; x <= 2; ++x)
        for (int c = 0; c < 3; ++c)
            for (int b = 0; b < 3; ++b) {
                auto weight = [&](int along, int other1, int other2, bool derivative_along) {
                    double k = 0;
                    for (int p = 0; p < 2; ++p) {
                        const int o = along - p + 1;
                        if (o < 0 || o > 2) continue;
                        const double wp = p == 0 ? 1 - t : t;
                        k += wp * (derivative_along ? w[other2][other1][o] : w[other2][o][other1]);
                    }
                    return k;
                };
                const double ka = weight(x, b, c, true);   // component along the edge: dx = x
                const double kc = weight(x, b, c, false);  // across: dy = x, dx = b (derivative offset)
                along2 += ka * ka;
                across2 += kc * kc;
                if (b == 1 && c == 1) {
                    inner_along += ka * ref.dt[static_cast<std::size_t>(x + kReach)];
                    if (x == 0) ev.edge_step -= ka;
                    if (x == 1) ev.edge_step += ka;
                }
                if (c == 1)
                    inner_across += kc * ref.st[static_cast<std::size_t>(x + kReach)] * d0[std::size_t(b - 1 + kReach)];
            }
    const double diff_across = across2 + ref_across2 - 2 * inner_across;
    ev.own = {along2, across2, across2};
    ev.diff = {along2 + ref_along2 - 2 * inner_along, diff_across, diff_across};
    return ev;
}

// A 3x3x3 stencil's weights folded onto the voxels they read at a box past a face (as
// evaluate_stencil, component L at end p reads offsets (p + a - 1, b - 1, c - 1) in its own order,
// clamped): per component, |w|^2 in own and <w, the reference's w> in cross, the reference's
// folded weights dt and st along the edge and d1, d2 across it.
void fold_stencil(const GradientFilter& f, const FacePlace& place, double t, const Folded& dt, const Folded& st,
                  const Folded& d1, const Folded& d2, std::array<double, 3>& own, std::array<double, 3>& cross) {
    const auto& w = f.stencil;
    const std::size_t centre = std::size_t(-kFoldLow);
    for (int L = 0; L < 3; ++L) {
        double map[4][3][3] = {};  // offsets -1..2 along the edge, -1..1 across
        for (int p = 0; p < 2; ++p)
            for (int c = 0; c < 3; ++c)
                for (int b = 0; b < 3; ++b)
                    for (int a = 0; a < 3; ++a) {
                        const int o[3][3] = {
                            {p + a - 1, b - 1, c - 1}, {p + b - 1, a - 1, c - 1}, {p + b - 1, c - 1, a - 1}};
                        const long x = place.axes[0].clamped(o[L][0]), y = place.axes[1].clamped(o[L][1]),
                                   z = place.axes[2].clamped(o[L][2]);
                        map[x + 1][y + 1][z + 1] += (p == 0 ? 1 - t : t) * w[c][b][a];
                    }
        const Folded& along = L == 0 ? dt : st;
        for (int x = 0; x < 4; ++x)
            for (int y = 0; y < 3; ++y)
                for (int z = 0; z < 3; ++z) {
                    const double m = map[x][y][z];
                    if (m == 0) continue;
                    own[std::size_t(L)] += m * m;
                    const double ry = L == 1 ? d1[centre + std::size_t(y) - 1] : (y == 1 ? 1.0 : 0.0);
                    const double rz = L == 2 ? d2[centre + std::size_t(z) - 1] : (z == 1 ? 1.0 : 0.0);
                    cross[std::size_t(L)] += m * along[centre + std::size_t(x) - 1] * ry * rz;
                }
    }
}

// Vertices grouped by how near their edge lies to a face of the volume, in voxels (0 .. kReach, at
// kReach no filter reads past a face). Clamping at the faces makes the filters' bias there unlike
// their bias inside, so each group gets its own mean squared bias; neighbouring distances share a
// group until it holds kMinGroup vertices, so that no group's mean rests on a handful of noisy
// terms.
struct FaceGroups {
    std::vector<std::size_t> distance;  // each vertex's distance from the nearest face, voxels (at most kReach)
    std::vector<std::size_t> of;        // the group of each vertex
    std::vector<std::size_t> size;      // vertices in each group
    std::size_t count = 0;
};

constexpr std::size_t kMinGroup = 128;

FaceGroups face_groups(const Dims& dims, const std::vector<SurfaceVertex>& vertices) {
    std::array<std::size_t, kReach + 1> at{};
    std::vector<std::size_t> d(vertices.size());
    for (std::size_t v = 0; v < vertices.size(); ++v) ++at[d[v] = face_distance(dims, vertices[v])];
    std::array<std::size_t, kReach + 1> label{};
    std::size_t next = 0, open = 0;
    for (std::size_t k = 0; k < kReach; ++k) {
        label[k] = next;
        open += at[k];
        if (open >= kMinGroup) ++next, open = 0;
    }
    label[kReach] = next;  // the inside, with what is left open before it
    if (open + at[kReach] < kMinGroup && next > 0)
        for (std::size_t& l : label)
            if (l == next) l = next - 1;
    FaceGroups g;
    g.count = label[kReach] + 1;
    g.size.assign(g.count, 0);
    g.of.resize(vertices.size());
    for (std::size_t v = 0; v < vertices.size(); ++v) ++g.size[g.of[v] = label[d[v]]];
    g.distance = std::move(d);
    return g;
}

// Every filter's gradient at one vertex's box as extraction computes it, with its noise
// variances for white noise, and the reference's there: what the vertex pass and the rounding
// bootstrap both evaluate. Built once an estimate from the filters (Farid7 last); throws Error for
// a filter reaching past the box.
class BoxEvaluator {
public:
    // What evaluating every filter in one box takes, per thread.
    struct Scratch {
        Box box;
        std::vector<Reduced> reduced;
        std::vector<double> ys, zs, a_dt, b_st;
        std::vector<std::array<double, 6>> folded;  // per filter: own and difference variances (fold_at_faces)
        std::vector<std::array<double, 2>> along_d, along_s;    // per kernel: folded |w|^2 and <w, reference>
        std::vector<std::array<double, 6>> across_d, across_s;  // the same across 1 and 2, and w(0) there
    };
    // The reference at fraction t, with its squared weight norms along and across the edge, its
    // own noise variance per component (ref_var: along2, across2, across2 inside the volume), and
    // its weights' step across the edge (for the selection term). `folded`: the box reads past a
    // face and the variances are the folded ones in the scratch (fold_at_faces).
    struct AtT {
        Reference ref;
        double along2 = 0, across2 = 0, step = 0;
        std::array<double, 3> ref_var{};
        bool folded = false;
    };

    BoxEvaluator(const std::vector<GradientFilter>& all, const Vec3& spacing) : d0_(reference_across()), sp_(spacing) {
        for (const GradientFilter& f : all) {
            if (f.radius() > kReach)
                throw Error("filter " + f.name + " reaches " + std::to_string(f.radius()) +
                            " voxels; the risk estimate handles filters up to " + std::to_string(kReach));
            Prepared p{&f};
            if (f.separable) {
                std::size_t s = 0;
                while (s < smoothings_.size() && smoothings_[s].kernel.taps != f.smoothing.taps) ++s;
                if (s == smoothings_.size()) smoothings_.push_back({f.smoothing, 0});
                smoothings_[s].reach = std::max({smoothings_[s].reach, f.derivative.radius(), f.smoothing.radius()});
                p.smoothing = static_cast<int>(s);
                std::size_t d = 0;
                while (d < derivatives_.size() && derivatives_[d].taps != f.derivative.taps) ++d;
                if (d == derivatives_.size()) derivatives_.push_back(f.derivative);
                p.derivative = static_cast<int>(d);
                p.h0 = sum_squares(f.derivative), p.h1 = lag_one(f.derivative);
                p.s0 = sum_squares(f.smoothing), p.s1 = lag_one(f.smoothing);
                p.centre = f.smoothing.at(0);
                for (int m = -kReach; m <= kReach; ++m)
                    p.across_inner += tap(f.derivative, -m) * d0_[static_cast<std::size_t>(m + kReach)];
            }
            prep_.push_back(p);
        }
        for (double w : d0_) d0_2_ += w * w;
    }

    std::size_t size() const { return prep_.size(); }
    // Whether filter f's derivative kernel alone carries more than twice the noise of the
    // reference's (sum h^2 against sum D0^2): Goss's filters near the unnormalisable limit
    // (goss:2:5 and goss:2:9, 5.5x) and any cross smoothing of them.
    bool near_unnormalisable(std::size_t f) const {
        const Prepared& p = prep_[f];
        return p.filter->separable && p.h0 > 2 * d0_2_;
    }
    const Vec3& spacing() const { return sp_; }

    Scratch scratch() const {
        Scratch sc;
        sc.reduced.resize(smoothings_.size());
        sc.a_dt.resize(derivatives_.size());
        sc.b_st.resize(smoothings_.size());
        sc.folded.resize(prep_.size());
        sc.along_d.resize(derivatives_.size()), sc.across_d.resize(derivatives_.size());
        sc.along_s.resize(smoothings_.size()), sc.across_s.resize(smoothings_.size());
        return sc;
    }

    // The box's smoothings reduced and the inner products with the reference formed, once a box.
    AtT prepare(Scratch& sc, double t) const {
        for (std::size_t k = 0; k < smoothings_.size(); ++k)
            reduce(sc.box, smoothings_[k], sc.reduced[k], sc.ys, sc.zs);
        AtT a{reference_along(t)};
        for (std::size_t d = 0; d < derivatives_.size(); ++d) sc.a_dt[d] = inner_along(derivatives_[d], t, a.ref);
        for (std::size_t k = 0; k < smoothings_.size(); ++k) sc.b_st[k] = inner_across(smoothings_[k].kernel, t, a.ref);
        double st2 = 0;
        for (double w : a.ref.dt) a.along2 += w * w;
        for (double w : a.ref.st) st2 += w * w;
        a.across2 = st2 * d0_2_;
        a.ref_var = {a.along2, a.across2, a.across2};
        a.step = a.ref.dt[std::size_t(kReach + 1)] - a.ref.dt[std::size_t(kReach)];
        return a;
    }

    // Where the box reads past a face, the noise variances of every filter and of the reference
    // with their weights folded onto the voxels they read (fold): the filters read the volume
    // clamped, the reference continued, and each weight on a voxel is the sum of the weights
    // folded onto it. Every weight is a product of one function per local axis (for a stencil,
    // its 4 x 3 x 3 interpolated weights are folded directly), and clamping and reflection act
    // per axis, so the folding is per axis too. Checked against each weight's impulse response
    // through the faces (farid7, central+s2, zucker-hummel on a tilted plane, 20 vertices at each
    // distance from a face): equal to 4 digits. Unfolded, the difference's variance read 25 % low
    // where the edge lies in a face (the reference's reflected reads, 2 f(0) - f(n), double the
    // face voxel's weight) and 2-6 % high one to three voxels in (the reflection's reads
    // anticorrelate), and a filter's own variance read half its size at the face (farid7 0.0131
    // against 0.0245). The components' covariances, which folding makes nonzero, stay under 0.6 %
    // of the variance there and are left out.
    void fold_at_faces(const FacePlace& place, double t, Scratch& sc, AtT& a) const {
        const auto& ax = place.axes;
        auto folded_along = [&](bool reflect, auto&& w) { return fold(ax[0], -kReach, kReach + 1, reflect, w); };
        auto folded_across = [&](std::size_t L, bool reflect, auto&& w) {
            return fold(ax[L], -kReach, kReach, reflect, w);
        };
        auto d0 = [&](int o) { return d0_[std::size_t(o + kReach)]; };
        const Folded dt = folded_along(true, [&](int o) { return a.ref.dt[std::size_t(o + kReach)]; });
        const Folded st = folded_along(true, [&](int o) { return a.ref.st[std::size_t(o + kReach)]; });
        const Folded d1 = folded_across(1, true, d0), d2 = folded_across(2, true, d0);
        const double st2 = folded_dot(st, st);
        a.ref_var = {folded_dot(dt, dt), st2 * folded_dot(d1, d1), st2 * folded_dot(d2, d2)};
        a.folded = true;
        const std::size_t centre = std::size_t(-kFoldLow);
        // A kernel's folded weights across: |w|^2, <w, D0> and w(0), across 1 then across 2.
        auto across = [&](auto&& w) {
            const Folded x1 = folded_across(1, false, w), x2 = folded_across(2, false, w);
            return std::array<double, 6>{folded_dot(x1, x1), folded_dot(x1, d1), x1[centre],
                                         folded_dot(x2, x2), folded_dot(x2, d2), x2[centre]};
        };
        for (std::size_t d = 0; d < derivatives_.size(); ++d) {
            const Kernel& h = derivatives_[d];
            const Folded w = folded_along(false, [&](int o) { return (1 - t) * tap(h, -o) + t * tap(h, 1 - o); });
            sc.along_d[d] = {folded_dot(w, w), folded_dot(w, dt)};
            sc.across_d[d] = across([&](int o) { return tap(h, -o); });
        }
        for (std::size_t k = 0; k < smoothings_.size(); ++k) {
            const Kernel& sm = smoothings_[k].kernel;
            const Folded w = folded_along(false, [&](int o) { return (1 - t) * tap(sm, o) + t * tap(sm, o - 1); });
            sc.along_s[k] = {folded_dot(w, w), folded_dot(w, st)};
            sc.across_s[k] = across([&](int o) { return tap(sm, o); });
        }
        for (std::size_t f = 0; f < prep_.size(); ++f) {
            const Prepared& p = prep_[f];
            std::array<double, 3> own{}, cross{};  // |w|^2 and <w, reference's w> per component
            if (p.filter->separable) {
                const auto& A = sc.along_d[std::size_t(p.derivative)];
                const auto& B = sc.along_s[std::size_t(p.smoothing)];
                const auto& H = sc.across_d[std::size_t(p.derivative)];
                const auto& S = sc.across_s[std::size_t(p.smoothing)];
                own = {A[0] * S[0] * S[3], B[0] * H[0] * S[3], B[0] * S[0] * H[3]};
                cross = {A[1] * S[2] * S[5], B[1] * H[1] * S[5], B[1] * S[2] * H[4]};
            } else {
                fold_stencil(*p.filter, place, t, dt, st, d1, d2, own, cross);
            }
            std::array<double, 6>& g = sc.folded[f];
            for (std::size_t L = 0; L < 3; ++L) g[L] = own[L], g[3 + L] = own[L] + a.ref_var[L] - 2 * cross[L];
        }
    }

    Evaluation evaluate(std::size_t f, const Scratch& sc, const AtT& a, double t) const {
        const Prepared& p = prep_[f];
        return p.filter->separable
                   ? evaluate_separable(p, sc.reduced[static_cast<std::size_t>(p.smoothing)], t,
                                        sc.a_dt[static_cast<std::size_t>(p.derivative)],
                                        sc.b_st[static_cast<std::size_t>(p.smoothing)], a.along2, a.across2)
                   : evaluate_stencil(*p.filter, sc.box, t, a.ref, d0_, a.along2, a.across2);
    }

    // The reference's gradient (local axes, voxel units) from the voxels value(x, y, z) reads.
    template <class Value>
    std::array<double, 3> reference_gradient(const AtT& a, Value&& value) const {
        std::array<double, 3> gr{};
        for (int x = -kReach; x <= kReach + 1; ++x) {
            const std::size_t i = static_cast<std::size_t>(x + kReach);
            gr[0] += a.ref.dt[i] * value(x, 0, 0);
            double a1 = 0, a2 = 0;
            for (int m = -kReach; m <= kReach; ++m) {
                a1 += d0_[static_cast<std::size_t>(m + kReach)] * value(x, m, 0);
                a2 += d0_[static_cast<std::size_t>(m + kReach)] * value(x, 0, m);
            }
            gr[1] += a.ref.st[i] * a1;
            gr[2] += a.ref.st[i] * a2;
        }
        return gr;
    }

    // The reference's gradient from a box read clamped, the volume continued past its faces.
    std::array<double, 3> reference_through_faces(const AtT& a, const Box& box, const FacePlace& place) const {
        if (!place.past_faces) return reference_gradient(a, [&](int x, int y, int z) { return box.at(x, y, z); });
        return reference_gradient(a, [&](int x, int y, int z) { return continued(box, place, {x, y, z}); });
    }

    // Local axis L is volume axis (axis + L) % 3: physical units divide by its spacing.
    Vec3 physical(int axis, const std::array<double, 3>& g) const {
        Vec3 p;
        for (int L = 0; L < 3; ++L) {
            const int a = (axis + L) % 3;
            p[a] = g[static_cast<std::size_t>(L)] / sp_[a];
        }
        return p;
    }

    // The grid lines beside the edge (EdgeLines) in the box, read as the filters read it.
    EdgeLines edge_lines(const Box& box, double t) const {
        const Kernel& h = prep_.back().filter->derivative;  // Farid7's (it is last)
        EdgeLines l;
        double sum = 0;
        for (int x = -kReach; x <= kReach + 1; ++x) {
            const double u = (1 - t) * tap(h, -x) + t * tap(h, 1 - x);
            sum += u * (box.at(x, 1, 0) + box.at(x, -1, 0) + box.at(x, 0, 1) + box.at(x, 0, -1));
            l.variance += u * u / 4;
        }
        l.slope = sum / 4;
        return l;
    }

    // The selection's noise along the edge (SelectionTable) for noise sigma. Its ramp slope: the
    // lines' beside the edge, its noise removed (at least a tenth of its square kept). A slope that
    // reads the edge's own two voxels sees them as the crossing selected them, steeper along the
    // edge: the ramp's term from Farid7's slope there, or the reference's less its noise, came out
    // 0.27 on average against the clean field's 0.45 on the 80^3 sphere at 3 % (seed 7), and the
    // differences read 1.24x their model along the edge (`bench/experiments/risk_readings.patch`,
    // CLEANCASE). From the lines: 0.448 against 0.447 and 1.03x; 0.383 against 0.375 on the f32
    // metaballs at 5 % (0.234 before). On Marschner-Lobb's ripple the taps see too little of the
    // slope (80^3 at 3 %, seed 101: 0.37 against 0.22; 0.18 before).
    double selection_k(const EdgeLines& lines, double sigma) const {
        const double g2 = lines.slope * lines.slope;
        return built_once<SelectionTable>()(sigma / std::sqrt(std::max(g2 - sigma * sigma * lines.variance, 0.1 * g2)));
    }

    // Every filter evaluated in the prepared box, the selection term k added: body(f, evaluation).
    template <class Body>
    void evaluate_all(const Scratch& sc, const AtT& a, double t, double k, Body&& body) const {
        const std::size_t nf = prep_.size();
        for (std::size_t f = 0; f < nf; ++f) {
            Evaluation ev = evaluate(f, sc, a, t);
            if (a.folded) {
                const std::array<double, 6>& g = sc.folded[f];
                ev.own = {g[0], g[1], g[2]}, ev.diff = {g[3], g[4], g[5]};
            }
            ev.own[0] += k * ev.edge_step * ev.edge_step;
            ev.diff[0] += k * (ev.edge_step - a.step) * (ev.edge_step - a.step);
            body(f, ev);
        }
    }

private:
    std::vector<Smoothing> smoothings_;
    std::vector<Kernel> derivatives_;
    std::vector<Prepared> prep_;
    std::array<double, kAcross> d0_;
    double d0_2_ = 0;
    Vec3 sp_;
};

// The bias floor at one vertex (edge axis e, fraction t): every filter's squared difference from
// the reference, across the reference's direction, on the data's box smoothed (BoxSmoothing) into
// `smoothed`. Noise and rounding's sawtooth barely reach a difference there (the smoothing's
// response at pi is 1.5e-5), while the detail coarser than the smoothing keeps its bias: about a
// lower bound of each filter's squared bias (finer detail is lost, and with it bias), which holds
// where subtracting the noise from the data's differences loses the bias: on clean rounded data,
// the reference's rounding noise is ten times the smoothers' squared biases, and a noise level
// known to 15 % leaves nothing of them. (A bias the subtraction invents, where noise moves the
// surface by two voxels, a floor cannot remove.) Writes row[f] for every filter; false (row
// untouched) where the reference sees no slope.
bool bias_floor(const BoxEvaluator& boxes, const Box& data, BoxEvaluator::Scratch& smoothed, double t, int e,
                float* row) {
    built_once<BoxSmoothing>()(data, smoothed.box);
    const BoxEvaluator::AtT a = boxes.prepare(smoothed, t);
    const Vec3 reference =
        boxes.physical(e, boxes.reference_gradient(a, [&](int x, int y, int z) { return smoothed.box.at(x, y, z); }));
    const double length = std::sqrt(dot(reference, reference));
    if (!(length > 0)) return false;
    const Vec3 u = (1.0 / length) * reference;
    boxes.evaluate_all(smoothed, a, t, 0.0, [&](std::size_t f, const Evaluation& ev) {
        row[f] = float(perpendicular_energy(boxes.physical(e, ev.g) - reference, u));
    });
    return true;
}

// What the rounding bootstrap measured: each filter's factor on the white model's variance of its
// own noise and of its difference from the reference, and the reference's own; all 1 with no draws.
struct RoundingFactors {
    std::vector<double> own, difference;
    double reference = 1;
    std::size_t draws = 0;  // kept (0: not run)
};

// Rounded data whose noise is too weak to dither the rounding: the error is then a function
// of the value (a sawtooth of it), not white noise, and on a smooth field it aliases to the
// frequencies the local slope and curvature set, which the filters feel unlike sigma^2 |w|^2
// says (on the rolling u8 height field of evaluate_auto_filter, sharp filters 1.6x the
// predicted angle, and the smoothers' differences from the reference read as 2 deg of bias
// they do not have). So the noise gains are measured instead, by a parametric bootstrap: at
// every kRoundingEvery-th vertex the data's box is smoothed (BoxSmoothing: the field's slope
// and curvature, the sawtooth gone), shifted by a random fraction of a step, the added
// noise drawn (triangular, of its variance) and rounded as the data were; kept where its
// edge still crosses iso, every filter and the reference read the error field (rounded less
// smooth) at the crossing, exactly as they read the data. Their errors perpendicular to the
// surface, against what sigma^2 |w|^2 predicts at the same draws, give each filter's factor
// on its own noise variance and on its difference's (one draw a vertex, the same draws for
// every filter, summed in vertex order). The factors' common level is left to the refit of
// sigma in estimate_filter_risks (on the two u8 height fields the bootstrap's difference noise is 0.91x and
// 1.17x the data's, uniformly within 5 % over the candidates); a local quadratic fit in place
// of the smoothing matched the gentler field within 1 % but the wavier 1.36x, and its picks
// were worse (BENCHMARKS.md).
// g_ref are the reference's gradients at the vertices (physical units), selection_at the
// selection term there. Deterministic for any thread count.
template <class T>
RoundingFactors rounding_factors(const VolumeView<T>& view, double iso, const std::vector<SurfaceVertex>& vertices,
                                 const std::vector<Vec3>& g_ref, const std::vector<double>& selection_at,
                                 const BoxEvaluator& boxes, double sigma, double sigma_low, double value_step) {
    RoundingFactors out;
    const std::size_t nf = boxes.size(), nv = vertices.size();
    out.own.assign(nf, 1.0), out.difference.assign(nf, 1.0);
    const double step = std::abs(value_step), added2 = std::max(0.0, sigma_low * sigma_low - step * step / 12);
    if (!(step > 0) || added2 >= step * step) return out;
    const std::size_t draws = (nv + kRoundingEvery - 1) / kRoundingEvery;
    struct Draw {
        bool used = false;
        double reference = 0, reference_model = 0;
    };
    std::vector<Draw> drawn(draws);
    std::vector<double> own(draws * nf), own_model(draws * nf), diff(draws * nf), diff_model(draws * nf);
    const double added = std::sqrt(added2), s2 = sigma * sigma, level = view.offset, per_step = 1 / step;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, draws, 8), [&](const tbb::blocked_range<std::size_t>& r) {
        BoxEvaluator::Scratch sc = boxes.scratch();
        Box field;
        for (std::size_t m = r.begin(); m != r.end(); ++m) {
            const std::size_t v = m * kRoundingEvery;
            const SurfaceVertex& s = vertices[v];
            const int e = s.axis;
            const FacePlace place = face_place(view.dims, s);
            const double length = std::sqrt(dot(g_ref[v], g_ref[v]));
            if (!(length > 0)) continue;
            // The vertex pass read this box already; reading it again costs less than keeping 500
            // boxes (14 MB) for the draws.
            fill_box(view, s, sc.box);
            built_once<BoxSmoothing>()(sc.box, field);
            // Each draw seeded by its vertex alone: the draws do not depend on which thread makes them.
            SplitMix64 rng{0x6a09e667f3bcc909ull ^ (std::uint64_t(v) * kGoldenGamma)};
            auto noise = [&] { return added > 0 ? added * std::sqrt(6.0) * (rng.uniform() + rng.uniform() - 1) : 0.0; };
            // Halves round up (std::round's away from zero costs a call a voxel; the tie is
            // immaterial on a smoothed field).
            auto rounded = [&](double f) { return level + step * std::floor((f - level) * per_step + 0.5); };
            // The smoothed field shifted by up to half a step either way: kept where its rounded
            // (and noisy) edge still crosses iso, as the data's did.
            double t = -1, shift = 0;
            for (int attempt = 0; attempt < kRoundingAttempts && t < 0; ++attempt) {
                shift = step * (rng.uniform() - 0.5);
                const double f0 = field.at(0, 0, 0) + shift, f1 = field.at(1, 0, 0) + shift;
                const double a = rounded(f0 + noise()), b = rounded(f1 + noise());
                if ((a >= iso) == (b >= iso)) continue;
                t = std::clamp((iso - a) / (b - a), 0.0, 1.0);
                // The box becomes the error field: rounded (and noisy) less smooth.
                for (std::size_t i = 0; i < field.v.size(); ++i) {
                    const double f = field.v[i] + shift;
                    sc.box.v[i] = rounded(f + noise()) - f;
                }
                sc.box.at(0, 0, 0) = a - f0, sc.box.at(1, 0, 0) = b - f1;
            }
            if (t < 0) continue;
            // Read past the faces as the data are: the filters clamped, the reference continued.
            if (place.past_faces) clamp_past_faces(sc.box, place);
            BoxEvaluator::AtT a = boxes.prepare(sc, t);
            if (place.past_faces) boxes.fold_at_faces(place, t, sc, a);
            const Vec3 reference = boxes.physical(e, boxes.reference_through_faces(a, sc.box, place));
            const Vec3 u = (1.0 / length) * g_ref[v];
            auto perpendicular = [&](const Vec3& d) { return perpendicular_energy(d, u); };
            const std::array<double, 3> w = perpendicular_weights(u, e, boxes.spacing());
            drawn[m] = {true, perpendicular(reference), s2 * weighted(a.ref_var, w)};
            boxes.evaluate_all(sc, a, t, selection_at[v], [&](std::size_t f, const Evaluation& ev) {
                const Vec3 d = boxes.physical(e, ev.g);
                own[m * nf + f] = perpendicular(d);
                own_model[m * nf + f] = s2 * weighted(ev.own, w);
                diff[m * nf + f] = perpendicular(d - reference);
                diff_model[m * nf + f] = s2 * weighted(ev.diff, w);
            });
        }
    });
    double reference_sum = 0, reference_model_sum = 0;
    std::vector<double> sums(4 * nf, 0.0);
    for (std::size_t m = 0; m < draws; ++m) {
        if (!drawn[m].used) continue;
        ++out.draws;
        reference_sum += drawn[m].reference, reference_model_sum += drawn[m].reference_model;
        for (std::size_t f = 0; f < nf; ++f) {
            sums[4 * f] += own[m * nf + f], sums[4 * f + 1] += own_model[m * nf + f];
            sums[4 * f + 2] += diff[m * nf + f], sums[4 * f + 3] += diff_model[m * nf + f];
        }
    }
    // Too few draws measure nothing (a 2^3 volume keeps 2, whose errors can be exactly 0):
    // below kMinRoundingDraws, or if even the reference saw no error, the white model stays.
    if (out.draws < kMinRoundingDraws || !(reference_sum > 0)) {
        out.draws = 0;
        return out;
    }
    auto ratio = [](double measured, double model) { return model > 0 ? measured / model : 1.0; };
    out.reference = ratio(reference_sum, reference_model_sum);
    for (std::size_t f = 0; f < nf; ++f) {
        out.own[f] = ratio(sums[4 * f], sums[4 * f + 1]);
        out.difference[f] = ratio(sums[4 * f + 2], sums[4 * f + 3]);
    }
    return out;
}

}  // namespace

std::vector<SurfaceVertex> sample_surface_vertices(const Volume& volume, double iso, std::size_t max_vertices) {
    std::vector<SurfaceVertex> kept;
    if (max_vertices == 0) return kept;
    // Of all the crossings, every n-th: each marching-cubes vertex is equally likely to be kept --
    // those on the volume's faces too, where clamping costs the filters most (a lattice of grid
    // lines offset from the faces never sampled them) -- and the crossings are never all held:
    // counted row by row, they are then walked only in the rows that hold a kept one.
    visit(volume, [&](const auto& view) {
        const InsideMask mask = inside_mask(view, iso);
        const std::vector<std::uint32_t> counts = crossings_per_row(mask);
        std::size_t total = 0;
        for (std::uint32_t c : counts) total += c;
        const std::size_t keep = std::min(total, max_vertices);
        if (keep == 0) return;
        kept.reserve(keep);
        auto target = [&](std::size_t m) { return static_cast<std::size_t>(double(m) * double(total) / double(keep)); };
        std::size_t n = 0, next = target(0);  // crossings passed, and the index of the next one kept
        const std::size_t strides[3] = {1, view.sy, view.sz};
        // The kept crossings of one row, in order.
        auto keep_in_row = [&](int e, std::size_t j, std::size_t k) {
            for (std::size_t w = 0; w < mask.words; ++w) {
                const std::uint64_t x = crossing_word(mask, e, j, k, w);
                const std::size_t c = static_cast<std::size_t>(std::popcount(x));
                while (kept.size() < keep && next < n + c) {
                    std::uint64_t y = x;  // the (next - n)-th set bit of x
                    for (std::size_t skip = next - n; skip > 0; --skip) y &= y - 1;
                    const std::size_t i = 64 * w + static_cast<std::size_t>(std::countr_zero(y));
                    const std::size_t p = i + view.sy * j + view.sz * k;
                    const double a = view.scale * static_cast<double>(view.data[p]) + view.offset;
                    const double b = view.scale * static_cast<double>(view.data[p + strides[e]]) + view.offset;
                    kept.push_back({i, j, k, e, std::clamp((iso - a) / (b - a), 0.0, 1.0)});
                    next = kept.size() < keep ? target(kept.size()) : SIZE_MAX;
                }
                n += c;
            }
        };
        const Dims& d = view.dims;
        for (int e = 0; e < 3 && kept.size() < keep; ++e) {
            const auto [rows_j, rows_k] = edge_rows(d, e);
            for (std::size_t k = 0; k < rows_k; ++k)
                for (std::size_t j = 0; j < rows_j; ++j) {
                    const std::uint32_t in_row = counts[(std::size_t(e) * d[2] + k) * d[1] + j];
                    if (next < n + in_row) keep_in_row(e, j, k);
                    else n += in_row;  // no kept crossing in this row
                }
        }
    });
    return kept;
}

RiskEstimate estimate_filter_risks(const Volume& volume, double iso, const std::vector<SurfaceVertex>& vertices,
                                   const std::vector<GradientFilter>& filters, double sigma, double sigma_low,
                                   double value_step) {
    RiskEstimate out;
    out.sigma = sigma;
    out.risks.resize(filters.size());
    out.vertices = vertices.size();
    if (vertices.empty() || filters.empty()) return out;

    // The filters, and Farid7 last: the low-noise direction and slope the errors are measured against.
    std::vector<GradientFilter> all = filters;
    all.push_back(make_filter(parse_filter("farid7")));
    const BoxEvaluator boxes(all, volume.spacing);

    const std::size_t nf = all.size(), nv = vertices.size();
    // Per vertex and filter: the filter's gradient (physical units) and the noise variances of it
    // and of its difference from the reference, per unit sigma^2 in voxel units, per component
    // (the components' weights are orthogonal, odd along their own axis and even across, so the
    // covariance is diagonal; past a face, folded, nearly so: BoxEvaluator::fold_at_faces).
    // Stored as floats, the difference from the reference rather than the gradient: the passes
    // below read every entry several times, and at 56 bytes a filter and vertex in doubles those
    // reads, not arithmetic, set their pace (the estimate's figures need far less than float's 7
    // digits; the difference keeps them relative to itself). What the bias pass reads sits apart (Shares):
    // the energy pass's results, the own variance projected across the surface direction among them,
    // so that the bias pass, which reads each entry three times, reads 20 bytes of it, not 28.
    struct Sampled {
        std::array<float, 3> d;     // g_F - g_R, physical units
        std::array<float, 3> diff;  // the difference's noise variances per component
        std::array<float, 3> own;   // the filter's own noise variances per component
    };
    struct Shares {
        float own;             // the filter's own noise variance across the surface direction
        float x, gain, gain2;  // perpendicular difference energy, its noise gain, and the trace of
                               // the squared perpendicular noise covariance (all four: the energy pass)
        float bias2;           // the squared bias the estimate settles on (the bias pass)
    };
    // Every entry is written before it is read. About 10 MB in all (56 bytes a filter and vertex),
    // on huge pages: on a virtual machine each first touch of a 4 KiB page costs ~10 us (five
    // arrays on small pages cost 1,000 faults, 10 ms).
    const std::shared_ptr<void> at_memory = uninitialized_buffer(nf * nv * sizeof(Sampled));
    Sampled* const at = static_cast<Sampled*>(at_memory.get());
    const std::shared_ptr<void> shares_memory = uninitialized_buffer(nf * nv * sizeof(Shares));
    Shares* const shares = static_cast<Shares*>(shares_memory.get());
    auto difference = [&](std::size_t f, std::size_t v) {
        const std::array<float, 3>& d = at[f * nv + v].d;
        return Vec3{double(d[0]), double(d[1]), double(d[2])};
    };
    std::vector<Vec3> g_ref(nv);
    std::vector<std::array<double, 3>> ref_gain(nv);  // the reference's own variance per component
    const Vec3 sp = volume.spacing;
    std::vector<double> selection_at(nv);
    const FaceGroups groups = face_groups(volume.dims, vertices);
    // The bias floor (bias_floor) at every kFloorEvery-th vertex whose box lies inside the volume:
    // per such vertex, a row of nf. Where the box reaches past a face, the face voxels repeated
    // there and smoothed into the box would bend what the filters read (on a tilted plane, exact
    // for every filter inside the volume, central's estimate rose from 1.21 to 1.34 deg).
    const std::size_t floors = (nv + kFloorEvery - 1) / kFloorEvery;
    std::vector<float> floor_b2(floors * nf), floor_shrunk(floors * nf);
    std::vector<char> floor_held(floors, 0);
    // What a rise at the floor's vertices stands for: the vertices each one samples. Where no floor
    // is held (a box past a face) the rise counts as 0, as a lower bound should.
    const double per_sampled = double(nv) / double(floors);  // nv > 0 here
    // Whether vertex v holds a floor (its row is then v / kFloorEvery).
    auto holds_floor = [&](std::size_t v) { return v % kFloorEvery == 0 && floor_held[v / kFloorEvery]; };
    // The floor the bias pass last settled on at vertex v (floor_shrunk), 0 where none is held.
    auto floor_of = [&](std::size_t f, std::size_t v) {
        return holds_floor(v) ? double(floor_shrunk[v / kFloorEvery * nf + f]) : 0.0;
    };
    RoundingFactors rounding;
    visit(volume, [&](const auto& view) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 32), [&](const tbb::blocked_range<std::size_t>& r) {
            BoxEvaluator::Scratch sc = boxes.scratch(), smoothed = boxes.scratch();
            for (std::size_t v = r.begin(); v != r.end(); ++v) {
                const SurfaceVertex& s = vertices[v];
                fill_box(view, s, sc.box);
                const FacePlace place = face_place(view.dims, s);
                BoxEvaluator::AtT a = boxes.prepare(sc, s.t);
                if (place.past_faces) boxes.fold_at_faces(place, s.t, sc, a);
                ref_gain[v] = a.ref_var;
                // The reference reads the volume continued beyond its faces (the filters read it
                // clamped, as extraction does): near a face it is then still the gradient there.
                const int e = s.axis;
                const std::array<double, 3> gr = boxes.reference_through_faces(a, sc.box, place);
                g_ref[v] = boxes.physical(e, gr);
                selection_at[v] = boxes.selection_k(boxes.edge_lines(sc.box, s.t), sigma);
                boxes.evaluate_all(sc, a, s.t, selection_at[v], [&](std::size_t f, const Evaluation& ev) {
                    const Vec3 d = boxes.physical(e, ev.g) - g_ref[v];
                    at[f * nv + v] = {{float(d[0]), float(d[1]), float(d[2])},
                                      {float(ev.diff[0]), float(ev.diff[1]), float(ev.diff[2])},
                                      {float(ev.own[0]), float(ev.own[1]), float(ev.own[2])}};
                });
                if (v % kFloorEvery == 0 && groups.distance[v] >= std::size_t(kReach)) {
                    const std::size_t m = v / kFloorEvery;
                    floor_held[m] = bias_floor(boxes, sc.box, smoothed, s.t, e, &floor_b2[m * nf]);
                }
            }
        });
        rounding = rounding_factors(view, iso, vertices, g_ref, selection_at, boxes, sigma, sigma_low, value_step);
    });
    if (rounding.draws > 0) {
        for (std::size_t f = 0; f < nf; ++f)
            for (std::size_t v = 0; v < nv; ++v) {
                for (float& x : at[f * nv + v].own) x *= float(rounding.own[f]);
                for (float& x : at[f * nv + v].diff) x *= float(rounding.difference[f]);
            }
        for (auto& gains : ref_gain)
            for (double& x : gains) x *= rounding.reference;
    }
    out.rounding_draws = rounding.draws;
    for (std::size_t f = 0; f < filters.size(); ++f)
        out.risks[f].noise_factor = rounding.draws > 0 ? rounding.own[f] : 1.0;

    const MeanAngleTable& h = built_once<MeanAngleTable>();
    const double deg = 180.0 / kPi;
    // Per vertex: the surface direction, the squared slope, and the perpendicular noise trace's
    // weights of each component's variance (perpendicular_weights), physical units.
    std::vector<Vec3> dir(nv);
    std::vector<double> slope2(nv);
    std::vector<std::array<double, 3>> perp_w(nv);
    // And the weights of the squared trace of that perpendicular covariance: for variances c per
    // component (before the spacing), c0^2 q0 + c1^2 q1 + c2^2 q2 + c0 c1 q3 + c0 c2 q4 + c1 c2 q5.
    std::vector<std::array<double, 6>> square_w(nv);
    struct Scaled {
        double noise, bias;  // what turns the own noise variance and a squared bias into the table's T
    };
    std::vector<Scaled> scaled(nv);
    auto inverse_square = [&](int a) { return 1.0 / (sp[a] * sp[a]); };
    auto parallel_filters = [&](auto&& body) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, filters.size()),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t f = r.begin(); f != r.end(); ++f) body(f);
                          });
    };
    std::vector<double> own_gain(filters.size()), total(filters.size()), floor_added(filters.size());
    // Per candidate and group of vertices (FaceGroups): the sums the refit of the difference's
    // noise level reads.
    struct RefitSums {
        double e = 0, e2 = 0, eb = 0, g = 0;  // sum x, x^2, x b (b: a base's x) and the noise gain
    };
    // Over n vertices, the sum of squared deviations of x - c b, c the gains' ratio r.g / b.g, from
    // the sums of x, x^2 and x b (r) and of b and b^2 (b.e, b.e2): the spread of what sets a
    // candidate's energy apart from a base's, whose shared noise cancels.
    auto contrast_spread = [](const RefitSums& r, const RefitSums& b, double n) {
        const double c = b.g > 0 ? r.g / b.g : 0.0, d = r.e - c * b.e;
        return std::max(0.0, r.e2 - 2 * c * r.eb + c * c * b.e2 - d * d / n);
    };
    std::vector<std::array<RefitSums, kReach + 1>> refit_sums(filters.size());
    std::array<double, kReach + 1> level2{};  // the difference's refitted noise variance, per group
    // The surface direction and slope come from one filter: first Farid7 (the least noise), then
    // the filter that estimate ranks best (noise and detail balanced), until the ranking settles.
    std::size_t direction = nf - 1;
    double s2 = sigma * sigma;
    for (int pass = 0; pass < 3; ++pass) {
        for (std::size_t v = 0; v < nv; ++v) {
            const Vec3 g = difference(direction, v) + g_ref[v];
            const double len = std::sqrt(dot(g, g));
            dir[v] = len > 0 ? (1.0 / len) * g : Vec3{0, 0, 0};
            const int e = vertices[v].axis, a1 = (e + 1) % 3, a2 = (e + 2) % 3;
            perp_w[v] = perpendicular_weights(dir[v], e, sp);
            // The covariance is diagonal in the edge's frame, C = diag(c0 i_e, c1 i_a1, c2 i_a2) with
            // i the inverse squared spacings; projected across the direction d by P = I - d d',
            // its squared trace is sum_ab C_a C_b P_ab^2.
            auto p2 = [&](int a, int b) {
                const double p = (a == b ? 1.0 : 0.0) - dir[v][a] * dir[v][b];
                return p * p;
            };
            const double ie = inverse_square(e), i1 = inverse_square(a1), i2 = inverse_square(a2);
            square_w[v] = {ie * ie * p2(e, e),      i1 * i1 * p2(a1, a1),    i2 * i2 * p2(a2, a2),
                           2 * ie * i1 * p2(e, a1), 2 * ie * i2 * p2(e, a2), 2 * i1 * i2 * p2(a1, a2)};
        }
        auto variance_at = [&](double noise2) {
            for (std::size_t v = 0; v < nv; ++v) {
                const Sampled& o = at[direction * nv + v];
                const Vec3 g = difference(direction, v) + g_ref[v];
                const int e = vertices[v].axis;
                const double g2 = dot(g, g);
                const double own =
                    weighted(o.own, {inverse_square(e), inverse_square((e + 1) % 3), inverse_square((e + 2) % 3)});
                slope2[v] = std::max(g2 - noise2 * own, 0.1 * g2);
                if (groups.distance[v] < std::size_t(all[direction].radius())) {
                    // The filter reads past a face here and, clamped there, sees the slope too
                    // shallow (on a ramp, half of it at the face). The reference, reading the volume
                    // continued, does not: its slope along the direction, its noise share removed.
                    const double p = dot(g_ref[v], dir[v]);
                    double noise = 0;
                    for (int L = 0; L < 3; ++L) {
                        const int a = (e + L) % 3;
                        noise += ref_gain[v][std::size_t(L)] * inverse_square(a) * dir[v][a] * dir[v][a];
                    }
                    slope2[v] = std::max(p * p - noise2 * noise, 0.1 * p * p);
                }
            }
            // A floor on the slope keeps the few vertices where the surface is nearly flat in value
            // (saddles, the volume border) from dominating the ratios.
            std::vector<double> sorted = slope2;
            std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(nv / 2), sorted.end());
            const double median2 = sorted[nv / 2];
            for (double& g2 : slope2) g2 = std::max(g2, 0.05 * median2);
            return median2;
        };
        // Farid7's perpendicular difference energy at each vertex and its noise gain, summed per
        // group: the baseline each candidate's margin is measured from.
        std::vector<double> base_x(nv);
        std::array<RefitSums, kReach + 1> base{};
        for (std::size_t v = 0; v < nv; ++v) {
            const Sampled& o = at[(nf - 1) * nv + v];
            RefitSums& b = base[groups.of[v]];
            base_x[v] = perpendicular_energy(difference(nf - 1, v), dir[v]);
            b.e += base_x[v], b.e2 += base_x[v] * base_x[v];
            b.g += weighted(o.diff, perp_w[v]);
        }
        // Each candidate's perpendicular difference energy and its noise gain, summed over the vertices.
        parallel_filters([&](std::size_t f) {
            // One read of the filter's entries: the refit's margin measures each vertex's energy x
            // against Farid7's b scaled by the ratio c of the two gains, known only at the end, so
            // the sums of x, x^2 and x b are kept and sum (x - c b)^2 formed from them.
            std::array<RefitSums, kReach + 1>& sums = refit_sums[f];
            sums.fill(RefitSums{});
            double own = 0;
            for (std::size_t v = 0; v < nv; ++v) {
                const Sampled& o = at[f * nv + v];
                Shares& w = shares[f * nv + v];
                RefitSums& r = sums[groups.of[v]];
                const double xg = weighted(o.diff, perp_w[v]), own_perp = weighted(o.own, perp_w[v]);
                own += own_perp;
                const double x = perpendicular_energy(difference(f, v), dir[v]);
                r.e += x, r.e2 += x * x, r.eb += x * base_x[v], r.g += xg;
                const std::array<double, 6>& q = square_w[v];
                const double c0 = o.diff[0], c1 = o.diff[1], c2 = o.diff[2];
                w.own = float(own_perp), w.x = float(x), w.gain = float(xg);
                w.gain2 = float(c0 * c0 * q[0] + c1 * c1 * q[1] + c2 * c2 * q[2] + c0 * c1 * q[3] + c0 * c2 * q[4] +
                                c1 * c2 * q[5]);
            }
            own_gain[f] = own;
        });
        // sigma^2 is known only as well as the residual estimate (kSigmaUncertainty), and every
        // bias estimate subtracts sigma^2 times the large noise gain of the reference (whose
        // effective variance at the vertices also feels that vertices sit where the noisy values
        // cross iso). So the difference's noise level is refitted, within that uncertainty, to what
        // the differences show. Each candidate's energy / gain is that level plus its bias^2 / gain:
        // an upper bound on it, so the least is the tightest -- counted with kRefitMargin standard
        // errors of the candidate's own share, so that the least of a hundred estimates does not
        // fall below the level by chance (the bias of the lower quartile, an earlier rule, came from
        // the biased candidates it includes; two standard errors of the whole energy, the next,
        // over-subtracted on clean rounded data until every bias read 0). Only candidates whose own
        // noise is below the reference's count: their difference's noise is the reference's, whose
        // effective variance is what is refitted (filters near the unnormalisable limit, such as
        // goss:2:5, carry several times the reference's noise, and theirs does not feel the
        // crossing the same way). Nor do those whose derivative alone does (near_unnormalisable):
        // cross smoothing brings goss:2:5+s1.2's noise below the reference's, but the goss:2:5 and
        // goss:2:9 families read up to 7 % below their model on the sweep's spheres, and as the
        // least ratio one invented bias on every other candidate (evaluate_auto_filter sweep 10,
        // the flat sphere at relative noise 1.6, draw 6: goss:0:7+s2 at 1.30x farid7; all 180
        // runs 1.0017 against 1.0034 with them; no pick of the 168 case runs moved).
        // With white noise each group of vertices at one distance from the faces (FaceGroups) may
        // then raise its own level: next to a face the differences show more noise than even the
        // folded weights give (fold_at_faces), and an excess common to every candidate reads as
        // bias on all of them, and the pick among them follows its noise. Before the folding the
        // excess was 1.44x the model where the edge lies in a face, and on a tilted plane at
        // relative noise 1.6 it read 12-21 deg of bias on every smoother; with it, the groups'
        // own levels still keep the sweep's plane at relative noise 2.1 (draw 2) from a goss
        // smoother at 1.34x farid7's error (evaluate_auto_filter sweep).
        const double high2 = sigma * sigma, low2 = std::min(sigma_low, sigma) * std::min(sigma_low, sigma);
        double reference_gain = 0;
        for (std::size_t v = 0; v < nv; ++v) reference_gain += weighted(ref_gain[v], perp_w[v]);
        const double band = (1 + kSigmaUncertainty) * (1 + kSigmaUncertainty);
        auto all_groups = [&](const std::array<RefitSums, kReach + 1>& per_group) {
            RefitSums t;
            for (std::size_t k = 0; k < groups.count; ++k) {
                const RefitSums& r = per_group[k];
                t.e += r.e, t.e2 += r.e2, t.eb += r.eb, t.g += r.g;
            }
            return t;
        };
        // The candidates the refit weighs (the same for every group of vertices).
        std::vector<char> refits(filters.size());
        for (std::size_t f = 0; f < filters.size(); ++f)
            refits[f] =
                all_groups(refit_sums[f]).g > 0 && own_gain[f] <= reference_gain && !boxes.near_unnormalisable(f);
        // The least ratio over the candidates, from the sums over some vertices (sums_of(f), and
        // Farid7's b, over n vertices), clamped to the band.
        struct Level {
            double level2;
            std::size_t setter;  // the candidate whose bound set it (filters.size(): none)
        };
        auto refit = [&](auto&& sums_of, const RefitSums& b, std::size_t n) {
            double least = HUGE_VAL;
            std::size_t setter = filters.size();
            for (std::size_t f = 0; f < filters.size(); ++f) {
                const RefitSums r = sums_of(f);
                if (!refits[f] || !(r.g > 0)) continue;
                // The standard error of what sets this candidate's ratio apart from Farid7's: the
                // per-vertex energy less Farid7's scaled by the gains' ratio. The reference's own
                // noise energy, the bulk of every candidate's, is common to both and cancels there
                // (and from the bias estimates with the refitted level): only the candidate's own
                // share can make the least ratio fall below the level by chance.
                const double bound = (r.e + kRefitMargin * std::sqrt(contrast_spread(r, b, double(n)))) / r.g;
                if (bound < least) least = bound, setter = f;
            }
            if (!(least < HUGE_VAL && high2 > 0)) return Level{high2, filters.size()};
            return Level{std::clamp(least, low2 / band, high2 * band), setter};
        };
        const Level all_level = refit([&](std::size_t f) { return all_groups(refit_sums[f]); }, all_groups(base), nv);
        s2 = all_level.level2;
        level2.fill(s2);
        std::array<std::size_t, kReach + 1> setter;
        setter.fill(all_level.setter);
        // A group's own fit only raises its level: a group's least ratio rests on fewer vertices,
        // and lowered, the level shows every other candidate's misfit of the model as bias (on a
        // rounded tilted plane the inside's fit was 0.68x the level of all, and every estimate
        // doubled). Rounded data keep one level: the misfit at the faces is white noise's, and on
        // the clean rounded height field the nearest group's fit, 1.75x the level of all, held real
        // biases (central+s2 estimated 1.41 deg, measured 1.80).
        if (rounding.draws == 0 && groups.count > 1)
            for (std::size_t k = 0; k < groups.count; ++k) {
                const Level own = refit([&](std::size_t f) { return refit_sums[f][k]; }, base[k], groups.size[k]);
                if (own.level2 > s2) level2[k] = own.level2, setter[k] = own.setter;
            }
        out.sigma = std::sqrt(s2);
        const double median2 = variance_at(s2);
        out.surface_slope = std::sqrt(median2);
        const double min_spacing = std::min({sp[0], sp[1], sp[2]});
        out.relative_noise = median2 > 0 ? out.sigma / (std::sqrt(median2) * min_spacing) : 0.0;
        // What turns a filter's own variances and squared bias at a vertex into the table's T.
        for (std::size_t v = 0; v < nv; ++v) scaled[v] = {s2 / slope2[v], kBiasWeight / slope2[v]};
        parallel_filters([&](std::size_t f) {
            // The squared bias at each vertex, in gradient units: its excess energy x - level^2
            // gain (its group's refitted level), shrunk toward the mean excess of its group of
            // vertices (at one distance from the faces) as far as noise makes it uncertain
            // (empirical Bayes: the weight on the vertex's own excess is the spread of the true
            // biases over that spread plus the excess's noise variance). With noise the mean of the
            // group serves every vertex, since one vertex's excess is mostly noise; on clean data
            // each vertex keeps its own, which matters because the mean angle grows as the square
            // root of the squared bias: a bias concentrated on a few vertices (where the surface
            // meets a face at a grazing angle, say) costs far less mean angle than the same mean
            // squared bias spread evenly.
            const std::size_t G = groups.count;
            Shares* en = &shares[f * nv];
            auto excess = [&](std::size_t v) { return double(en[v].x) - level2[groups.of[v]] * double(en[v].gain); };
            // The variance of one vertex's excess from noise: x is the squared length of the
            // perpendicular bias b plus Gaussian noise of covariance C, so 2 tr(C^2) + 4 b'Cb,
            // the last taken as 2 |b|^2 tr C.
            auto noise_variance = [&](std::size_t v, double b2_mean) {
                const double n2 = level2[groups.of[v]];
                return 2 * n2 * n2 * double(en[v].gain2) + 2 * n2 * double(en[v].gain) * std::max(b2_mean, 0.0);
            };
            std::array<double, kReach + 1> mean{}, spread{}, noise2{};
            // Per group, the sums of this candidate's energies against its group's level setter's
            // (below: the standard error of the mean excess), where another candidate set it.
            std::array<RefitSums, kReach + 1> mine{}, setters{};
            for (std::size_t v = 0; v < nv; ++v) {
                const std::size_t k = groups.of[v], c = setter[k];
                mean[k] += excess(v);
                if (c == f || c >= filters.size()) continue;
                const double x = en[v].x, xc = shares[c * nv + v].x;
                mine[k].e += x, mine[k].e2 += x * x, mine[k].eb += x * xc, mine[k].g += en[v].gain;
                setters[k].e += xc, setters[k].e2 += xc * xc, setters[k].g += shares[c * nv + v].gain;
            }
            for (std::size_t k = 0; k < G; ++k) mean[k] /= double(groups.size[k]);
            for (std::size_t v = 0; v < nv; ++v) {
                const std::size_t k = groups.of[v];
                const double d = excess(v) - mean[k], n = noise_variance(v, mean[k]);
                spread[k] += d * d - n, noise2[k] += n * n;
            }
            // The spread of the biases themselves, per group: what the excesses spread beyond their
            // noise, less two standard errors of that sum were there no spread of biases at all (so
            // that noise does not pass for one). The excess is about exponential then (a squared
            // length in the plane), its squared deviation of variance 8 n^2 for noise variance n.
            std::array<double, kReach + 1> true_spread{};
            for (std::size_t k = 0; k < G; ++k)
                true_spread[k] = std::max(0.0, (spread[k] - 2 * std::sqrt(8 * noise2[k])) / double(groups.size[k]));
            // What each vertex's excess is shrunk toward: its group's mean, itself shrunk toward 0 as
            // far as noise makes the mean uncertain (positive-part James-Stein: the factor
            // 1 - se^2 / mean^2). The mean excess is the candidate's energy less the level's
            // setter's scaled by their gains' ratio, so its standard error is that contrast's: the
            // reference's own noise, common to both, cancels (where the band clamps the level, the
            // candidate of the least bound still serves: what moves one candidate's rank against
            // the others is what it does not share with them). Of that error only the share noise
            // makes counts, the share the vertices' shrinkage gives noise (1 - weight), since on
            // clean data the contrast spreads with the biases alone and their mean is what it is.
            // Where the surface moves by a voxel under the noise, the error is as large as a
            // smoother's whole noise variance, and an excess of under one standard error had read
            // as 8.6 deg of bias on Farid7 (80^3 sphere at 3 %, seed 404; on six other draws it
            // read none), enough to rank first the smoother it beats.
            std::array<double, kReach + 1> target = mean, noise_share{};
            for (std::size_t v = 0; v < nv; ++v) {
                const std::size_t k = groups.of[v];
                const double n = noise_variance(v, mean[k]);
                noise_share[k] += n > 0 ? n / (true_spread[k] + n) : 0.0;
            }
            for (std::size_t k = 0; k < G; ++k) {
                const double count = double(groups.size[k]);
                if (!(setters[k].g > 0) || !(mean[k] > 0) || count < 2) continue;
                const double se2 =
                    noise_share[k] / count * contrast_spread(mine[k], setters[k], count) / (count * (count - 1));
                target[k] = mean[k] * std::max(0.0, 1 - se2 / (mean[k] * mean[k]));
            }
            // And at the floor's vertices, the same with each squared bias raised to its floor:
            // the rise, over those vertices, is what the floor adds to the mean (nothing, and no
            // sampling noise, where every bias estimate is above its floor). Each floor is shrunk
            // as the excess it bounds is, toward its group's mean floor by the same weight: with
            // noise, every vertex's excess is its group's mean, and floors left to vary from vertex
            // to vertex would put back a spread of biases the shrinkage found no evidence for
            // (all 56 cases: 1.0094 / 1.0086 / 1.0092 on seeds 7 / 101 / 202 against 1.0106 /
            // 1.0101 / 1.0096 unshrunk; noisy f32 metaballs 1.075 to 1.000).
            std::array<double, kReach + 1> floor_mean{};
            std::array<std::size_t, kReach + 1> floor_count{};
            for (std::size_t m = 0; m < floors; ++m)
                if (floor_held[m]) {
                    const std::size_t k = groups.of[m * kFloorEvery];
                    floor_mean[k] += double(floor_b2[m * nf + f]), ++floor_count[k];
                }
            for (std::size_t k = 0; k < G; ++k)
                if (floor_count[k] > 0) floor_mean[k] /= double(floor_count[k]);
            double sum = 0, bias2_sum = 0, floor_rise = 0, floor_bias2_rise = 0;
            for (std::size_t v = 0; v < nv; ++v) {
                const std::size_t k = groups.of[v];
                const double n = noise_variance(v, mean[k]),
                             weight = n > 0 ? true_spread[k] / (true_spread[k] + n) : 1.0;
                const double bias2 = std::max(0.0, target[k] + weight * (excess(v) - mean[k]));
                en[v].bias2 = float(bias2);
                bias2_sum += bias2;
                const Shares& o = en[v];
                const Scaled& w = scaled[v];
                const double noise = double(o.own) * w.noise, risk = h(w.bias * bias2 + noise);
                sum += risk;
                if (!holds_floor(v)) continue;
                const std::size_t m = v / kFloorEvery;
                const double raised = weight * double(floor_b2[m * nf + f]) + (1 - weight) * floor_mean[k];
                floor_shrunk[m * nf + f] = float(raised);
                if (raised > bias2) floor_rise += h(w.bias * raised + noise) - risk, floor_bias2_rise += raised - bias2;
            }
            out.risks[f].bias2 = (bias2_sum + per_sampled * floor_bias2_rise) / double(nv);
            total[f] = sum + per_sampled * floor_rise;
            floor_added[f] = per_sampled * floor_rise;
        });
        std::size_t best = 0;
        for (std::size_t f = 1; f < filters.size(); ++f)
            if (total[f] < total[best]) best = f;
        if (best == direction) break;
        direction = best;
    }
    // The shares of the final estimate: bias alone and noise alone.
    parallel_filters([&](std::size_t f) {
        double noise = 0, bias = 0, bias_rise = 0;
        for (std::size_t v = 0; v < nv; ++v) {
            const Shares& o = shares[f * nv + v];
            const Scaled& w = scaled[v];
            noise += h(double(o.own) * w.noise);
            bias += h(w.bias * double(o.bias2));
            if (const double raised = floor_of(f, v); raised > double(o.bias2))
                bias_rise += h(w.bias * raised) - h(w.bias * double(o.bias2));
        }
        bias += per_sampled * bias_rise;
        FilterRisk& risk = out.risks[f];
        risk.error = deg * total[f] / double(nv);
        risk.noise_error = deg * noise / double(nv);
        risk.bias_error = deg * bias / double(nv);
        risk.floor_error = deg * floor_added[f] / double(nv);
    });
    return out;
}

}  // namespace isokit
