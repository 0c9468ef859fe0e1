#pragma once
// Colours: linear-light floats for shading, 8-bit sRGB for images. Shading sums and averages
// light in linear units; only the final pixel is encoded (IEC 61966-2-1 sRGB transfer curve).
#include <cstdint>

#include "isokit/vec.hpp"

namespace isokit::render {

// 8-bit sRGB-encoded colour, as stored in images.
struct Rgb8 {
    std::uint8_t r = 0, g = 0, b = 0;
    friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

// Linear-light colour, components nominally 0..1 (sums of lights may exceed 1 before encoding).
struct Rgb {
    float r = 0, g = 0, b = 0;
};

inline Rgb operator+(const Rgb& a, const Rgb& b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
inline Rgb operator*(float s, const Rgb& a) { return {s * a.r, s * a.g, s * a.b}; }
inline Rgb operator*(const Rgb& a, const Rgb& b) { return {a.r * b.r, a.g * b.g, a.b * b.b}; }
// The operators above would hide isokit's vector operators inside this namespace: keep both visible.
using isokit::operator+;
using isokit::operator-;
using isokit::operator*;

// sRGB transfer curve: encoded value (0..1) to linear light and back. Inputs are clamped to 0..1.
float srgb_to_linear(float encoded);
float linear_to_srgb(float linear);

// Decodes an 8-bit sRGB colour to linear light.
Rgb to_linear(Rgb8 c);
// Encodes linear light to 8-bit sRGB (clamped, rounded to nearest).
Rgb8 to_srgb8(const Rgb& c);

}  // namespace isokit::render
