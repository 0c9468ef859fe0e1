#pragma once
// Labelled side-by-side comparison grids: images in rows and columns, each with lines of text
// under it, and an optional title above.
#include <span>
#include <string>
#include <vector>

#include "isokit/render/image.hpp"
#include "isokit/render/text.hpp"

namespace isokit::render {

struct GridCell {
    Image image;
    std::vector<std::string> label;  // lines under the image (the first is drawn larger)
};

struct GridOptions {
    int columns = 0;   // 0: all cells in one row
    int padding = 12;  // pixels around and between cells
    Rgb8 background{255, 255, 255};
    Rgb8 text{20, 20, 20};
    double font_size = 20;  // pixel height of the label's first line; later lines 0.8x
    std::string title;      // drawn above the grid when not empty
};

// Lays out the cells (each in a slot as large as the largest image, centred). Throws Error for
// no cells or an empty image.
Image make_grid(std::span<const GridCell> cells, const Font& font, const GridOptions& options = {});

}  // namespace isokit::render
