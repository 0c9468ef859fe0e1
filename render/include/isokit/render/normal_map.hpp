#pragma once
// Tangent-space normal maps as glTF defines them (material.normalTexture): texel (r, g, b) holds
// (x, y, z) = (2 * c / 255 - 1) * (scale, scale, 1) in the frame (T, B, N) of the surface, with T the
// interpolated TANGENT, N the interpolated normal and B = cross(N, T) * w; +Y is green (OpenGL).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "isokit/vec.hpp"

namespace isokit::render {

// A decoded normal map: width x height texels, rows from the top (texture coordinate v = 0 is the
// first row, as in glTF), 3 bytes (r, g, b) per texel, linear data (no sRGB curve).
struct NormalTexture {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
    float scale = 1;  // normalTexture.scale: multiplies x and y
};

// Decodes an encoded image (PNG or JPEG, stb_image) to 8-bit RGB. Throws Error naming `what` for
// bytes that do not decode or an image larger than 16384 texels a side.
NormalTexture decode_normal_texture(std::span<const std::uint8_t> encoded, const std::string& what);

// The tangent-space vector at texture coordinates (u, v): bilinear between the four nearest texel
// centres, clamped to the edge (texel centres at (i + 0.5) / width), then decoded; not normalised.
Vec3 sample_normal_texture(const NormalTexture& texture, double u, double v);

// The mapped shading normal: normalize(T * x + B * y + N * z), with n and t normalised first and
// B = cross(n, t) * w. Falls back to n where the tangent is zero or parallel to n.
Vec3 apply_normal_map(const Vec3& n, const Vec3& t, double w, const Vec3& tangent_space);

}  // namespace isokit::render
