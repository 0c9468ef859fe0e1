#pragma once
// A glTF scene: several named meshes, each with its own material, under one root node that maps
// the volume's world frame into glTF's (metres, +Y up). Vertex data stays in the volume's world
// units so that quantisation (Draco, meshopt) is unchanged; the root node carries the unit change and
// the axis change, and has a positive determinant.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "isokit/export/export_options.hpp"
#include "isokit/mesh.hpp"

namespace isokit {

// glTF metallic-roughness material. A normal map is an 8-bit RGB PNG in tangent space (glTF
// convention: +Y green, bitangent = cross(N, T) * T.w), sampled with TEXCOORD_0.
struct SceneMaterial {
    std::string name;
    std::array<float, 4> base_color{0.8f, 0.8f, 0.8f, 1.0f};  // linear RGBA
    float metallic = 0.0f;
    float roughness = 0.5f;
    bool double_sided = false;                    // true only for open surfaces
    std::vector<std::uint8_t> normal_texture_png; // empty: no normal map
};

// One mesh of the scene. texcoords and tangents are either empty or one per vertex; tangents are
// unit xyz with w = +-1 (MikkTSpace), required when the material has a normal map.
struct SceneMesh {
    std::string name;
    const TriangleMesh* mesh = nullptr;
    const std::vector<Vec2f>* texcoords = nullptr;
    const std::vector<Vec4f>* tangents = nullptr;
    SceneMaterial material;
};

struct Scene {
    std::vector<SceneMesh> meshes;
    // Column-major 4x4 (glTF node.matrix) of the root node: world units and axes -> glTF.
    std::array<double, 16> root{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

}  // namespace isokit
