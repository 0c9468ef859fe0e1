#include "isokit/gradient/auto_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "isokit/error.hpp"

namespace isokit {

namespace {

std::string fixed(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

const AutoFilterModelEntry* find_entry(std::span<const AutoFilterModelEntry> model, std::string_view name) {
    for (const auto& e : model)
        if (name == e.filter) return &e;
    return nullptr;
}

}  // namespace

double predicted_error(const AutoFilterModelEntry& e, const NoiseEstimate& est) {
    const double d2 = est.detail * est.detail, n2 = est.relative_noise * est.relative_noise;
    return std::atan(std::sqrt(std::max(0.0, e.c0 + e.c_detail * d2 + e.c_noise * n2))) * 180.0 / std::numbers::pi;
}

AutoFilterChoice choose_filter(const NoiseEstimate& estimate) {
    const auto model = auto_filter_model();
    if (model.empty()) throw Error("automatic filter choice: no calibrated model is compiled in");
    AutoFilterChoice c;
    c.estimate = estimate;
    for (const auto& e : model) c.ranking.push_back({e.filter, predicted_error(e, estimate)});
    // Ties (equal predictions) go to the earlier, cheaper entry: the table lists small filters first.
    std::stable_sort(c.ranking.begin(), c.ranking.end(),
                     [](const auto& a, const auto& b) { return a.predicted_error < b.predicted_error; });
    c.name = c.ranking.front().name;
    c.spec = parse_filter(c.name);
    c.name = filter_name(c.spec);
    c.predicted_error = c.ranking.front().predicted_error;

    std::string why =
        "noise sigma " + fixed(estimate.sigma, 4) + " (" + fixed(100 * estimate.sigma_fraction, 2) +
        " % of the value range), surface slope " + fixed(estimate.surface_slope, 4) +
        " per voxel: noise moves the surface by " + fixed(estimate.relative_noise, 3) + " voxels; detail " +
        fixed(estimate.detail, 3) + " rad (normals differ by that between the " +
        "center difference and goss:4:7, both smoothed across with sigma 1, beyond what noise explains). ";
    if (estimate.crossings == 0) why += "The iso value crosses no grid edge, so the choice rests on the noise alone. ";
    why += "Predicted mean normal error: " + c.name + " " + fixed(c.predicted_error, 2) + " deg";
    for (const char* ref : {"goss:4:7", "goss:16:7", "goss:4:7+s1.2"}) {
        if (const auto* e = find_entry(model, ref); e && c.name != ref)
            why += ", " + std::string(ref) + " " + fixed(predicted_error(*e, estimate), 2) + " deg";
    }
    why += ". ";
    if (estimate.relative_noise < 0.05)
        why += "Little noise: the sharpest response that the data's detail rewards wins.";
    else if (c.spec.cross_sigma > 0)
        why +=
            "Noise dominates: smoothing across the derivative axis removes noise from the tangential components, "
            "which the Kaiser window (acting along the axis only) cannot.";
    else why += "Some noise: a larger alpha trades high-frequency response for less noise.";
    c.reason = why;
    return c;
}

AutoFilterChoice choose_filter(const Volume& volume, double iso) { return choose_filter(estimate_noise(volume, iso)); }

}  // namespace isokit
