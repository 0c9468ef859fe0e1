#include "isokit/render/image.hpp"

#include <algorithm>
#include <string>

#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"

// The one translation unit holding stb_image_write's implementation. Static, so it cannot clash
// with another copy (tinygltf embeds one; Debian's libstb.so has one too and is not linked).
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace isokit::render {

// Large enough for any preview or grid, small enough that width * height * 3 fits an int
// (stb_image_write's interface).
constexpr int max_side = 16384;

Image make_image(int width, int height, Rgb8 fill) {
    if (width < 0 || height < 0 || width > max_side || height > max_side)
        throw Error("image size " + std::to_string(width) + "x" + std::to_string(height) + ": each side must be 0.." +
                    std::to_string(max_side));
    Image image;
    image.width = width;
    image.height = height;
    image.rgb.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
    for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
        image.rgb[i] = fill.r;
        image.rgb[i + 1] = fill.g;
        image.rgb[i + 2] = fill.b;
    }
    return image;
}

void fill_rect(Image& image, int x, int y, int width, int height, Rgb8 c) {
    const int x0 = std::max(x, 0), y0 = std::max(y, 0);
    const int x1 = std::min(x + width, image.width), y1 = std::min(y + height, image.height);
    for (int yy = y0; yy < y1; ++yy)
        for (int xx = x0; xx < x1; ++xx) set_pixel(image, xx, yy, c);
}

void blit(Image& dst, const Image& src, int x, int y) {
    const int x0 = std::max(x, 0), y0 = std::max(y, 0);
    const int x1 = std::min(x + src.width, dst.width), y1 = std::min(y + src.height, dst.height);
    if (x1 <= x0) return;
    for (int yy = y0; yy < y1; ++yy) {
        const auto* from = &src.rgb[(static_cast<std::size_t>(yy - y) * src.width + (x0 - x)) * 3];
        auto* to = &dst.rgb[(static_cast<std::size_t>(yy) * dst.width + x0) * 3];
        std::copy(from, from + static_cast<std::size_t>(x1 - x0) * 3, to);
    }
}

static void append_bytes(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

std::string encode_png(const Image& image) {
    if (image.empty() || image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
        throw Error("PNG: image is empty or its pixel buffer does not match " + std::to_string(image.width) + "x" +
                    std::to_string(image.height));
    std::string bytes;
    if (!stbi_write_png_to_func(append_bytes, &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3))
        throw Error("PNG: encoding failed");
    return bytes;
}

void write_png(const Image& image, const std::string& path) {
    std::string bytes;
    try {
        bytes = encode_png(image);
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
    write_file_atomically(path, bytes);
}

}  // namespace isokit::render
