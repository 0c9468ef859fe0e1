#pragma once
// How a file's index axes sit in its world frame. isokit volumes are axis-aligned, so readers use
// this to take spacing from direction lengths and to tell the user when an orientation is dropped.
#include <array>

#include "isokit/vec.hpp"

namespace isokit::io {

struct AxisFrame {
    Vec3 lengths{0, 0, 0};     // length of each axis' direction vector (the spacing it implies)
    bool orthogonal = false;   // axes at right angles (to 1e-5 relative), none of zero length
    bool axis_aligned = false; // axis a points along +world axis a: nothing is dropped
    int skewed_a = 0, skewed_b = 0;  // the first pair of axes that are not at right angles
};

// `axes[a]` is the world vector of one step along index axis a.
AxisFrame analyse_axes(const std::array<Vec3, 3>& axes);

}  // namespace isokit::io
