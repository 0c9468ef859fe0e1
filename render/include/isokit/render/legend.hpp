#pragma once
// The colour bar that explains a false-colour image.
#include <string_view>

#include "isokit/render/colormap.hpp"
#include "isokit/render/image.hpp"
#include "isokit/render/text.hpp"

namespace isokit::render {

// The image widened by a panel on its right, filled with `background`, holding a vertical colour
// bar for lo..hi (high at the top) with tick labels and a title. The picture itself is unchanged
// and uncovered. Text is light on dark backgrounds and dark on light ones.
Image add_legend(const Image& image, const Font& font, ColorMap map, double lo, double hi, std::string_view title,
                 Rgb8 background);

}  // namespace isokit::render
