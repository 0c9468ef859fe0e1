#pragma once
// What the data itself says about its noise, measured where the gradient matters: near the
// iso-surface. The estimate drives `--gradient auto` (auto_filter.hpp).
//
//  - sigma: the voxel noise, from the residual of the 3-D product of second differences
//    r = D2x D2y D2z v (D2 = [1 -2 1]), the 3-D form of Immerkaer's mask ("Fast noise variance
//    estimation", CVIU 64(2), 1996: his 3x3 mask is exactly D2x D2y). r annihilates anything affine
//    along any one axis -- constant background, planes and edges aligned with an axis, and every
//    function of the form a(x, y) + b(z) (Marschner-Lobb) -- while white noise passes with gain
//    sqrt(sum c^2) = 6^(3/2). The median absolute residual (x 1.4826, the MAD scale of a Gaussian)
//    rather than Immerkaer's mean keeps the voxels where structure leaks through from biasing it.
//  - surface_slope: the RMS |grad f| (value per voxel) at grid points next to iso crossings, from a
//    strongly smoothing filter, with the noise's own contribution (sigma^2 times the filter's noise
//    gain) subtracted. relative_noise = sigma / surface_slope is how far, in voxels, noise moves the
//    surface: the quantity normal error from noise scales with.
//  - detail: how much the normals change between the center difference and Goss alpha 4 (7 taps),
//    both with a Gaussian of sigma 1 voxel across the axis, at
//    those points (RMS angle, radians), minus what noise alone explains: the energy of the data in
//    the high frequencies a filter may keep or lose (true detail or aliasing alike).
#include <cstddef>

#include "isokit/gradient/filter.hpp"
#include "isokit/volume.hpp"

namespace isokit {

// Variance of one gradient component (voxel units) per unit variance of white voxel noise:
// sum d^2 (sum s^2)^2 for a separable filter, sum w^2 for a stencil. Axis-symmetric by design.
double noise_gain(const GradientFilter& filter);

struct NoiseEstimate {
    double sigma = 0;                  // noise standard deviation, value units
    double value_range = 0;            // max - min of the values
    double sigma_fraction = 0;         // sigma / value_range (the samples' --noise)
    double surface_slope = 0;          // RMS |grad f| at the surface, value units per voxel (noise removed)
    double relative_noise = 0;         // sigma / surface_slope, voxels
    double detail = 0;                 // radians
    double detail_raw = 0;             // radians, before removing the noise's share
    std::size_t residual_samples = 0;  // voxels the noise estimate used
    std::size_t crossings = 0;         // grid points next to the surface that were used
};

// The robust residual estimate of sigma alone (value units). Volumes under 3 voxels along any axis
// give 0. Uses at most `max_samples` voxels, spread evenly (deterministic); `used`, if given, receives
// how many.
double residual_noise_sigma(const Volume& volume, std::size_t max_samples = std::size_t(1) << 21,
                            std::size_t* used = nullptr);

// The standard deviation of rounding to the voxels' value step, |scale| / sqrt(12) for integer voxels
// (the rounding error of a continuous signal spreads evenly over one step), and for floating-point
// voxels that all hold whole numbers (step 1, times scale); 0 for other floating-point data: a floor
// under the noise of any rounded volume. The residual above misses part of it on clean
// data: a rounding error that depends on the value alone is constant along the level sets, and
// D2x D2y D2z cancels whatever is affine along one axis.
double rounding_sigma(const Volume& volume);
// The step between the values rounded data can hold (|scale| for integer voxels, 1 for floats that
// all hold whole numbers), or 0 for data not rounded: rounding_sigma is value_step / sqrt(12).
double value_step(const Volume& volume);

// The whole estimate for the surface at `iso`. With no crossing of iso, surface_slope, relative_noise
// and detail are 0. Uses at most `max_crossings` surface points, spread evenly (deterministic).
// Throws Error for NaN/Inf voxels (naming volume.source).
NoiseEstimate estimate_noise(const Volume& volume, double iso, std::size_t max_crossings = 100000);

}  // namespace isokit
