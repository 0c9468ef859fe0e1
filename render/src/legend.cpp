#include "isokit/render/legend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "isokit/render/plot.hpp"

namespace isokit::render {

Image add_legend(const Image& image, const Font& font, ColorMap map, double lo, double hi, std::string_view title,
                 Rgb8 background) {
    const double fs = std::clamp(image.height / 40.0, 10.0, 18.0);
    const int line = font.line_height(fs);
    const int pad = static_cast<int>(std::lround(fs * 0.7));
    const int bar_w = static_cast<int>(fs);
    constexpr int ticks = 5;
    int label_w = 0;
    for (int i = 0; i < ticks; ++i)
        label_w = std::max(label_w, font.measure(tick_label(lo + (hi - lo) * i / (ticks - 1), 3), fs));
    const int title_w = font.measure(title, fs);
    const int panel_w = std::max(title_w, bar_w + pad + label_w) + 2 * pad;
    Image out = make_image(image.width + panel_w, image.height, background);
    blit(out, image, 0, 0);

    const Rgb bg = to_linear(background);
    const bool dark = 0.2126f * bg.r + 0.7152f * bg.g + 0.0722f * bg.b < 0.18f;
    const Rgb8 ink = dark ? Rgb8{235, 235, 235} : Rgb8{25, 25, 25};
    const int bar_h = std::max(image.height / 2, 2);
    const int px = image.width + pad;
    const int py = (image.height - (line + pad + bar_h)) / 2;
    if (py < 0) return out;  // too small for a legend: the panel stays empty
    font.draw(out, px, py, title, fs, ink);
    const int by = py + line + pad;
    for (int row = 0; row < bar_h; ++row)
        fill_rect(out, px, by + row, bar_w, 1, colormap(map, 1.0 - static_cast<double>(row) / (bar_h - 1)));
    for (int i = 0; i < ticks; ++i) {
        const double t = static_cast<double>(i) / (ticks - 1);
        const int ty = by + static_cast<int>(std::lround((1.0 - t) * (bar_h - 1)));
        fill_rect(out, px + bar_w, ty, pad / 2, 1, ink);
        font.draw(out, px + bar_w + pad, ty - line / 2, tick_label(lo + (hi - lo) * t, 3), fs, ink);
    }
    return out;
}

}  // namespace isokit::render
