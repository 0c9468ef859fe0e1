#pragma once
// Blinn-Phong shading (Blinn, "Models of light reflection for computer synthesized pictures",
// 1977) of one surface point under directional lights, in linear light.
#include <span>

#include "isokit/render/color.hpp"
#include "isokit/vec.hpp"

namespace isokit::render {

struct Material {
    double ambient = 0.06;  // fraction of the albedo seen without any light
    double diffuse = 0.85;
    double specular = 0.25;  // white highlight strength
    double shininess = 40;   // Blinn-Phong exponent
};

// A directional light as seen from the shaded point: unit direction toward the light, intensity,
// and whether it reaches the point (shadow rays set this to false).
struct LightSample {
    Vec3 direction;
    double intensity = 1;
    bool visible = true;
};

// Radiance leaving the point toward the eye: ambient + sum over lights of
// intensity * (diffuse * albedo * max(0, n.l) + specular * max(0, n.h)^shininess), h the unit
// half vector of l and `to_eye`. `normal` and `to_eye` are unit vectors.
Rgb shade_blinn_phong(const Vec3& normal, const Vec3& to_eye, const Rgb& albedo, const Material& material,
                      std::span<const LightSample> lights);

}  // namespace isokit::render
