#pragma once
// `--gradient auto`: the filter expected to give the most accurate normals for this volume.
//
// Goss leaves alpha to the user's eye, "if the noise and aliasing characteristics of the data can be
// estimated, a value of alpha can be selected to optimize the gradient filter response". isokit
// estimates, from the voxels alone, each candidate's mean normal error at the surface
// (filter_risk.hpp: the difference from a windowed ideal-derivative reference at sampled vertices,
// with its exactly known noise share removed and held at least at what it shows on the data
// smoothed, plus the candidate's own noise) and picks the least. The
// candidates span every family: central, Sobel, Zucker-Hummel, Farid 5/7, and Goss with taps 5-11
// and alpha 0-16, central and Goss also with Gaussian smoothing across the axis (sigma 0.5-2).
// No table calibrated on isokit's samples enters the choice.
#include <cstddef>
#include <string>
#include <vector>

#include "isokit/gradient/filter.hpp"
#include "isokit/volume.hpp"

namespace isokit {

struct AutoFilterCandidate {
    std::string name;
    double predicted_error = 0;  // estimated mean angular error of the vertex normals, degrees
    double bias_error = 0;       // its share from the filter's bias alone, degrees
    double noise_error = 0;      // its share from noise alone, degrees
    double noise_factor = 1;     // what the rounding bootstrap found its noise variance to be, over white noise's
    double floor_error = 0;      // of predicted_error, what holding the bias to its floor on the smoothed data added
};

// Wall time of each stage of the choice, seconds (for profiling; not part of the decision).
struct AutoFilterTimings {
    double range = 0;     // value range (and the NaN/Inf check)
    double noise = 0;     // the residual noise estimate
    double vertices = 0;  // sampling the surface vertices
    double risks = 0;     // every candidate's risk at them
};

struct AutoFilterChoice {
    FilterSpec spec;
    std::string name;
    double predicted_error = 0;        // degrees
    double sigma = 0;                  // noise sigma, value units: the larger of the two below
    double residual_sigma = 0;         // the robust residual estimate (noise_estimate.hpp)
    double rounding_sigma = 0;         // the floor the value step sets (rounded data), or 0
    double sigma_fraction = 0;         // sigma / value range (the samples' --noise)
    double surface_slope = 0;          // median |grad f| at the sampled vertices, value units per physical unit
    double relative_noise = 0;         // voxels noise moves the surface (sigma / slope per voxel)
    std::size_t vertices = 0;          // surface vertices the estimate used
    std::size_t residual_samples = 0;  // voxels the noise estimate used
    std::size_t rounding_draws =
        0;  // draws of the rounding bootstrap (0: not run, as the noise dithers rounding or too few crossings)
    std::vector<AutoFilterCandidate> ranking;  // every candidate, best first
    std::string reason;                        // one paragraph: the evidence, the choice and why
    AutoFilterTimings timings;
};

// The filters auto weighs, cheapest first (ties in the estimate go to the earlier one).
std::vector<FilterSpec> auto_filter_candidates();

// Surface vertices the estimate samples at most (spread over the whole surface).
inline constexpr std::size_t kAutoFilterVertices = 1500;
// Voxels the residual noise estimate reads at most (spread evenly): its median's relative standard
// error is about 1.4 / sqrt(n), 0.3 % here, far below the refit band of the risk estimate.
inline constexpr std::size_t kAutoFilterResidualSamples = std::size_t(1) << 18;

// Estimates every candidate's error on the volume's surface at `iso` and picks the least. With no
// surface at `iso` the choice is the paper's goss:4:7. Deterministic for any thread count. Throws
// Error for NaN/Inf voxels (naming volume.source).
AutoFilterChoice choose_filter(const Volume& volume, double iso, std::size_t max_vertices = kAutoFilterVertices);

}  // namespace isokit
