#include "isokit/render/legend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace isokit::render {

namespace {

std::string tick_label(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

// Darkens what lies under the panel so the legend reads on any image.
void shade_panel(Image& image, int x, int y, int w, int h) {
    const int x0 = std::max(x, 0), y0 = std::max(y, 0);
    const int x1 = std::min(x + w, image.width), y1 = std::min(y + h, image.height);
    for (int yy = y0; yy < y1; ++yy)
        for (int xx = x0; xx < x1; ++xx) set_pixel(image, xx, yy, to_srgb8(0.25f * to_linear(pixel(image, xx, yy))));
}

}  // namespace

void draw_legend(Image& image, const Font& font, ColorMap map, double lo, double hi, std::string_view title) {
    const double fs = std::clamp(image.height / 42.0, 10.0, 18.0);
    const int line = font.line_height(fs);
    const int pad = static_cast<int>(fs * 0.6);
    const int bar_w = static_cast<int>(fs);
    const int bar_h = image.height / 2;
    constexpr int ticks = 5;
    int label_w = 0;
    for (int i = 0; i < ticks; ++i) label_w = std::max(label_w, font.measure(tick_label(lo + (hi - lo) * i / (ticks - 1)), fs));
    const int title_w = font.measure(title, fs);
    const int panel_w = std::max(title_w, bar_w + pad + label_w) + 2 * pad;
    const int panel_h = line + pad + bar_h + line + 2 * pad;
    const int px = image.width - panel_w - pad, py = (image.height - panel_h) / 2;
    if (px < 0 || py < 0 || bar_h < 2 * line) return;

    shade_panel(image, px, py, panel_w, panel_h);
    const Rgb8 white{240, 240, 240};
    font.draw(image, px + pad, py + pad, title, fs, white);
    const int bx = px + pad, by = py + pad + line + pad / 2 + line / 2;
    for (int row = 0; row < bar_h; ++row) {
        const double t = 1.0 - static_cast<double>(row) / (bar_h - 1);  // high values at the top
        fill_rect(image, bx, by + row, bar_w, 1, colormap(map, t));
    }
    for (int i = 0; i < ticks; ++i) {
        const double t = static_cast<double>(i) / (ticks - 1);
        const int ty = by + static_cast<int>(std::lround((1.0 - t) * (bar_h - 1)));
        fill_rect(image, bx + bar_w, ty, pad / 2, 1, white);
        font.draw(image, bx + bar_w + pad, ty - line / 2, tick_label(lo + (hi - lo) * t), fs, white);
    }
}

}  // namespace isokit::render
