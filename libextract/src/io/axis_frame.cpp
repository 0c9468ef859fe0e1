#include "axis_frame.hpp"

#include <cmath>

namespace isokit::io {

AxisFrame analyse_axes(const std::array<Vec3, 3>& axes) {
    AxisFrame frame;
    for (int a = 0; a < 3; ++a)
        frame.lengths[a] = std::sqrt(axes[a][0] * axes[a][0] + axes[a][1] * axes[a][1] + axes[a][2] * axes[a][2]);
    frame.orthogonal = true;
    for (int a = 0; a < 3 && frame.orthogonal; ++a) {
        if (!(frame.lengths[a] > 0) || !std::isfinite(frame.lengths[a])) {
            frame.orthogonal = false;
            frame.skewed_a = frame.skewed_b = a;
            break;
        }
        for (int b = a + 1; b < 3; ++b) {
            const double dot = axes[a][0] * axes[b][0] + axes[a][1] * axes[b][1] + axes[a][2] * axes[b][2];
            // Headers print directions with a few digits, so allow rounding in the cosine.
            if (std::abs(dot) > 1e-5 * frame.lengths[a] * frame.lengths[b]) {
                frame.orthogonal = false;
                frame.skewed_a = a;
                frame.skewed_b = b;
                break;
            }
        }
    }
    frame.axis_aligned = frame.orthogonal;
    for (int a = 0; a < 3 && frame.axis_aligned; ++a)
        for (int w = 0; w < 3; ++w) {
            const double c = axes[a][w] / frame.lengths[a];
            if (w == a ? c < 1 - 1e-5 : std::abs(c) > 1e-5) frame.axis_aligned = false;
        }
    return frame;
}

}  // namespace isokit::io
