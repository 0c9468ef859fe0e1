#pragma once
// Text for labels and legends, rasterised with stb_truetype from a TrueType font (DejaVu Sans,
// Debian package fonts-dejavu-core), blended in linear light.
#include <memory>
#include <string>
#include <string_view>

#include "isokit/render/image.hpp"

namespace isokit::render {

class Font {
public:
    // Loads a TrueType file; throws Error naming the path if it is missing or not a font.
    explicit Font(const std::string& path);
    // DejaVu Sans from its usual locations; throws Error naming them and the package otherwise.
    static Font load_default();

    // Draws UTF-8 text with the top of its line box at y and its left edge at x (clipped to the
    // image); returns the width drawn, in pixels.
    int draw(Image& image, int x, int y, std::string_view text, double pixel_height, Rgb8 color) const;
    // The width `draw` would return.
    int measure(std::string_view text, double pixel_height) const;
    // Height of a line box (ascent + descent) at this pixel height.
    int line_height(double pixel_height) const;

    struct Impl;

private:
    std::shared_ptr<const Impl> impl_;
};

}  // namespace isokit::render
