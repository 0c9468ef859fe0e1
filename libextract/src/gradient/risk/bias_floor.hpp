#pragma once
// Internal to libextract: the risk estimate's lower bound on each filter's squared bias.
#include "box_evaluator.hpp"

namespace isokit::risk_detail {

// The bias floor at one vertex (edge axis e, fraction t): every filter's squared difference from
// the reference, across the reference's direction, on the data's box smoothed (BoxSmoothing) into
// `smoothed`. Noise and rounding's sawtooth barely reach a difference there (the smoothing's
// response at pi is 1.5e-5), while the detail coarser than the smoothing keeps its bias: about a
// lower bound of each filter's squared bias (finer detail is lost, and with it bias), which holds
// where subtracting the noise from the data's differences loses the bias: on clean rounded data,
// the reference's rounding noise is ten times the smoothers' squared biases, and a noise level
// known to 15 % leaves nothing of them. (A bias the subtraction invents, where noise moves the
// surface by two voxels, a floor cannot remove.) Writes row[f] for every filter; false (row
// untouched) where the reference sees no slope.
bool bias_floor(const BoxEvaluator& boxes, const Box& data, BoxEvaluator::Scratch& smoothed, double t, int e,
                float* row);

}  // namespace isokit::risk_detail
