#pragma once
// Per-pixel shading normals (render_normals) and how two such images differ: the angle between
// what two renders shade at each pixel, far more telling than differences of shaded colours.
#include <cstddef>
#include <string>
#include <vector>

#include "isokit/metrics/angular_error.hpp"
#include "isokit/vec.hpp"

namespace isokit::render {

// width x height world-space unit normals, rows from the top; (0, 0, 0) where no surface was hit.
struct NormalImage {
    int width = 0, height = 0;
    std::vector<Vec3f> normals;
};

struct NormalImageDifference {
    AngularErrorStats angle;   // degrees, over the pixels both images cover
    std::size_t only_one = 0;  // pixels covered by one image only (silhouette differences)
};

// The per-pixel angle between `a` and `b`. Throws Error when their sizes differ.
NormalImageDifference compare_normal_images(const NormalImage& a, const NormalImage& b);

// Writes the image as a Portable Float Map (PFM, "PF": 3 little-endian floats per pixel, rows from
// the bottom as the format requires) through AtomicFile. Throws Error naming the path.
void write_pfm(const NormalImage& image, const std::string& path);

}  // namespace isokit::render
