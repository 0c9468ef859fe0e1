// sample:marschner-lobb: the test signal of Marschner & Lobb (1994), "An evaluation of
// reconstruction filters for volume rendering":
//   rho(x, y, z) = (1 - sin(pi z / 2) + alpha (1 + rho_r(sqrt(x^2 + y^2)))) / (2 (1 + alpha)),
//   rho_r(r) = cos(2 pi f_M cos(pi r / 2)),  f_M = 6, alpha = 0.25, on [-1, 1]^3, iso 0.5.
// Its energy sits close to the Nyquist limit of the standard 41^3 sampling, which makes it the
// usual stress test for gradient and reconstruction filters.
#include <cmath>
#include <numbers>
#include <sstream>

#include "isokit/error.hpp"
#include "sample_builders.hpp"

namespace isokit::detail {

namespace {
constexpr double kFM = 6.0;
constexpr double kAlpha = 0.25;
constexpr double kPi = std::numbers::pi;

double ml_value(const Vec3& p) {
    const double r = std::hypot(p[0], p[1]);
    const double rho_r = std::cos(2 * kPi * kFM * std::cos(kPi * r / 2));
    return (1 - std::sin(kPi * p[2] / 2) + kAlpha * (1 + rho_r)) / (2 * (1 + kAlpha));
}

Vec3 ml_gradient(const Vec3& p) {
    const double r = std::hypot(p[0], p[1]);
    const double norm = 1.0 / (2 * (1 + kAlpha));
    // d rho_r / dr = pi^2 f_M sin(pi r / 2) sin(2 pi f_M cos(pi r / 2)); the x, y components carry
    // x / r, so use sin(pi r / 2) / r, whose limit at r = 0 is pi / 2.
    const double sin_over_r = r > 1e-9 ? std::sin(kPi * r / 2) / r : kPi / 2;
    const double radial = kPi * kPi * kFM * sin_over_r * std::sin(2 * kPi * kFM * std::cos(kPi * r / 2));
    return {norm * kAlpha * radial * p[0], norm * kAlpha * radial * p[1], norm * (-kPi / 2) * std::cos(kPi * p[2] / 2)};
}
}  // namespace

Sample build_marschner_lobb(const Dims& dims, const std::string& what) {
    for (std::size_t a = 0; a < 3; ++a)
        if (dims[a] < 2) throw Error(what + ": marschner-lobb needs at least 2 samples along each axis");
    Sample out;
    out.volume.dims = dims;
    out.volume.origin = {-1, -1, -1};
    for (std::size_t a = 0; a < 3; ++a) out.volume.spacing[a] = 2.0 / static_cast<double>(dims[a] - 1);
    out.iso = 0.5;
    out.truth.value = ml_value;
    out.truth.gradient = ml_gradient;
    std::ostringstream d;
    d << "Marschner-Lobb signal, f_M = " << kFM << ", alpha = " << kAlpha << ", on [-1, 1]^3, iso 0.5";
    out.description = d.str();
    return out;
}

}  // namespace isokit::detail
