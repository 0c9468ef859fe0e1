#include "axis_frame.hpp"

#include <cmath>
#include <sstream>

#include "isokit/error.hpp"

namespace isokit::io {

AxisFrame axis_frame(const std::array<Vec3, 3>& steps, const Dims& dims, const std::string& context) {
    AxisFrame frame;
    int missing = -1;
    std::array<Vec3, 3> unit{};
    for (int a = 0; a < 3; ++a) {
        for (double c : steps[a])
            if (!std::isfinite(c))
                throw Error(context + ": the direction of axis " + std::to_string(a) + " is not finite");
        const double len = length(steps[a]);
        if (len > 0) {
            frame.spacing[a] = len;
            // Division, not a reciprocal: an axis-aligned step then gives exactly 1 (identity stays identity).
            unit[a] = {steps[a][0] / len, steps[a][1] / len, steps[a][2] / len};
            continue;
        }
        if (dims[a] != 1 || missing >= 0)
            throw Error(context + ": axis " + std::to_string(a) + " has a zero-length direction");
        missing = a;
    }
    if (missing >= 0) {
        const Vec3 n = cross(unit[(missing + 1) % 3], unit[(missing + 2) % 3]);
        const double len = length(n);
        if (!(len > 0))
            throw Error(context + ": the other two axes are parallel, so axis " + std::to_string(missing) +
                        " has no direction");
        unit[missing] = {n[0] / len, n[1] / len, n[2] / len};
        frame.spacing[missing] = 1;
    }
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) frame.directions[r][c] = unit[c][r];
    const double det = determinant(frame.directions);
    if (!(std::abs(det) >= 1e-3)) {
        std::ostringstream m;
        m << context << ": the axis directions are almost coplanar (determinant " << det
          << "); the grid has no usable world frame";
        throw Error(m.str());
    }
    return frame;
}

}  // namespace isokit::io
