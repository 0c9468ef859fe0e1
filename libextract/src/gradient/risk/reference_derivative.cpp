#include "reference_derivative.hpp"

#include <cmath>
#include <numbers>

#include "isokit/gradient/kernel.hpp"

namespace isokit::risk_detail {

namespace {

constexpr double kPi = std::numbers::pi;

// The Kaiser window at any offset u (Goss's window, continued between the taps), times I0(alpha):
// left unnormalised, since every weight built from it is normalised anyway.
double window(double u) {
    const double s = u / kWindowHalf;
    if (std::abs(s) >= 1) return 0.0;
    return bessel_i0(kReferenceAlpha * std::sqrt(1 - s * s));
}

}  // namespace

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

}  // namespace isokit::risk_detail
