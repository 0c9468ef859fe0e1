#pragma once
// Where two renders differ: a false-colour image of the per-pixel difference.
#include <cstddef>

#include "isokit/render/colormap.hpp"
#include "isokit/render/image.hpp"

namespace isokit::render {

struct DifferenceStats {
    int max_delta = 0;      // largest |a - b| of any channel, 0..255
    double mean_delta = 0;  // mean over pixels of the largest channel difference
    std::size_t differing_pixels = 0;
};

// Per pixel, the largest channel difference d (0..255) times `gain`, clamped, through the colour
// map (inferno: black where identical). Throws Error if the sizes differ.
Image difference_image(const Image& a, const Image& b, double gain = 4.0, ColorMap map = ColorMap::inferno,
                       DifferenceStats* stats = nullptr);

}  // namespace isokit::render
