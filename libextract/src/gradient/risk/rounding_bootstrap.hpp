#pragma once
// Internal to libextract: the risk estimate's bootstrap of the noise rounding makes.
#include <cstddef>
#include <vector>

#include "box_evaluator.hpp"
#include "isokit/vec.hpp"
#include "isokit/volume.hpp"

namespace isokit::risk_detail {

// What the rounding bootstrap measured: each filter's factor on the white model's variance of its
// own noise and of its difference from the reference, and the reference's own; all 1 with no draws.
struct RoundingFactors {
    std::vector<double> own, difference;
    double reference = 1;
    std::size_t draws = 0;  // kept (0: not run)
};

// Rounded data whose noise is too weak to dither the rounding: the error is then a function
// of the value (a sawtooth of it), not white noise, and on a smooth field it aliases to the
// frequencies the local slope and curvature set, which the filters feel unlike sigma^2 |w|^2
// says (on the rolling u8 height field of evaluate_auto_filter, sharp filters 1.6x the
// predicted angle, and the smoothers' differences from the reference read as 2 deg of bias
// they do not have). So the noise gains are measured instead, by a parametric bootstrap: at
// every kRoundingEvery-th vertex the data's box is smoothed (BoxSmoothing: the field's slope
// and curvature, the sawtooth gone), shifted by a random fraction of a step, the added
// noise drawn (triangular, of its variance) and rounded as the data were; kept where its
// edge still crosses iso, every filter and the reference read the error field (rounded less
// smooth) at the crossing, exactly as they read the data. Their errors perpendicular to the
// surface, against what sigma^2 |w|^2 predicts at the same draws, give each filter's factor
// on its own noise variance and on its difference's (one draw a vertex, the same draws for
// every filter, summed in vertex order). The factors' common level is left to the refit of
// sigma in estimate_filter_risks (on the two u8 height fields the bootstrap's difference noise is 0.91x and
// 1.17x the data's, uniformly within 5 % over the candidates); a local quadratic fit in place
// of the smoothing matched the gentler field within 1 % but the wavier 1.36x, and its picks
// were worse (BENCHMARKS.md).
// g_ref are the reference's gradients at the vertices (physical units), selection_at the
// selection term there. Deterministic for any thread count.
RoundingFactors rounding_factors(const Volume& volume, double iso, const std::vector<SurfaceVertex>& vertices,
                                 const std::vector<Vec3>& g_ref, const std::vector<double>& selection_at,
                                 const BoxEvaluator& boxes, double sigma, double sigma_low, double value_step);

}  // namespace isokit::risk_detail
