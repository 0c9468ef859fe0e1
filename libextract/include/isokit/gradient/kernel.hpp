#pragma once
// 1-D filter kernels and their designs.
//
// A Kernel holds taps h(n) for offsets n = -r..r (r = radius, taps.size() = 2r + 1), in the paper's
// convention: applied along one axis as g(i) = sum_m h(-m) v(i + m). The center difference reads
// [0.5, 0, -0.5] and gives g(i) = (v(i+1) - v(i-1)) / 2.
#include <string>
#include <vector>

namespace isokit {

struct Kernel {
    std::vector<double> taps;  // taps[k] = h(k - radius())
    int radius() const { return static_cast<int>(taps.size() / 2); }
    double at(int n) const { return taps[static_cast<std::size_t>(n + radius())]; }
};

// Center difference h_c = [1/2, 0, -1/2] (offsets -1, 0, 1).
Kernel central_difference();

// Goss's adjustable gradient filter: the truncated ideal derivative cos(pi n)/n times a Kaiser
// window of parameter alpha, for even M >= 2 (M + 1 taps) and any finite alpha >= 0.
// normalized = false gives the paper's taps as printed; true scales them so that a linear ramp
// gives its exact slope (sum_m h(-m) m = 1). Throws Error for odd or too small M, negative or
// non-finite alpha.
Kernel goss(int M, double alpha, bool normalized = true);

// The Kaiser window value w(n) of Goss's filter, normalised to w(0) = 1, for |n| <= M/2.
double goss_window(int n, int M, double alpha);

// log I0(x) for x >= 0, finite for every finite x (I0 itself overflows a double near x = 713).
double log_bessel_i0(double x);
// I0(x) itself, for 0 <= x < 30 (by its power series: no overflow, no log and exp round it, for
// windows evaluated per vertex). Throws Error outside that range.
double bessel_i0(double x);

// The slope a kernel gives the unit ramp v(i) = i: sum_m h(-m) m (1 for a normalised derivative).
double ramp_slope(const Kernel& k);

// Scales a derivative kernel so that a unit linear ramp gives slope 1. Throws if it has no slope.
Kernel normalized_derivative(Kernel k);
// Scales a smoothing kernel so its taps sum to 1.
Kernel normalized_smoothing(Kernel k);

// Sampled Gaussian smoothing kernel of standard deviation sigma (voxels), radius ceil(3 sigma),
// normalised to sum 1; sigma = 0 gives the identity [1].
Kernel gaussian_smoothing(double sigma);

// The identity kernel [1].
Kernel identity_kernel();

}  // namespace isokit
