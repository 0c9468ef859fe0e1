#pragma once
// The image every part of the renderer produces and consumes: plain 8-bit sRGB pixels.
#include <cstdint>
#include <string>
#include <vector>

#include "isokit/render/color.hpp"

namespace isokit::render {

// width x height pixels, rows from the top, 3 bytes (r, g, b) per pixel, sRGB-encoded.
struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;

    bool empty() const { return width <= 0 || height <= 0; }
};

// An image filled with one colour. Throws Error for negative or absurd sizes.
Image make_image(int width, int height, Rgb8 fill);

inline Rgb8 pixel(const Image& image, int x, int y) {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + x) * 3;
    return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}
inline void set_pixel(Image& image, int x, int y, Rgb8 c) {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + x) * 3;
    image.rgb[i] = c.r;
    image.rgb[i + 1] = c.g;
    image.rgb[i + 2] = c.b;
}

// Fills a rectangle (clipped to the image).
void fill_rect(Image& image, int x, int y, int width, int height, Rgb8 c);
// Copies `src` into `dst` with its top-left corner at (x, y), clipped to `dst`.
void blit(Image& dst, const Image& src, int x, int y);

// The PNG file bytes of the image (stb_image_write, 8-bit RGB).
std::string encode_png(const Image& image);
// Writes the image as a PNG through AtomicFile: the target is either untouched or complete.
// Throws Error naming the path for an empty image or a write failure.
void write_png(const Image& image, const std::string& path);

}  // namespace isokit::render
