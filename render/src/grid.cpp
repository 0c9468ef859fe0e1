#include "isokit/render/grid.hpp"

#include <algorithm>
#include <cmath>

#include "isokit/error.hpp"

namespace isokit::render {

Image make_grid(std::span<const GridCell> cells, const Font& font, const GridOptions& o) {
    if (cells.empty()) throw Error("grid: no images to lay out");
    int cell_w = 0, cell_h = 0;
    std::size_t lines = 0;
    for (const GridCell& c : cells) {
        if (c.image.empty()) throw Error("grid: an image is empty");
        cell_w = std::max(cell_w, c.image.width);
        cell_h = std::max(cell_h, c.image.height);
        lines = std::max(lines, c.label.size());
    }
    const double small = 0.8 * o.font_size;
    const int first_h = font.line_height(o.font_size), other_h = font.line_height(small);
    const int label_h = lines == 0 ? 0 : o.padding / 2 + first_h + static_cast<int>(lines - 1) * other_h;
    const int title_size = static_cast<int>(1.3 * o.font_size);
    const int title_h = o.title.empty() ? 0 : font.line_height(title_size) + o.padding;

    const int n = static_cast<int>(cells.size());
    const int columns = o.columns > 0 ? std::min(o.columns, n) : n;
    const int rows = (n + columns - 1) / columns;
    const int slot_w = cell_w + o.padding, slot_h = cell_h + label_h + o.padding;
    const int title_w = o.title.empty() ? 0 : font.measure(o.title, title_size) + 2 * o.padding;
    Image out =
        make_image(std::max(o.padding + columns * slot_w, title_w), o.padding + title_h + rows * slot_h, o.background);
    if (!o.title.empty()) font.draw(out, o.padding, o.padding, o.title, title_size, o.text);

    for (int i = 0; i < n; ++i) {
        const GridCell& c = cells[static_cast<std::size_t>(i)];
        const int sx = o.padding + (i % columns) * slot_w, sy = o.padding + title_h + (i / columns) * slot_h;
        blit(out, c.image, sx + (cell_w - c.image.width) / 2, sy + (cell_h - c.image.height) / 2);
        int ty = sy + cell_h + o.padding / 2;
        for (std::size_t l = 0; l < c.label.size(); ++l) {
            const double size = l == 0 ? o.font_size : small;
            const int w = font.measure(c.label[l], size);
            font.draw(out, sx + std::max(0, (cell_w - w) / 2), ty, c.label[l], size, o.text);
            ty += l == 0 ? first_h : other_h;
        }
    }
    return out;
}

}  // namespace isokit::render
