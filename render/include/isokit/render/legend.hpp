#pragma once
// The colour bar that explains a false-colour image.
#include <string_view>

#include "isokit/render/colormap.hpp"
#include "isokit/render/image.hpp"
#include "isokit/render/text.hpp"

namespace isokit::render {

// Draws a vertical colour bar for lo..hi near the right edge of the image, with tick labels and a
// title, over a translucent panel. Does nothing on images too small to hold it.
void draw_legend(Image& image, const Font& font, ColorMap map, double lo, double hi, std::string_view title);

}  // namespace isokit::render
