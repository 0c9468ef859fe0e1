#include "isokit/render/normal_map.hpp"

// Static, so that the decoder stays private to the library (a program linking it may have its own).
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#include <stb/stb_image.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <memory>

#include "isokit/error.hpp"

namespace isokit::render {

NormalTexture decode_normal_texture(std::span<const std::uint8_t> encoded, const std::string& what) {
    if (encoded.empty()) throw Error(what + ": the normal map image is empty");
    if (encoded.size() > static_cast<std::size_t>(INT_MAX)) throw Error(what + ": the normal map image is too large");
    int w = 0, h = 0, channels = 0;
    const int size = static_cast<int>(encoded.size());
    if (!stbi_info_from_memory(encoded.data(), size, &w, &h, &channels))
        throw Error(what + ": the normal map does not decode (" + stbi_failure_reason() + ")");
    if (w < 1 || h < 1 || w > 16384 || h > 16384)
        throw Error(what + ": the normal map is " + std::to_string(w) + "x" + std::to_string(h) +
                    " texels (each side must be 1..16384)");
    // 16-bit PNGs come down to 8 bits: the renderer's shading does not need more.
    std::unique_ptr<stbi_uc, void (*)(void*)> data(stbi_load_from_memory(encoded.data(), size, &w, &h, &channels, 3),
                                                   stbi_image_free);
    if (!data) throw Error(what + ": the normal map does not decode (" + stbi_failure_reason() + ")");
    NormalTexture t;
    t.width = w;
    t.height = h;
    t.rgb.assign(data.get(), data.get() + static_cast<std::size_t>(w) * h * 3);
    return t;
}

Vec3 sample_normal_texture(const NormalTexture& t, double u, double v) {
    // Texel centres sit at (i + 0.5) / size; clamp-to-edge holds the outer texels beyond them.
    const double x = std::clamp(u * t.width - 0.5, 0.0, t.width - 1.0);
    const double y = std::clamp(v * t.height - 0.5, 0.0, t.height - 1.0);
    const int x0 = std::isfinite(x) ? static_cast<int>(x) : 0, y0 = std::isfinite(y) ? static_cast<int>(y) : 0;
    const int x1 = std::min(x0 + 1, t.width - 1), y1 = std::min(y0 + 1, t.height - 1);
    const double fx = std::isfinite(x) ? x - x0 : 0, fy = std::isfinite(y) ? y - y0 : 0;
    auto texel = [&](int i, int j, int c) {
        return static_cast<double>(t.rgb[(static_cast<std::size_t>(j) * t.width + i) * 3 + c]);
    };
    Vec3 out;
    for (int c = 0; c < 3; ++c) {
        const double top = (1 - fx) * texel(x0, y0, c) + fx * texel(x1, y0, c);
        const double bottom = (1 - fx) * texel(x0, y1, c) + fx * texel(x1, y1, c);
        out[c] = 2.0 * ((1 - fy) * top + fy * bottom) / 255.0 - 1.0;
    }
    out[0] *= t.scale;
    out[1] *= t.scale;
    return out;
}

Vec3 apply_normal_map(const Vec3& n, const Vec3& t, double w, const Vec3& ts) {
    const double ln = length(n), lt = length(t);
    if (!(ln > 0)) return n;
    const Vec3 nn = (1.0 / ln) * n;
    if (!(lt > 0)) return nn;
    const Vec3 tt = (1.0 / lt) * t;
    const Vec3 b = (w < 0 ? -1.0 : 1.0) * cross(nn, tt);
    const Vec3 m = ts[0] * tt + ts[1] * b + ts[2] * nn;
    const double lm = length(m);
    return std::isfinite(lm) && lm > 0 ? (1.0 / lm) * m : nn;
}

}  // namespace isokit::render
