// The Kaiser window of Goss's adjustable gradient filter.
//
// The paper defines w_alpha(n) = I0(beta) / I0(alpha), beta = alpha sqrt(1 - (2n / (N - 1))^2), over N
// samples. Taken literally with N = M + 1 (one sample per tap) the window is I0(0)/I0(alpha) at the
// outermost taps and the printed coefficients do not come out: for M = 6, alpha = 4 it gives
// [0.0295, -0.2127, 0.8216, ...] instead of [0.1086, -0.3167, 0.8964, ...]. The printed tables for
// alpha = 4, 8 and 16 are reproduced to every printed digit by a window two samples longer, N = M + 3,
// i.e. 2n / (N - 1) = n / (M/2 + 1): the window reaches zero one sample beyond each end of the filter,
// so every tap keeps a non-zero weight. isokit uses that length (see goss_window_half_width).
#include <cmath>

#include "isokit/error.hpp"
#include "isokit/gradient/kernel.hpp"

namespace isokit {

double log_bessel_i0_ratio(double beta, double alpha, double s);  // bessel_i0.cpp

namespace {
double goss_window_half_width(int M) { return M / 2 + 1.0; }
}  // namespace

// log w(n), finite for every finite alpha >= 0 (w itself underflows to 0 for large alpha).
double goss_log_window(int n, int M, double alpha) {
    const double s = std::abs(n) / goss_window_half_width(M);
    if (alpha == 0.0 || n == 0) return 0.0;
    const double beta = alpha * std::sqrt(1.0 - s * s);
    return log_bessel_i0_ratio(beta, alpha, s);
}

double goss_window(int n, int M, double alpha) { return std::exp(goss_log_window(n, M, alpha)); }

}  // namespace isokit
