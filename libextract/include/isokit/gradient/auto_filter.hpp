#pragma once
// `--gradient auto`: the filter expected to give the most accurate normals for this volume.
//
// Goss leaves alpha to the user's eye, "if the noise and aliasing characteristics of the data can be
// estimated, a value of alpha can be selected to optimize the gradient filter response". isokit
// estimates them (noise_estimate.hpp) and picks, from one family with three knobs -- Goss taps and
// alpha along the derivative axis, Gaussian smoothing cross_sigma across it -- the member with the
// least predicted mean angular error of the vertex normals.
//
// The prediction is a per-filter model calibrated on the built-in samples at known noise levels
// (tests/bench/calibrate_auto_filter.cpp measures and fits; bench/calibration holds the data):
//     tan^2(E[mean error]) = c0 + c_detail * detail^2 + c_noise * relative_noise^2
// The tangent is the ratio of the perpendicular error of the gradient to its length; the squares
// add because bias (how the filter treats the data's own high frequencies, which `detail` measures)
// and noise (whose perpendicular share grows with sigma / slope) are independent, and the tangent
// lets the angle saturate towards 90 degrees as noise drowns the slope. The noise coefficient tracks
// the filter's noise gain, the detail coefficient its departure from the ideal derivative.
// Coefficients are fitted by non-negative least squares on relative residuals.
#include <span>
#include <string>
#include <vector>

#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/noise_estimate.hpp"
#include "isokit/volume.hpp"

namespace isokit {

struct AutoFilterModelEntry {
    const char* filter;  // compact name, e.g. "goss:4:7+s0.8"
    double c0, c_detail, c_noise;
};

// The calibrated table (auto_filter_model.cpp, written by the calibration program).
std::span<const AutoFilterModelEntry> auto_filter_model();

// Predicted mean angular error, degrees, of a model entry for an estimate.
double predicted_error(const AutoFilterModelEntry& entry, const NoiseEstimate& estimate);

struct AutoFilterCandidate {
    std::string name;
    double predicted_error = 0;  // degrees
};

struct AutoFilterChoice {
    FilterSpec spec;
    std::string name;
    NoiseEstimate estimate;
    double predicted_error = 0;                // degrees
    std::vector<AutoFilterCandidate> ranking;  // every candidate, best first
    std::string reason;                        // one paragraph: the estimate, the choice and why
};

// The choice for an estimate (cheap: no voxels touched).
AutoFilterChoice choose_filter(const NoiseEstimate& estimate);
// estimate_noise(volume, iso) then choose_filter.
AutoFilterChoice choose_filter(const Volume& volume, double iso);

}  // namespace isokit
