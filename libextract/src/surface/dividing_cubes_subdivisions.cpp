// How finely dividing cubes splits each crossed cell.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "isokit/error.hpp"
#include "isokit/surface/dividing_cubes.hpp"

namespace isokit {

int dividing_cubes_subdivisions(const Volume& volume, const DividingCubesOptions& options) {
    constexpr int kMaxSubdivisions = 4096;
    const std::string who = "dividing cubes" + (volume.source.empty() ? std::string() : " on " + volume.source);
    if (options.spacing > 0 && options.image_size > 0)
        throw Error(who + ": give a point spacing or an image size, not both");
    if (!std::isfinite(options.spacing) || options.spacing < 0)
        throw Error(who + ": point spacing must be a finite number > 0");
    if (options.image_size < 0) throw Error(who + ": image size must be > 0");

    double target = options.spacing;
    if (options.image_size > 0) {
        // A camera fitted to the bounds frames the bounding sphere, whose diameter is the diagonal:
        // one pixel then covers diagonal / N, and points that close leave no holes in the preview.
        Vec3 extent{};
        for (int a = 0; a < 3; ++a)
            extent[a] = static_cast<double>(std::max<std::size_t>(volume.dims[a], 2) - 1) * volume.spacing[a];
        target = length(extent) / options.image_size;
    }
    if (target <= 0) return 1;
    const double widest = std::max({volume.spacing[0], volume.spacing[1], volume.spacing[2]});
    // The relative slack keeps a spacing of exactly s/2 at n = 2 despite rounding of the division.
    const double n = std::ceil(widest / target * (1 - 1e-12));
    if (!(n <= kMaxSubdivisions)) {
        std::ostringstream m;
        m << who << ": point spacing " << target << " would split each cell into " << n << "^3 subcells (at most "
          << kMaxSubdivisions << " per edge); ask for a coarser spacing";
        throw Error(m.str());
    }
    return std::max(1, static_cast<int>(n));
}

}  // namespace isokit
