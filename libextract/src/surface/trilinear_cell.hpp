#pragma once
// One grid cell seen as the trilinear function of its 8 corner voxels (and, for normals, of its
// 8 corner gradients). Local coordinates u, v, w in [0, 1]; corner c = x + 2 y + 4 z.
#include <array>

#include "isokit/vec.hpp"

namespace isokit::detail {

struct TrilinearCell {
    std::array<double, 8> value{};
    std::array<Vec3, 8> gradient{};  // filter gradients at the corners (physical units)
    Vec3 spacing{1, 1, 1};

    // (1 - t) a + t b rather than a + t (b - a): exact at both ends, so a subcell corner that
    // coincides with a cell corner gets the voxel's value bit for bit.
    static double lerp(double a, double b, double t) { return (1 - t) * a + t * b; }

    double at(double u, double v, double w) const {
        const double x00 = lerp(value[0], value[1], u), x10 = lerp(value[2], value[3], u);
        const double x01 = lerp(value[4], value[5], u), x11 = lerp(value[6], value[7], u);
        return lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
    }

    // Gradient of at() itself, in value units per physical unit (for Newton steps).
    Vec3 derivative(double u, double v, double w) const {
        const double du = lerp(lerp(value[1] - value[0], value[3] - value[2], v),
                               lerp(value[5] - value[4], value[7] - value[6], v), w);
        const double dv = lerp(lerp(value[2] - value[0], value[3] - value[1], u),
                               lerp(value[6] - value[4], value[7] - value[5], u), w);
        const double dw = lerp(lerp(value[4] - value[0], value[5] - value[1], u),
                               lerp(value[6] - value[2], value[7] - value[3], u), v);
        return {du / spacing[0], dv / spacing[1], dw / spacing[2]};
    }

    // Trilinear interpolation of the corner gradients.
    Vec3 interpolated_gradient(double u, double v, double w) const {
        Vec3 g{0, 0, 0};
        for (int c = 0; c < 8; ++c) {
            const double wt = ((c & 1) ? u : 1 - u) * ((c & 2) ? v : 1 - v) * ((c & 4) ? w : 1 - w);
            g = g + wt * gradient[c];
        }
        return g;
    }
};

}  // namespace isokit::detail
