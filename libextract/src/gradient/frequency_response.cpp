#include "isokit/gradient/frequency_response.hpp"

#include <cmath>
#include <complex>
#include <numbers>

#include "isokit/error.hpp"

namespace isokit {

// H(f) = sum_n h(n) e^{-2 pi i f n}: the DTFT of the taps, the continuous form of the paper's DFT.
// For the center difference this is i sin(2 pi f), the paper's H_c.
std::vector<ResponseSample> frequency_response(const Kernel& kernel, int n) {
    if (n < 1) throw Error("frequency response needs at least one interval");
    std::vector<ResponseSample> out;
    out.reserve(static_cast<std::size_t>(n) + 1);
    for (int s = 0; s <= n; ++s) {
        const double f = 0.5 * s / n;
        std::complex<double> h = 0;
        for (int m = -kernel.radius(); m <= kernel.radius(); ++m)
            h += kernel.at(m) * std::polar(1.0, -2.0 * std::numbers::pi * f * m);
        out.push_back({f, std::abs(h), 2.0 * std::numbers::pi * f});
    }
    return out;
}

}  // namespace isokit
