#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "isokit/error.hpp"
#include "isokit/gradient/kernel.hpp"

namespace isokit {

double goss_log_window(int n, int M, double alpha);  // kaiser_window.cpp

double ramp_slope(const Kernel& k) {
    double s = 0;
    for (int m = -k.radius(); m <= k.radius(); ++m) s += k.at(-m) * m;
    return s;
}

Kernel central_difference() { return Kernel{{0.5, 0.0, -0.5}}; }

Kernel identity_kernel() { return Kernel{{1.0}}; }

Kernel normalized_derivative(Kernel k) {
    const double s = ramp_slope(k);
    if (!(std::abs(s) > 0) || !std::isfinite(s)) throw Error("derivative kernel has no response to a linear ramp");
    for (double& t : k.taps) t /= s;
    return k;
}

Kernel normalized_smoothing(Kernel k) {
    double sum = 0;
    for (double t : k.taps) sum += t;
    if (!(sum > 0)) throw Error("smoothing kernel taps must sum to a positive value");
    for (double& t : k.taps) t /= sum;
    return k;
}

// Goss's filter: the truncated ideal derivative h_i(n) = cos(pi n) / n (the paper's "Adjustable
// Gradient Filter" equation; (-1)^n / n exactly, no cosine evaluated) times the Kaiser window.
Kernel goss(int M, double alpha, bool normalized) {
    if (M < 2 || M % 2 != 0)
        throw Error("Goss filter: the tap count must be odd and at least 3 (M = taps - 1 even), got " +
                    std::to_string(M + 1));
    if (!(alpha >= 0) || !std::isfinite(alpha)) {
        std::ostringstream m;
        m << "Goss filter: alpha must be finite and >= 0, got " << alpha;
        throw Error(m.str());
    }
    const int r = M / 2;
    Kernel k;
    k.taps.assign(static_cast<std::size_t>(M + 1), 0.0);
    // Window values relative to w(1): for large alpha every w(n) underflows, but the ratios that the
    // normalised kernel needs stay finite (and tend to the center difference as alpha grows).
    const double log_w1 = goss_log_window(1, M, alpha);
    for (int n = -r; n <= r; ++n) {
        if (n == 0) continue;
        const double ideal = (n % 2 == 0 ? 1.0 : -1.0) / n;
        const double log_w = goss_log_window(n, M, alpha);
        const double w = normalized ? std::exp(log_w - log_w1) : std::exp(log_w);
        k.taps[static_cast<std::size_t>(n + r)] = ideal * w;
    }
    if (!normalized) return k;
    // With M/2 even the truncated series cos(pi n)/n has zero response to a ramp (the alternating
    // terms cancel), and a small alpha barely changes that: normalising would blow the taps up.
    double weight = 0;
    for (double t : k.taps) weight += std::abs(t);
    const double slope = ramp_slope(k);
    if (!(std::abs(slope) > 1e-3 * weight)) {
        std::ostringstream m;
        m << "the Goss filter with " << M + 1 << " taps and alpha " << alpha
          << " has (almost) no response to a linear ramp, so it cannot be normalised: with (taps - 1) / 2 "
             "even the truncated ideal derivative cancels itself; use a larger alpha, "
          << M + 3 << " taps, or the raw (unnormalised) taps";
        throw Error(m.str());
    }
    return normalized_derivative(std::move(k));
}

Kernel gaussian_smoothing(double sigma) {
    if (!(sigma >= 0) || !std::isfinite(sigma)) throw Error("smoothing sigma must be finite and >= 0");
    if (sigma == 0) return identity_kernel();
    const int r = static_cast<int>(std::ceil(3.0 * sigma));
    Kernel k;
    for (int n = -r; n <= r; ++n) k.taps.push_back(std::exp(-0.5 * n * n / (sigma * sigma)));
    return normalized_smoothing(std::move(k));
}

}  // namespace isokit
