#pragma once
// Perceptually uniform colour maps for false colour (angular error), from matplotlib's published
// viridis and inferno maps (van der Walt and Smith, 2015), as polynomial fits of the sRGB values.
#include <string_view>

#include "isokit/render/color.hpp"

namespace isokit::render {

enum class ColorMap { viridis, inferno };

// The map's colour at t in 0..1 (clamped; NaN maps to 0), as 8-bit sRGB.
Rgb8 colormap(ColorMap map, double t);

// "viridis" or "inferno"; throws Error naming the text otherwise.
ColorMap parse_colormap(std::string_view name);
std::string_view colormap_name(ColorMap map);

}  // namespace isokit::render
