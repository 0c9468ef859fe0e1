#include "isokit/render/shading.hpp"

#include <algorithm>
#include <cmath>

namespace isokit::render {

Rgb shade_blinn_phong(const Vec3& normal, const Vec3& to_eye, const Rgb& albedo, const Material& material,
                      std::span<const LightSample> lights) {
    Rgb out = static_cast<float>(material.ambient) * albedo;
    for (const LightSample& light : lights) {
        if (!light.visible || light.intensity <= 0) continue;
        const double ndotl = dot(normal, light.direction);
        if (ndotl <= 0) continue;  // the light is behind the surface as its normal says
        const Vec3 h = light.direction + to_eye;
        const double hl = length(h);
        const double ndoth = hl > 0 ? std::max(0.0, dot(normal, h) / hl) : 0.0;
        const double spec = material.specular * std::pow(ndoth, material.shininess);
        const float d = static_cast<float>(light.intensity * material.diffuse * ndotl);
        const float s = static_cast<float>(light.intensity * spec);
        out = out + d * albedo + Rgb{s, s, s};
    }
    return out;
}

}  // namespace isokit::render
