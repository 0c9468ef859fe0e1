// sample:torus: the test object of Goss (1994), "Results": a 256x256x128 torus carrying two sine
// waves, highest surface frequency ~0.435 cycles/voxel on the inside of the ring, one wave's
// frequency falling around the minor circle from 0.435 (inside) to 0.145 (outside).
//
// Implicit function (voxel units; spacing 1, origin 0; centre c = (dims - 1) / 2; ring in z = 0):
//   rho = sqrt(x^2 + y^2), phi = atan2(y, x)           cylinder coordinates about the axis
//   q = sqrt((rho - R)^2 + z^2), theta = atan2(z, rho - R)   distance to the ring circle and
//                                                       angle around the minor circle (0 outside)
//   B = A_phi sin(k phi) + A_theta sin(m theta)         the two waves
//   E = exp(-(q - r)^2 / (2 sigma^2))                   envelope: waves only near the surface
//   g = r + E B - q,  f = S tanh(g / S)                 inside (f > 0) is the tube; iso 0
// R = 2 r, so the phi-wave's frequency k / (2 pi rho) runs from k / (2 pi (R - r)) = 0.435 on the
// inner equator to k / (2 pi (R + r)) = 0.435 / 3 = 0.145 on the outer one. k is the integer
// nearest 0.435 * 2 pi r_nominal and r is then set so the inner frequency is exactly 0.435;
// m = round(0.25 * 2 pi r): the theta-wave has 0.25 cycles/voxel along the minor circle.
// A_phi = A_theta = 0.5 voxel. Frequencies and amplitudes are per voxel, so a smaller volume
// (sample:torus:128x128x64) has a smaller torus with fewer periods of the same frequency.
//
// Band limit. The paper low-passed its torus before sampling; here the function itself is (almost)
// band-limited instead, so that the sampled volume equals the analytic truth we measure against:
//  - the phi-wave's frequency k / (2 pi rho) exceeds Nyquist (0.5) for rho < k / pi = 0.87 (R - r),
//    which is at least 0.13 r (5.2 voxels at the default size) inside the hole from the surface;
//    E with sigma = 1.5 voxels is exp(-5.2^2 / 4.5) = 0.003 there (sigma shrinks to 1 voxel for
//    small tori, where the gap is shorter). The theta-wave exceeds Nyquist only for q < m / pi
//    ~ r / 2, far inside the tube, where E is ~0;
//  - E's own spectrum across the surface, exp(-2 pi^2 sigma^2 f^2), is 1.5e-5 at f = 0.5.
// The saturation S tanh(g / S), S = 8 voxels, is a monotone map: it leaves the iso-surface and its
// normals unchanged (gradient factor 1 at g = 0), but bounds the value range to (-S, S) so that
// integer voxel types and --noise (a fraction of the range) are meaningful near the surface.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "isokit/error.hpp"
#include "sample_builders.hpp"

namespace isokit {

namespace {
constexpr double kInnerFrequency = 0.435;  // cycles/voxel, the paper's 0.87 of Nyquist
constexpr double kThetaFrequency = 0.25;   // cycles/voxel
constexpr double kMargin = 8;              // voxels between the torus and the volume border
constexpr double kMinMinorRadius = 6;
}  // namespace

TorusParameters torus_parameters(const Dims& dims) {
    const double nx = static_cast<double>(dims[0]), ny = static_cast<double>(dims[1]),
                 nz = static_cast<double>(dims[2]);
    // Outer radius 3 r and half-height r must fit inside the volume with the margin.
    const double r_nominal = std::min((std::min(nx, ny) / 2 - kMargin) / 3, nz / 2 - kMargin);
    if (!(r_nominal >= kMinMinorRadius)) {
        std::ostringstream m;
        m << "sample:torus: " << dims[0] << "x" << dims[1] << "x" << dims[2]
          << " is too small (the torus needs at least 52x52x28 voxels)";
        throw Error(m.str());
    }
    const double two_pi = 2 * std::numbers::pi;
    TorusParameters t;
    t.centre = {(nx - 1) / 2, (ny - 1) / 2, (nz - 1) / 2};
    t.k = static_cast<int>(std::lround(kInnerFrequency * two_pi * r_nominal));
    t.minor_radius = t.k / (two_pi * kInnerFrequency);
    t.major_radius = 2 * t.minor_radius;
    t.m = static_cast<int>(std::lround(kThetaFrequency * two_pi * t.minor_radius));
    t.amplitude_phi = 0.5;
    t.amplitude_theta = 0.5;
    t.envelope_sigma = std::clamp(0.13 * t.minor_radius / 3.5, 1.0, 1.5);
    t.saturation = 8;
    return t;
}

namespace detail {

namespace {

// Value and gradient of the torus at p (voxel units), sharing the intermediate terms.
struct TorusEval {
    double f;
    Vec3 grad;
};

TorusEval eval_torus(const TorusParameters& t, const Vec3& p, bool want_gradient) {
    const double x = p[0] - t.centre[0], y = p[1] - t.centre[1], z = p[2] - t.centre[2];
    const double R = t.major_radius, r = t.minor_radius;
    const double rho = std::hypot(x, y);
    const double dr = rho - R;
    const double q = std::hypot(dr, z);
    const double u = q - r;
    const double E = std::exp(-u * u / (2 * t.envelope_sigma * t.envelope_sigma));
    // On the axis (rho = 0) or the ring circle (q = 0) an angle is undefined; both lie >= r from
    // the surface, where E <= exp(-r^2 / (2 sigma^2)) <= 1.5e-8, so the waves are dropped there.
    const bool waves = E > 1e-30 && rho > 1e-12 && q > 1e-12;
    double B = 0, sin_kphi = 0, cos_kphi = 0, sin_mth = 0, cos_mth = 0;
    if (waves) {
        const double phi = std::atan2(y, x), theta = std::atan2(z, dr);
        sin_kphi = std::sin(t.k * phi);
        cos_kphi = std::cos(t.k * phi);
        sin_mth = std::sin(t.m * theta);
        cos_mth = std::cos(t.m * theta);
        B = t.amplitude_phi * sin_kphi + t.amplitude_theta * sin_mth;
    }
    const double g = r + E * B - q;
    const double th = std::tanh(g / t.saturation);
    TorusEval out{t.saturation * th, {0, 0, 0}};
    if (!want_gradient) return out;

    // grad q = ((rho - R)/q) rho_hat + (z/q) z_hat; grad phi = (-y, x, 0)/rho^2;
    // grad theta = ((rho - R) z_hat - z rho_hat)/q^2; dE/du = -u/sigma^2 E.
    Vec3 gq{0, 0, 0};
    if (q > 1e-12 && rho > 1e-12) gq = {dr / q * x / rho, dr / q * y / rho, z / q};
    else if (q > 1e-12) gq = {0, 0, z / q};
    Vec3 gg = (-1.0 + (-u / (t.envelope_sigma * t.envelope_sigma)) * E * B) * gq;
    if (waves) {
        const double rho2 = rho * rho, q2 = q * q;
        const Vec3 gphi{-y / rho2, x / rho2, 0};
        const Vec3 gtheta{-z * x / rho / q2, -z * y / rho / q2, dr / q2};
        gg = gg + (E * t.amplitude_phi * t.k * cos_kphi) * gphi + (E * t.amplitude_theta * t.m * cos_mth) * gtheta;
    }
    out.grad = (1 - th * th) * gg;
    return out;
}

}  // namespace

Sample build_torus(const Dims& dims, const std::string& what) {
    (void)what;
    const TorusParameters t = torus_parameters(dims);
    Sample out;
    out.volume.dims = dims;
    out.volume.spacing = {1, 1, 1};
    out.volume.origin = {0, 0, 0};
    out.iso = 0;
    out.truth.value = [t](const Vec3& p) { return eval_torus(t, p, false).f; };
    out.truth.gradient = [t](const Vec3& p) { return eval_torus(t, p, true).grad; };
    const double two_pi = 2 * std::numbers::pi;
    const double gap = t.minor_radius - t.k / std::numbers::pi;  // surface to the Nyquist radius
    std::ostringstream d;
    d << "torus R = " << t.major_radius << ", r = " << t.minor_radius << " voxels with waves " << t.amplitude_phi
      << " sin(" << t.k << " phi) + " << t.amplitude_theta << " sin(" << t.m << " theta) (" << kInnerFrequency << " to "
      << t.k / (two_pi * 3 * t.minor_radius) << " and " << t.m / (two_pi * t.minor_radius)
      << " cycles/voxel) in a Gaussian envelope of sigma " << t.envelope_sigma << " ("
      << std::exp(-gap * gap / (2 * t.envelope_sigma * t.envelope_sigma))
      << " at the Nyquist radius); f = " << t.saturation << " tanh((r + waves - q)/" << t.saturation << "), iso 0";
    out.description = d.str();
    return out;
}

}  // namespace detail
}  // namespace isokit
