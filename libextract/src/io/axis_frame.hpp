#pragma once
// How a file's index axes sit in its world frame: the readers hand the world vector of one step
// along each index axis to axis_frame(), which splits it into Volume::spacing (the step lengths)
// and Volume::directions (the unit directions), the one place where a frame is checked.
#include <array>
#include <string>

#include "isokit/volume.hpp"

namespace isokit::io {

struct AxisFrame {
    Vec3 spacing{1, 1, 1};          // length of each axis' step
    Mat3 directions = identity3();  // column a: unit world direction of index axis a
};

// `steps[a]` is the world vector of one step along index axis a. An axis of size 1 may have a zero
// step (peers write 0 there, and a 2-D image has no third axis): it gets spacing 1 and the unit
// normal of the other two axes, so the frame stays right- or left-handed as the rest says.
// Non-orthogonal (sheared) axes are accepted: extraction maps through any invertible matrix.
// Throws Error "<context>: ..." for a non-finite step, a zero step on a longer axis, or axes so
// close to one plane (|det(directions)| < 1e-3, angles under 0.06 degrees) that the grid has no
// usable world frame.
AxisFrame axis_frame(const std::array<Vec3, 3>& steps, const Dims& dims, const std::string& context);

}  // namespace isokit::io
