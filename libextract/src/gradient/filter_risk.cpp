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

struct Box {
    std::array<double, kAlong * kAcross * kAcross> v;
    double& at(int x, int y, int z) { return v[((x + kReach) * kAcross + (y + kReach)) * kAcross + (z + kReach)]; }
    double at(int x, int y, int z) const { return v[((x + kReach) * kAcross + (y + kReach)) * kAcross + (z + kReach)]; }
};

double sinc(double x) { return x == 0 ? 1.0 : std::sin(kPi * x) / (kPi * x); }
double sinc_derivative(double x) { return x == 0 ? 0.0 : (std::cos(kPi * x) - sinc(x)) / x; }
// The Kaiser window at any offset u (Goss's window, continued between the taps).
double window(double u, double log_i0_alpha) {
    const double s = u / kWindowHalf;
    if (std::abs(s) >= 1) return 0.0;
    return std::exp(log_bessel_i0(kReferenceAlpha * std::sqrt(1 - s * s)) - log_i0_alpha);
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

Reference reference_along(double t, double log_i0_alpha) {
    Reference r;
    double sum = 0, dsum = 0;
    for (int x = -kReach; x <= kReach + 1; ++x) {
        const std::size_t i = static_cast<std::size_t>(x + kReach);
        const double w = window(t - x, log_i0_alpha);
        r.st[i] = sinc(t - x) * w;
        r.dt[i] = sinc_derivative(t - x) * w;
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
    double h0 = 0, h1 = 0, s0 = 0, s1 = 0, centre = 0;  // sum h^2, sum h(n)h(n+1), same for s, s(0)
    double across_inner = 0;                            // sum_m h(-m) D0(m)
};

// Gradient components (local axes) at the vertex and the two squared weight norms of each: the
// filter's own (noise of the filter) and the difference with the reference (noise of the difference).
struct Evaluation {
    std::array<double, 3> g{};
    double own_along = 0, own_across = 0, diff_along = 0, diff_across = 0;
};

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
    }
    double operator()(double T) const {
        if (!(T > 0)) return 0.0;
        const double p = (std::log10(T) - kLogMin) / kStep;
        if (p <= 0) return table_[0] * std::sqrt(T / std::pow(10.0, kLogMin));  // proportional to sqrt(T)
        if (p >= kEntries - 1) return table_.back();
        const int i = static_cast<int>(p);
        const double f = p - i;
        return (1 - f) * table_[static_cast<std::size_t>(i)] + f * table_[static_cast<std::size_t>(i + 1)];
    }

private:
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
    std::array<double, kEntries> table_{};
};

const MeanAngleTable& mean_angle() {
    static const MeanAngleTable table;  // immutable once built
    return table;
}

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

// Every crossing word, axis by axis, rows in memory order: body(e, j, k, w, bits).
template <class Body>
void for_each_crossing_word(const InsideMask& m, Body&& body) {
    const Dims& d = m.dims;
    for (int e = 0; e < 3; ++e) {
        if (d[e] < 2) continue;
        const std::size_t kz = e == 2 ? d[2] - 1 : d[2], jy = e == 1 ? d[1] - 1 : d[1];
        for (std::size_t k = 0; k < kz; ++k)
            for (std::size_t j = 0; j < jy; ++j)
                for (std::size_t w = 0; w < m.words; ++w)
                    if (const std::uint64_t x = crossing_word(m, e, j, k, w)) body(e, j, k, w, x);
    }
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

// The voxel at grid point c, the volume continued beyond its faces by odd reflection about the
// face voxel (f(-n) = 2 f(0) - f(n), and likewise at the far face): the continuation keeps value and
// slope at the face, so the reference's derivative stays right next to it, where a clamped
// continuation would halve it. Reflected indices beyond a small volume's far face are clamped.
template <class T>
double continued(const VolumeView<T>& v, std::array<long, 3> c) {
    for (int a = 0; a < 3; ++a) {
        const long n = long(v.dims[a]);
        if (c[a] >= 0 && c[a] < n) continue;
        const long face = c[a] < 0 ? 0 : n - 1;
        std::array<long, 3> at_face = c, mirrored = c;
        at_face[a] = face;
        mirrored[a] = std::clamp(2 * face - c[a], 0L, n - 1);
        return 2 * continued(v, at_face) - continued(v, mirrored);
    }
    return v.scale *
               static_cast<double>(v.data[std::size_t(c[0]) + v.sy * std::size_t(c[1]) + v.sz * std::size_t(c[2])]) +
           v.offset;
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
    for (int x = -R; x <= R + 1; ++x)
        for (int a = -R; a <= R; ++a) {
            y[cell(x, a)] = symmetric_sum(s, r, [&](int n) { return box.at(x, a, n); });  // along local axis 2
            z[cell(x, a)] = symmetric_sum(s, r, [&](int n) { return box.at(x, n, a); });  // along local axis 1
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

Evaluation evaluate_separable(const Prepared& f, const Reduced& red, double t, const Reference& ref, double ref_along2,
                              double ref_across2) {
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
    ev.own_along = (same * f.h0 + cross * f.h1) * f.s0 * f.s0;
    ev.own_across = (same * f.s0 + cross * f.s1) * f.h0 * f.s0;
    // <filter, reference>: along the edge the interpolated derivative A(x) = (1-t) h(-x) + t h(1-x)
    // meets Dt; across it the interpolated smoothing B(x) = (1-t) s(x) + t s(x-1) meets St.
    const Kernel& s = f.filter->smoothing;
    double a_dt = 0, b_st = 0;
    const int reach = std::max(rd, s.radius());  // beyond it both interpolated kernels are zero
    for (int x = -reach; x <= reach + 1; ++x) {
        const std::size_t i = static_cast<std::size_t>(x + kReach);
        a_dt += ((1 - t) * tap(h, -x) + t * tap(h, 1 - x)) * ref.dt[i];
        b_st += ((1 - t) * tap(s, x) + t * tap(s, x - 1)) * ref.st[i];
    }
    ev.diff_along = ev.own_along + ref_along2 - 2 * a_dt * f.centre * f.centre;
    ev.diff_across = ev.own_across + ref_across2 - 2 * b_st * f.across_inner * f.centre;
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
                if (b == 1 && c == 1) inner_along += ka * ref.dt[static_cast<std::size_t>(x + kReach)];
                if (c == 1)
                    inner_across += kc * ref.st[static_cast<std::size_t>(x + kReach)] * d0[std::size_t(b - 1 + kReach)];
            }
    ev.own_along = along2;
    ev.own_across = across2;
    ev.diff_along = along2 + ref_along2 - 2 * inner_along;
    ev.diff_across = across2 + ref_across2 - 2 * inner_across;
    return ev;
}

// Vertices grouped by how near their edge lies to a face of the volume, in voxels (0 .. kReach, at
// kReach no filter reads past a face). Clamping at the faces makes the filters' bias there unlike
// their bias inside, so each group gets its own mean squared bias; neighbouring distances share a
// group until it holds kMinGroup vertices, so that no group's mean rests on a handful of noisy
// terms.
struct FaceGroups {
    std::vector<std::size_t> of;    // the group of each vertex
    std::vector<std::size_t> size;  // vertices in each group
    std::size_t count = 0;
};

constexpr std::size_t kMinGroup = 128;

FaceGroups face_groups(const Dims& dims, const std::vector<SurfaceVertex>& vertices) {
    auto distance = [&](const SurfaceVertex& s) {
        const std::size_t c[3] = {s.i, s.j, s.k};
        std::size_t d = kReach;
        for (int a = 0; a < 3; ++a) {
            const std::size_t far = dims[a] - 1 - c[a] - (a == s.axis ? 1 : 0);  // the edge's far end
            d = std::min({d, c[a], far});
        }
        return d;
    };
    std::array<std::size_t, kReach + 1> at{};
    std::vector<std::size_t> d(vertices.size());
    for (std::size_t v = 0; v < vertices.size(); ++v) ++at[d[v] = distance(vertices[v])];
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
    return g;
}

}  // namespace

std::vector<SurfaceVertex> sample_surface_vertices(const Volume& volume, double iso, std::size_t max_vertices) {
    std::vector<SurfaceVertex> kept;
    if (max_vertices == 0) return kept;
    // Of all the crossings, every n-th: each marching-cubes vertex is equally likely to be kept --
    // those on the volume's faces too, where clamping costs the filters most (a lattice of grid
    // lines offset from the faces never sampled them) -- and the crossings are never all held.
    visit(volume, [&](const auto& view) {
        const InsideMask mask = inside_mask(view, iso);
        std::size_t total = 0;
        for_each_crossing_word(mask, [&](int, std::size_t, std::size_t, std::size_t, std::uint64_t x) {
            total += static_cast<std::size_t>(std::popcount(x));
        });
        const std::size_t keep = std::min(total, max_vertices);
        if (keep == 0) return;
        kept.reserve(keep);
        auto target = [&](std::size_t m) { return static_cast<std::size_t>(double(m) * double(total) / double(keep)); };
        std::size_t n = 0, next = target(0);  // crossings passed, and the index of the next one kept
        const std::size_t strides[3] = {1, view.sy, view.sz};
        for_each_crossing_word(mask, [&](int e, std::size_t j, std::size_t k, std::size_t w, std::uint64_t x) {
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
        });
    });
    return kept;
}

RiskEstimate estimate_filter_risks(const Volume& volume, const std::vector<SurfaceVertex>& vertices,
                                   const std::vector<GradientFilter>& filters, double sigma, double sigma_low) {
    RiskEstimate out;
    out.sigma = sigma;
    out.risks.resize(filters.size());
    out.vertices = vertices.size();
    if (vertices.empty() || filters.empty()) return out;

    // The filters, and Farid7 last: the low-noise direction and slope the errors are measured against.
    std::vector<GradientFilter> all = filters;
    all.push_back(make_filter(parse_filter("farid7")));
    std::vector<Smoothing> smoothings;
    std::vector<Prepared> prep;
    const auto d0 = reference_across();
    const double log_i0_alpha = log_bessel_i0(kReferenceAlpha);
    for (const GradientFilter& f : all) {
        if (f.radius() > kReach)
            throw Error("filter " + f.name + " reaches " + std::to_string(f.radius()) +
                        " voxels; the risk estimate handles filters up to " + std::to_string(kReach));
        Prepared p{&f};
        if (f.separable) {
            std::size_t s = 0;
            while (s < smoothings.size() && smoothings[s].kernel.taps != f.smoothing.taps) ++s;
            if (s == smoothings.size()) smoothings.push_back({f.smoothing, 0});
            smoothings[s].reach = std::max({smoothings[s].reach, f.derivative.radius(), f.smoothing.radius()});
            p.smoothing = static_cast<int>(s);
            p.h0 = sum_squares(f.derivative), p.h1 = lag_one(f.derivative);
            p.s0 = sum_squares(f.smoothing), p.s1 = lag_one(f.smoothing);
            p.centre = f.smoothing.at(0);
            for (int m = -kReach; m <= kReach; ++m)
                p.across_inner += tap(f.derivative, -m) * d0[static_cast<std::size_t>(m + kReach)];
        }
        prep.push_back(p);
    }
    double d0_2 = 0;
    for (double w : d0) d0_2 += w * w;

    const std::size_t nf = all.size(), nv = vertices.size();
    // Per vertex and filter: the filter's gradient (physical units) and the noise variances of it
    // and of its difference from the reference, per unit sigma^2 in voxel units, along the edge's
    // axis and across it (the components' weights are orthogonal, odd along their own axis and
    // even across, so the covariance is diagonal).
    struct Sampled {
        Vec3 g;
        double own_along, own_across, diff_along, diff_across;
    };
    // Every entry is written below. About 10 MB, on huge pages: on a virtual machine its 2,500
    // first touches on 4 KiB pages cost ~25 ms, as much as the rest of the estimate.
    const std::shared_ptr<void> at_memory = uninitialized_buffer(nf * nv * sizeof(Sampled));
    Sampled* const at = static_cast<Sampled*>(at_memory.get());
    std::vector<Vec3> g_ref(nv);
    std::vector<std::array<double, 2>> ref_gain(nv);  // the reference's own variance along and across
    const Vec3 sp = volume.spacing;
    visit(volume, [&](const auto& view) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 32), [&](const tbb::blocked_range<std::size_t>& r) {
            Box box;
            std::vector<Reduced> reduced(smoothings.size());
            std::vector<double> ys, zs;
            for (std::size_t v = r.begin(); v != r.end(); ++v) {
                const SurfaceVertex& s = vertices[v];
                fill_box(view, s, box);
                for (std::size_t k = 0; k < smoothings.size(); ++k) reduce(box, smoothings[k], reduced[k], ys, zs);
                const Reference ref = reference_along(s.t, log_i0_alpha);
                double ref_along2 = 0, st2 = 0;
                for (double w : ref.dt) ref_along2 += w * w;
                for (double w : ref.st) st2 += w * w;
                const double ref_across2 = st2 * d0_2;
                ref_gain[v] = {ref_along2, ref_across2};
                // The reference reads the volume continued beyond its faces (the filters read it
                // clamped, as extraction does): near a face it is then still the gradient there.
                const int e = s.axis, e1 = (e + 1) % 3, e2 = (e + 2) % 3;
                const long base[3] = {long(s.i), long(s.j), long(s.k)};
                auto value = [&](int x, int y, int z) {
                    std::array<long, 3> c;
                    c[e] = base[e] + x, c[e1] = base[e1] + y, c[e2] = base[e2] + z;
                    if (c[0] >= 0 && c[1] >= 0 && c[2] >= 0 && c[0] < long(view.dims[0]) && c[1] < long(view.dims[1]) &&
                        c[2] < long(view.dims[2]))
                        return box.at(x, y, z);
                    return continued(view, c);
                };
                std::array<double, 3> gr{};
                for (int x = -kReach; x <= kReach + 1; ++x) {
                    const std::size_t i = static_cast<std::size_t>(x + kReach);
                    gr[0] += ref.dt[i] * value(x, 0, 0);
                    double a1 = 0, a2 = 0;
                    for (int m = -kReach; m <= kReach; ++m) {
                        a1 += d0[static_cast<std::size_t>(m + kReach)] * value(x, m, 0);
                        a2 += d0[static_cast<std::size_t>(m + kReach)] * value(x, 0, m);
                    }
                    gr[1] += ref.st[i] * a1;
                    gr[2] += ref.st[i] * a2;
                }
                // Local axis L is volume axis (axis + L) % 3: physical units divide by its spacing.
                auto physical = [&](const std::array<double, 3>& g) {
                    Vec3 p;
                    for (int L = 0; L < 3; ++L) {
                        const int a = (s.axis + L) % 3;
                        p[a] = g[static_cast<std::size_t>(L)] / sp[a];
                    }
                    return p;
                };
                g_ref[v] = physical(gr);
                for (std::size_t f = 0; f < nf; ++f) {
                    const Evaluation ev =
                        prep[f].filter->separable
                            ? evaluate_separable(prep[f], reduced[static_cast<std::size_t>(prep[f].smoothing)], s.t,
                                                 ref, ref_along2, ref_across2)
                            : evaluate_stencil(*prep[f].filter, box, s.t, ref, d0, ref_along2, ref_across2);
                    at[f * nv + v] = {physical(ev.g), ev.own_along, ev.own_across, ev.diff_along, ev.diff_across};
                }
            }
        });
    });

    const MeanAngleTable& h = mean_angle();
    const double deg = 180.0 / kPi;
    // Per vertex: the surface direction, the squared slope, and the perpendicular noise trace's
    // weights of a variance along the edge's axis (along) and across it (across), physical units.
    std::vector<Vec3> dir(nv);
    std::vector<double> slope2(nv), along_w(nv), across_w(nv);
    auto inverse_square = [&](int a) { return 1.0 / (sp[a] * sp[a]); };
    auto parallel_filters = [&](auto&& body) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, filters.size()),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t f = r.begin(); f != r.end(); ++f) body(f);
                          });
    };
    std::vector<double> energy(filters.size()), energy_margin(filters.size()), gain(filters.size()),
        own_gain(filters.size()), total(filters.size());
    const FaceGroups groups = face_groups(volume.dims, vertices);
    std::vector<double> group_energy(filters.size() * groups.count), group_gain(filters.size() * groups.count),
        group_bias2(filters.size() * groups.count);
    // The surface direction and slope come from one filter: first Farid7 (the least noise), then
    // the filter that estimate ranks best (noise and detail balanced), until the ranking settles.
    std::size_t direction = nf - 1;
    double s2 = sigma * sigma;
    for (int pass = 0; pass < 3; ++pass) {
        for (std::size_t v = 0; v < nv; ++v) {
            const Vec3& g = at[direction * nv + v].g;
            const double len = std::sqrt(dot(g, g));
            dir[v] = len > 0 ? (1.0 / len) * g : Vec3{0, 0, 0};
            const int e = vertices[v].axis, a1 = (e + 1) % 3, a2 = (e + 2) % 3;
            along_w[v] = (1 - dir[v][e] * dir[v][e]) * inverse_square(e);
            across_w[v] =
                (1 - dir[v][a1] * dir[v][a1]) * inverse_square(a1) + (1 - dir[v][a2] * dir[v][a2]) * inverse_square(a2);
        }
        auto variance_at = [&](double noise2) {
            for (std::size_t v = 0; v < nv; ++v) {
                const Sampled& d = at[direction * nv + v];
                const int e = vertices[v].axis;
                const double g2 = dot(d.g, d.g);
                const double own = d.own_along * inverse_square(e) +
                                   d.own_across * (inverse_square((e + 1) % 3) + inverse_square((e + 2) % 3));
                slope2[v] = std::max(g2 - noise2 * own, 0.1 * g2);
            }
            // A floor on the slope keeps the few vertices where the surface is nearly flat in value
            // (saddles, the volume border) from dominating the ratios.
            std::vector<double> sorted = slope2;
            std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(nv / 2), sorted.end());
            const double median2 = sorted[nv / 2];
            for (double& g2 : slope2) g2 = std::max(g2, 0.05 * median2);
            return median2;
        };
        // Farid7's perpendicular difference energy at each vertex and its noise gain: the baseline
        // each candidate's margin is measured from.
        std::vector<double> base_x(nv);
        double base_gain = 0;
        for (std::size_t v = 0; v < nv; ++v) {
            const Sampled& o = at[(nf - 1) * nv + v];
            const Vec3 base = o.g - g_ref[v];
            const double along = dot(base, dir[v]);
            base_x[v] = dot(base, base) - along * along;
            base_gain += o.diff_along * along_w[v] + o.diff_across * across_w[v];
        }
        // Each candidate's perpendicular difference energy and its noise gain, summed over the vertices.
        parallel_filters([&](std::size_t f) {
            // The gains first: the margin below measures each vertex against Farid7's energy
            // scaled by the ratio of the two gains.
            double g = 0, own = 0;
            double* ge = &group_energy[f * groups.count];
            double* gg = &group_gain[f * groups.count];
            std::fill(ge, ge + groups.count, 0.0);
            std::fill(gg, gg + groups.count, 0.0);
            for (std::size_t v = 0; v < nv; ++v) {
                const Sampled& o = at[f * nv + v];
                const double xg = o.diff_along * along_w[v] + o.diff_across * across_w[v];
                g += xg, gg[groups.of[v]] += xg;
                own += o.own_along * along_w[v] + o.own_across * across_w[v];
            }
            const double to_base = base_gain > 0 ? g / base_gain : 0.0;
            double e = 0, d = 0, d2 = 0;
            for (std::size_t v = 0; v < nv; ++v) {
                const Vec3 diff = at[f * nv + v].g - g_ref[v];
                const double along = dot(diff, dir[v]);
                const double x = dot(diff, diff) - along * along;
                const double y = x - base_x[v] * to_base;
                e += x, d += y, d2 += y * y;
                ge[groups.of[v]] += x;
            }
            energy[f] = e, gain[f] = g, own_gain[f] = own;
            // Two standard errors of what sets this candidate's ratio energy / gain apart from
            // Farid7's: the per-vertex energy less Farid7's scaled by the gains' ratio. The
            // reference's own noise energy, the bulk of every candidate's, is common to both and
            // cancels there, and from the bias estimates with the refitted sigma^2; only the
            // candidate's own share can make the least ratio fall below the effective variance by
            // chance.
            energy_margin[f] = 2 * std::sqrt(std::max(0.0, d2 - d * d / double(nv)));
        });
        // sigma^2 is known only as well as the residual estimate (kSigmaUncertainty), and every
        // bias estimate subtracts sigma^2 times the large noise gain of the reference (whose
        // effective variance at the vertices also feels that vertices sit where the noisy values
        // cross iso). So sigma^2 is refitted, within that uncertainty, to what the differences show.
        // Each candidate's energy / gain is sigma^2 plus its bias^2 / gain: an upper bound on the
        // effective noise variance, so the least is the tightest -- counted with two standard
        // errors of its own share (energy_margin), so that the least of a hundred estimates does
        // not fall below the variance by chance (the bias of the lower quartile, an earlier rule,
        // came from the biased candidates it includes; two standard errors of the whole energy,
        // the next, over-subtracted on clean rounded data until every bias read 0). Only
        // candidates whose own noise is below the reference's count: their difference's noise is the reference's, whose
        // effective variance is what is refitted (filters near the unnormalisable limit, such as
        // goss:2:5, carry several times the reference's noise, and theirs does not feel the
        // crossing the same way).
        const double high2 = sigma * sigma, low2 = std::min(sigma_low, sigma) * std::min(sigma_low, sigma);
        double reference_gain = 0;
        for (std::size_t v = 0; v < nv; ++v)
            reference_gain += ref_gain[v][0] * along_w[v] + ref_gain[v][1] * across_w[v];
        std::vector<double> ratios;
        for (std::size_t f = 0; f < filters.size(); ++f)
            if (gain[f] > 0 && own_gain[f] <= reference_gain)
                ratios.push_back((energy[f] + energy_margin[f]) / gain[f]);
        const double band = (1 + kSigmaUncertainty) * (1 + kSigmaUncertainty);
        s2 = high2;
        if (!ratios.empty() && high2 > 0)
            s2 = std::clamp(*std::min_element(ratios.begin(), ratios.end()), low2 / band, high2 * band);
        out.sigma = std::sqrt(s2);
        const double median2 = variance_at(s2);
        out.surface_slope = std::sqrt(median2);
        const double min_spacing = std::min({sp[0], sp[1], sp[2]});
        out.relative_noise = median2 > 0 ? out.sigma / (std::sqrt(median2) * min_spacing) : 0.0;
        parallel_filters([&](std::size_t f) {
            // The squared bias, in gradient units, spread evenly over each group of vertices (at one
            // distance from the faces): relative to the slope it weighs most where the slope is
            // least, as noise does.
            double* b2 = &group_bias2[f * groups.count];
            double mean = 0;
            for (std::size_t k = 0; k < groups.count; ++k) {
                const std::size_t i = f * groups.count + k;
                b2[k] = std::max(0.0, (group_energy[i] - s2 * group_gain[i]) / double(groups.size[k]));
                mean += b2[k] * double(groups.size[k]);
            }
            double sum = 0;
            for (std::size_t v = 0; v < nv; ++v) {
                const Sampled& o = at[f * nv + v];
                const double q = s2 * (o.own_along * along_w[v] + o.own_across * across_w[v]) / slope2[v];
                sum += h(kBiasWeight * b2[groups.of[v]] / slope2[v] + q);
            }
            out.risks[f].bias2 = mean / double(nv);
            total[f] = sum;
        });
        std::size_t best = 0;
        for (std::size_t f = 1; f < filters.size(); ++f)
            if (total[f] < total[best]) best = f;
        if (best == direction) break;
        direction = best;
    }
    // The shares of the final estimate: bias alone and noise alone.
    parallel_filters([&](std::size_t f) {
        double noise = 0, bias = 0;
        const double* b2 = &group_bias2[f * groups.count];
        for (std::size_t v = 0; v < nv; ++v) {
            const Sampled& o = at[f * nv + v];
            noise += h(s2 * (o.own_along * along_w[v] + o.own_across * across_w[v]) / slope2[v]);
            bias += h(kBiasWeight * b2[groups.of[v]] / slope2[v]);
        }
        FilterRisk& risk = out.risks[f];
        risk.error = deg * total[f] / double(nv);
        risk.noise_error = deg * noise / double(nv);
        risk.bias_error = deg * bias / double(nv);
    });
    return out;
}

}  // namespace isokit
