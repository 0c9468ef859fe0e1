#include "isokit/render/color.hpp"

#include <algorithm>
#include <cmath>

namespace isokit::render {

float srgb_to_linear(float encoded) {
    const float c = std::clamp(encoded, 0.0f, 1.0f);
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float linear) {
    // NaN must not reach an image: treat it as black.
    const float c = std::isnan(linear) ? 0.0f : std::clamp(linear, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

Rgb to_linear(Rgb8 c) {
    return {srgb_to_linear(c.r / 255.0f), srgb_to_linear(c.g / 255.0f), srgb_to_linear(c.b / 255.0f)};
}

static std::uint8_t quantize(float encoded) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(encoded, 0.0f, 1.0f) * 255.0f));
}

Rgb8 to_srgb8(const Rgb& c) {
    return {quantize(linear_to_srgb(c.r)), quantize(linear_to_srgb(c.g)), quantize(linear_to_srgb(c.b))};
}

}  // namespace isokit::render
