#include "isokit/export/scene.hpp"

#include "isokit/mesh_components.hpp"

namespace isokit {

std::array<float, 4> palette_color(std::size_t i) {
    static constexpr std::array<float, 4> colors[] = {
        {0.6724f, 0.6445f, 0.5776f, 1.0f},  // sRGB #D6D2C8, the renderer's front faces
        {0.7913f, 0.3467f, 0.0000f, 1.0f},  // #E69F00 orange
        {0.0931f, 0.4564f, 0.8148f, 1.0f},  // #56B4E9 sky blue
        {0.0000f, 0.3419f, 0.1714f, 1.0f},  // #009E73 bluish green
        {0.6038f, 0.1912f, 0.3864f, 1.0f},  // #CC79A7 reddish purple
        {0.6654f, 0.1119f, 0.0000f, 1.0f},  // #D55E00 vermillion
        {0.0000f, 0.1683f, 0.4452f, 1.0f},  // #0072B2 blue
        {0.8714f, 0.7758f, 0.0545f, 1.0f},  // #F0E442 yellow
    };
    return colors[i % std::size(colors)];
}

SceneMaterial surface_material(const TriangleMesh& mesh, const std::array<float, 4>& base_color, std::string name) {
    SceneMaterial m;
    m.name = std::move(name);
    m.base_color = base_color;
    m.double_sided = boundary_edge_count(mesh) > 0;
    return m;
}

}  // namespace isokit
