// The torus is the paper's test object: its waves have the surface frequencies the issue asks for
// and are (almost) absent where a wave would exceed the Nyquist frequency of the grid.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "isokit/samples/sample.hpp"

using namespace isokit;

namespace {

constexpr double kPi = std::numbers::pi;

// Sign changes of f around the circle of radius rho in the plane z = centre_z + z.
int sign_changes_around(const AnalyticField& f, const TorusParameters& t, double rho, double z) {
    const int n = 40000;
    int changes = 0;
    double prev = 0;
    for (int s = 0; s <= n; ++s) {
        const double phi = 2 * kPi * (s + 0.5) / n;  // offset: never exactly on a zero of sin(k phi)
        const double v =
            f.value({t.centre[0] + rho * std::cos(phi), t.centre[1] + rho * std::sin(phi), t.centre[2] + z});
        if (s > 0 && (v > 0) != (prev > 0)) ++changes;
        prev = v;
    }
    return changes;
}

}  // namespace

TEST_CASE("torus geometry: R = 2r, fits the paper's 256x256x128 volume", "[samples][torus]") {
    const TorusParameters t = torus_parameters({256, 256, 128});
    CHECK(t.major_radius == Approx(2 * t.minor_radius));
    CHECK((t.major_radius + t.minor_radius) / (t.major_radius - t.minor_radius) == Approx(3.0));
    CHECK(t.major_radius + t.minor_radius + 1 < 127.5);  // the outer equator stays in the volume
    CHECK(t.minor_radius + 1 < 63.5);
    CHECK(t.minor_radius > 35);  // a large torus, as in the paper
    CHECK(t.amplitude_phi + t.amplitude_theta <= 1.0);
    // Halving the volume halves the torus.
    const TorusParameters h = torus_parameters({128, 128, 64});
    CHECK(h.minor_radius == Approx(t.minor_radius / 2).epsilon(0.1));
}

TEST_CASE("torus surface frequencies: 0.435 inside, 0.145 outside, theta-wave", "[samples][torus]") {
    for (Dims dims : {Dims{256, 256, 128}, Dims{128, 128, 64}}) {
        const TorusParameters t = torus_parameters(dims);
        SampleSpec spec;
        spec.kind = SampleKind::torus;
        spec.dims = dims;
        // Only the analytic function is needed here; build it once per size.
        const Sample torus = make_sample_field(spec);
        const double R = t.major_radius, r = t.minor_radius;
        // On the inner equator (theta = pi) sin(m theta) = 0 and the surface value is the phi-wave:
        // its zero crossings count 2 per period.
        const int inner = sign_changes_around(torus.truth, t, R - r, 0);
        CHECK(inner == 2 * t.k);
        CHECK((inner / 2.0) / (2 * kPi * (R - r)) == Approx(0.435).margin(0.002));
        const int outer = sign_changes_around(torus.truth, t, R + r, 0);
        CHECK((outer / 2.0) / (2 * kPi * (R + r)) == Approx(0.145).margin(0.001));
        // Around the minor circle at a zero of sin(k phi): 2 m crossings, 0.25 cycles/voxel.
        int changes = 0;
        double prev = 0;
        const int n = 20000;
        for (int i = 0; i <= n; ++i) {
            const double theta = 2 * kPi * (i + 0.5) / n;
            const double rho = R + r * std::cos(theta);
            const Vec3 p{t.centre[0] + rho, t.centre[1], t.centre[2] + r * std::sin(theta)};  // phi = 0
            const double v = torus.truth.value(p);
            if (i > 0 && (v > 0) != (prev > 0)) ++changes;
            prev = v;
        }
        CHECK(changes == 2 * t.m);
        CHECK(t.m / (2 * kPi * r) == Approx(0.25).margin(0.005));
    }
}

TEST_CASE("torus waves vanish where they would exceed Nyquist", "[samples][torus]") {
    const Dims dims{256, 256, 128};
    const TorusParameters t = torus_parameters(dims);
    SampleSpec big;
    big.kind = SampleKind::torus;
    big.dims = dims;
    const Sample torus = make_sample_field(big);
    const double R = t.major_radius, r = t.minor_radius, S = t.saturation;
    // Wave contribution = f - smooth torus, at every point where k / (2 pi rho) > 0.5.
    const double rho_nyquist = t.k / kPi;
    double worst = 0;
    for (int a = 0; a < 200; ++a)
        for (int b = 0; b < 200; ++b) {
            const double rho = rho_nyquist * (a + 0.5) / 200, z = r * (2.0 * (b + 0.5) / 200 - 1);
            const double phi = 0.7 + 0.013 * b;
            const Vec3 p{t.centre[0] + rho * std::cos(phi), t.centre[1] + rho * std::sin(phi), t.centre[2] + z};
            const double q = std::hypot(rho - R, z);
            worst = std::max(worst, std::abs(torus.truth.value(p) - S * std::tanh((r - q) / S)));
        }
    CHECK(worst < 0.005 * (t.amplitude_phi + t.amplitude_theta));
}
