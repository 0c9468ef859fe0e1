#include "isokit/render/text.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>

#include "isokit/error.hpp"

// The one translation unit holding stb_truetype's implementation (static: no clash with other copies).
#define STB_TRUETYPE_IMPLEMENTATION
#define STBTT_STATIC
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_truetype.h>
#pragma GCC diagnostic pop

namespace isokit::render {

struct Font::Impl {
    std::string data;
    stbtt_fontinfo info{};
};

namespace {

// Decodes UTF-8; malformed bytes become U+FFFD rather than stopping the label.
std::vector<int> codepoints(std::string_view s) {
    std::vector<int> out;
    for (std::size_t i = 0; i < s.size();) {
        const auto b = static_cast<unsigned char>(s[i]);
        int len = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
        if (len == 0 || i + len > s.size()) {
            out.push_back(0xFFFD);
            ++i;
            continue;
        }
        int cp = len == 1 ? b : b & (0x7F >> len);
        bool ok = true;
        for (int k = 1; k < len; ++k) {
            const auto c = static_cast<unsigned char>(s[i + k]);
            ok = ok && (c >> 6) == 2;
            cp = (cp << 6) | (c & 0x3F);
        }
        out.push_back(ok ? cp : 0xFFFD);
        i += ok ? len : 1;
    }
    return out;
}

// Lays out and optionally draws: shared by draw() and measure() so both agree exactly.
int layout(const stbtt_fontinfo& info, Image* image, int x, int y, std::string_view text, double pixel_height,
           Rgb8 color) {
    const float scale = stbtt_ScaleForPixelHeight(&info, static_cast<float>(pixel_height));
    int ascent = 0, descent = 0, gap = 0;
    stbtt_GetFontVMetrics(&info, &ascent, &descent, &gap);
    const int baseline = y + static_cast<int>(std::lround(ascent * scale));
    const Rgb ink = to_linear(color);
    double pen = x;
    int previous = 0;
    for (int cp : codepoints(text)) {
        const int glyph = stbtt_FindGlyphIndex(&info, cp);
        if (previous) pen += scale * stbtt_GetGlyphKernAdvance(&info, previous, glyph);
        int advance = 0, lsb = 0;
        stbtt_GetGlyphHMetrics(&info, glyph, &advance, &lsb);
        if (image) {
            const int ix = static_cast<int>(std::floor(pen));
            const float shift = static_cast<float>(pen - ix);
            int w = 0, h = 0, xoff = 0, yoff = 0;
            unsigned char* bitmap =
                stbtt_GetGlyphBitmapSubpixel(&info, scale, scale, shift, 0.0f, glyph, &w, &h, &xoff, &yoff);
            for (int gy = 0; gy < h; ++gy) {
                for (int gx = 0; gx < w; ++gx) {
                    const int px = ix + xoff + gx, py = baseline + yoff + gy;
                    const unsigned char a = bitmap[gy * w + gx];
                    if (a == 0 || px < 0 || py < 0 || px >= image->width || py >= image->height) continue;
                    // Coverage mixes light, so blend in linear units.
                    const float alpha = a / 255.0f;
                    const Rgb under = to_linear(pixel(*image, px, py));
                    set_pixel(*image, px, py, to_srgb8((1 - alpha) * under + alpha * ink));
                }
            }
            stbtt_FreeBitmap(bitmap, nullptr);
        }
        pen += scale * advance;
        previous = glyph;
    }
    return static_cast<int>(std::ceil(pen - x));
}

}  // namespace

Font::Font(const std::string& path) {
    auto impl = std::make_shared<Impl>();
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open font");
    impl->data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const auto* bytes = reinterpret_cast<const unsigned char*>(impl->data.data());
    const int offset = impl->data.size() >= 12 ? stbtt_GetFontOffsetForIndex(bytes, 0) : -1;
    if (offset < 0 || !stbtt_InitFont(&impl->info, bytes, offset)) throw Error(path + ": not a TrueType font");
    impl_ = std::move(impl);
}

Font Font::load_default() {
    static constexpr const char* candidates[] = {
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/dejavu/DejaVuSans.ttf",
        "/usr/share/fonts/TTF/DejaVuSans.ttf",
    };
    for (const char* path : candidates)
        if (std::ifstream(path, std::ios::binary)) return Font(path);
    throw Error("font: DejaVuSans.ttf not found in /usr/share/fonts (install the Debian package fonts-dejavu-core)");
}

int Font::draw(Image& image, int x, int y, std::string_view text, double pixel_height, Rgb8 color) const {
    return layout(impl_->info, &image, x, y, text, pixel_height, color);
}

int Font::measure(std::string_view text, double pixel_height) const {
    return layout(impl_->info, nullptr, 0, 0, text, pixel_height, {});
}

int Font::line_height(double pixel_height) const {
    const float scale = stbtt_ScaleForPixelHeight(&impl_->info, static_cast<float>(pixel_height));
    int ascent = 0, descent = 0, gap = 0;
    stbtt_GetFontVMetrics(&impl_->info, &ascent, &descent, &gap);
    return static_cast<int>(std::ceil((ascent - descent) * scale));
}

}  // namespace isokit::render
