// The paper's claim on its own test object: on the band-limited torus, the trilinearly interpolated
// Goss alpha = 4 gradient points closer to the true normal than the center difference.
#include <catch2/catch.hpp>

#include <random>

#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/angular_error.hpp"
#include "isokit/samples/sample.hpp"

using namespace isokit;

namespace {
// Mean angle (degrees) between the interpolated and the analytic gradient at `count` random points
// within half a voxel of the iso-surface (|f - iso| < 0.5 |grad f| * voxel size).
AngularErrorStats band_error(const Sample& s, const char* filter, int count, std::uint32_t seed) {
    const GradientField field(s.volume, make_filter(parse_filter(filter)));
    GradientCache cache(field);
    std::mt19937 rng(seed);
    const Volume& v = s.volume;
    std::uniform_real_distribution<double> ux(0, double(v.dims[0] - 1)), uy(0, double(v.dims[1] - 1)),
        uz(0, double(v.dims[2] - 1));
    std::vector<double> errors;
    while (static_cast<int>(errors.size()) < count) {
        const Vec3 p = v.position(ux(rng), uy(rng), uz(rng));
        const Vec3 truth = s.truth.gradient(p);
        const double slope = length(truth);
        if (!(slope > 0) || std::abs(s.truth.value(p) - s.iso) > 0.5 * slope * v.spacing[0]) continue;
        errors.push_back(angle_degrees(cache.interpolate(p), truth));
    }
    return summarize(errors);
}
}  // namespace

TEST_CASE("on the paper's torus Goss alpha = 4 beats the center difference near the surface") {
    const Sample torus = make_sample(parse_sample_spec("sample:torus"));
    const AngularErrorStats cd = band_error(torus, "central", 20000, 11);
    const AngularErrorStats g4 = band_error(torus, "goss:4:7", 20000, 11);
    const AngularErrorStats g16 = band_error(torus, "goss:16:7", 20000, 11);
    INFO("mean angular error near the surface: central " << cd.mean << " deg, goss:4:7 " << g4.mean
                                                         << " deg, goss:16:7 " << g16.mean << " deg");
    CHECK(g4.mean < cd.mean);
    CHECK(g4.p95 < cd.p95);
    // Higher alpha moves the filter toward the center difference: in between on clean data.
    CHECK(g4.mean < g16.mean);
    CHECK(g16.mean < cd.mean);
    WARN("torus band error (deg, mean/p95): central " << cd.mean << "/" << cd.p95 << ", goss:4:7 " << g4.mean << "/"
                                                      << g4.p95 << ", goss:16:7 " << g16.mean << "/" << g16.p95);
}
