#pragma once
// How wrong each gradient filter's vertex normals are on one volume, estimated from the voxels
// alone (no truth): the risk estimate behind `--gradient auto` (auto_filter.hpp).
//
// At a deterministic spread of marching-cubes vertices (iso crossings of grid edges) every filter's
// gradient is evaluated exactly as extraction does it -- at the edge's two grid points, linearly
// interpolated to the vertex -- and compared with a reference: the Kaiser-windowed ideal derivative
// (15 taps, alpha 9, the windowed sinc along the edge) at the vertex itself, reading the volume
// continued beyond its faces by odd reflection (which keeps value and slope at a face, where the
// clamped reading the filters get halves the slope). For band-limited data that is the gradient
// there, so the difference is the filter's own bias (its departure from the ideal derivative, its
// smoothing, clamping at the faces, and the error of interpolating gradients linearly) plus noise.
// The noise part of |difference|^2 is known for a linear filter: sigma^2 times the squared norm
// of the difference's voxel weights, perpendicular to the surface. Subtracting it leaves an
// estimate of the squared bias, as in Stein's unbiased risk estimate:
//     bias^2 ~ mean over vertices of |(g_F - g_R) perp|^2 - sigma^2 |w_F - w_R|^2 perp
// (the mean taken within groups of vertices at one distance from the volume's faces, since
// clamping makes the bias there unlike the bias inside; each vertex's own excess is shrunk toward
// its group's mean as far as noise makes it uncertain, so that on clean data every vertex keeps
// its own bias, and that mean toward 0 as far as noise makes it uncertain: at relative noise
// near 1 its standard error is as large as a smoother's whole noise variance)
//     risk_F = mean over vertices of h((bias^2 + sigma^2 |w_F|^2 perp) / |grad f|^2)
// with h(T) the mean angle between a unit vector and itself plus a Gaussian error of total
// perpendicular variance T (tabulated). sigma starts from the robust residual estimate and, for
// rounded data, the value step's floor (noise_estimate.hpp), and is refitted within them (+-15 %)
// to what the differences show (the least, over the candidates whose own noise is below the
// reference's, of |difference|^2 / its noise gain: each is an upper bound on the effective noise
// variance); with white noise, a group of vertices at one distance from the faces may raise its
// own level so (the reference reads the volume continued there, whose noise the white model
// understates). The surface direction and slope |grad f| (noise share removed) come from Farid7
// first, then from the best-ranked filter; where that filter reads past a face, the slope comes
// from the reference. Rounded data whose noise is too weak to dither the rounding do not have white
// noise: there each filter's noise gains are scaled by factors a bootstrap measures (the data
// smoothed, shifted by a random fraction of a value step and rounded again, every filter read on
// the error that leaves).
// Subtracting the noise can lose a bias: on clean rounded data the reference's rounding noise is
// ten times a smoother's squared bias, and the noise level is known to 15 %. So each squared bias
// is held at least at its floor: the
// same difference from the reference measured on the data smoothed (Gaussian, 1.5 voxels), which
// noise barely reaches and which keeps the detail coarser than the smoothing -- about a lower
// bound. It is measured at every 12th vertex whose box lies inside the volume, shrunk toward its
// group's mean floor as the excess is toward its group's mean, and what raising the biases there
// adds to the mean is added to the risk (FilterRisk::floor_error).
#include <cstddef>
#include <vector>

#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/surface_vertices.hpp"
#include "isokit/volume.hpp"

namespace isokit {

struct FilterRisk {
    double error = 0;         // predicted mean angular error of the vertex normals, degrees
    double bias_error = 0;    // the same with the noise left out, degrees
    double noise_error = 0;   // the same with the bias left out, degrees
    double bias2 = 0;         // mean squared perpendicular bias, (value units per physical unit)^2
    double noise_factor = 1;  // the rounding bootstrap's factor on sigma^2 |w|^2 (1 when not run)
    double floor_error = 0;   // of `error`, what the bias floor added, degrees (0: the differences held)
};

struct RiskEstimate {
    std::vector<FilterRisk> risks;  // one per filter, in the order given
    double sigma = 0;               // noise sigma used, value units
    double surface_slope = 0;       // median |grad f| at the vertices, value units per physical unit
    double relative_noise = 0;      // sigma / (slope in value units per voxel): voxels noise moves the surface
    std::size_t vertices = 0;       // surface vertices the estimate used
    std::size_t rounding_draws =
        0;  // draws the rounding bootstrap kept (0: not run: the noise dithers the rounding, or under 100 draws)
};

// The risk of each filter at the vertices of the surface at `iso`, for noise of standard deviation
// `sigma` (value units), refitted within [sigma_low, sigma] widened by the estimate's uncertainty
// (sigma_low = sigma for a single estimate; rounded data give the residual and the rounding floor,
// between which the noise the normals feel lies). `value_step` is the step between the values
// rounded data can hold (0 if not rounded): where the noise beyond rounding is below it, rounding is
// not white noise, and each filter's noise gain is scaled by what a bootstrap of the rounding measures.
// With no vertex, every risk is 0. Results do not depend on the thread count.
RiskEstimate estimate_filter_risks(const Volume& volume, double iso, const std::vector<SurfaceVertex>& vertices,
                                   const std::vector<GradientFilter>& filters, double sigma, double sigma_low,
                                   double value_step);

}  // namespace isokit
