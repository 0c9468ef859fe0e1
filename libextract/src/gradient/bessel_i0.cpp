#include <cmath>
#include <numbers>

#include "isokit/error.hpp"
#include "isokit/gradient/kernel.hpp"

namespace isokit {

namespace {
// Past this argument the asymptotic expansion below is accurate to double precision, and
// std::cyl_bessel_i would soon overflow (I0(x) > DBL_MAX near x = 713).
constexpr double kAsymptoticFrom = 700.0;
// Below this argument the power series takes at most ~60 terms.
constexpr double kSeriesUpTo = 30.0;

// log of the bracket in I0(x) ~ e^x / sqrt(2 pi x) * (1 + 1/(8x) + 9/(2 (8x)^2) + 225/(6 (8x)^3) + ...)
double log_asymptotic_series(double x) {
    const double t = 1.0 / (8.0 * x);
    return std::log1p(t * (1.0 + t * (4.5 + t * 37.5)));
}
}  // namespace

double bessel_i0(double x) {
    if (!(x >= 0) || !(x < kSeriesUpTo)) throw Error("bessel_i0: argument must be in [0, 30)");
    // I0(x) = sum_k ((x/2)^2)^k / (k!)^2: positive terms, no cancellation; far cheaper than the
    // general-order std::cyl_bessel_i, and the Kaiser windows call it per tap and per vertex.
    const double q = 0.25 * x * x;
    double term = 1.0, sum = 1.0;
    for (int k = 1; term > 1e-17 * sum; ++k) {
        term *= q / (double(k) * double(k));
        sum += term;
    }
    return sum;
}

double log_bessel_i0(double x) {
    if (!(x >= 0) || !std::isfinite(x)) throw Error("log_bessel_i0: argument must be finite and >= 0");
    if (x < kSeriesUpTo) return std::log(bessel_i0(x));
    if (x < kAsymptoticFrom) return std::log(std::cyl_bessel_i(0.0, x));
    // log(2 pi) + log(x) separately: 2 pi x itself overflows for x near DBL_MAX.
    return x - 0.5 * (std::log(2.0 * std::numbers::pi) + std::log(x)) + log_asymptotic_series(x);
}

// log(I0(beta) / I0(alpha)) for 0 < beta <= alpha, without forming either Bessel value. For huge alpha
// (up to DBL_MAX) the difference of two logs near 1e300 would cancel to garbage, so the exponential
// parts are subtracted analytically: beta - alpha = -alpha s^2 / (1 + sqrt(1 - s^2)).
double log_bessel_i0_ratio(double beta, double alpha, double s) {
    if (beta < kAsymptoticFrom) return log_bessel_i0(beta) - log_bessel_i0(alpha);
    const double root = std::sqrt(1.0 - s * s);
    const double exp_part = -alpha * (s * s / (1.0 + root));
    return exp_part - 0.5 * std::log(root) + log_asymptotic_series(beta) - log_asymptotic_series(alpha);
}

}  // namespace isokit
