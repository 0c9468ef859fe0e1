// sample:sphere: a Gaussian blob f(p) = exp(-|p - c|^2 / (2 s^2)), iso 0.5.
//
// A Gaussian rather than a quadratic: for f = |p - c|^2 every symmetric difference filter is
// exact, so a sphere test could not tell filters apart or catch an off-by-one in the taps. The
// centre sits off the voxel lattice (and off the volume's centre) so that no symmetry of the grid
// hides errors. The iso-surface f = 0.5 is the sphere of radius R = s * sqrt(2 ln 2), R = 0.35 of
// the smallest dimension.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "sample_builders.hpp"

namespace isokit::detail {

Sample build_sphere(const Dims& dims, const std::string& what) {
    (void)what;
    const double n = static_cast<double>(std::min({dims[0], dims[1], dims[2]}));
    const double radius = 0.35 * n;
    const double s = radius / std::sqrt(2.0 * std::log(2.0));
    // Fractions of a voxel, all different, so the centre is on no voxel, edge or face.
    const Vec3 c{(static_cast<double>(dims[0]) - 1) / 2 + 0.31, (static_cast<double>(dims[1]) - 1) / 2 + 0.17,
                 (static_cast<double>(dims[2]) - 1) / 2 + 0.43};
    const double inv2s2 = 1.0 / (2 * s * s);

    Sample out;
    out.volume.dims = dims;
    out.volume.spacing = {1, 1, 1};
    out.volume.origin = {0, 0, 0};
    out.iso = 0.5;
    out.truth.value = [c, inv2s2](const Vec3& p) {
        const Vec3 d = p - c;
        return std::exp(-dot(d, d) * inv2s2);
    };
    out.truth.gradient = [c, inv2s2](const Vec3& p) {
        const Vec3 d = p - c;
        const double f = std::exp(-dot(d, d) * inv2s2);
        return (-2.0 * inv2s2 * f) * d;
    };
    std::ostringstream desc;
    desc << "Gaussian sphere exp(-|p-c|^2/(2 s^2)), c = (" << c[0] << ", " << c[1] << ", " << c[2] << "), s = " << s
         << "; iso 0.5 is the sphere of radius " << radius;
    out.description = desc.str();
    return out;
}

}  // namespace isokit::detail
