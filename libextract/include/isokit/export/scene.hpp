#pragma once
// A glTF scene: several named meshes, each with its own material, under one root node that maps
// the volume's world frame into glTF's (metres, +Y up). Vertex data stays in the volume's world
// units so that quantisation (Draco, meshopt) is unchanged; the root node carries the unit change and
// the axis change, and has a positive determinant.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "isokit/export/export_options.hpp"
#include "isokit/mesh.hpp"

namespace isokit {

// glTF metallic-roughness material. The defaults are the house look: roughness 0.45 and no metal
// match the renderer's Blinn-Phong (exponent 40, i.e. a Beckmann slope sqrt(2 / 42) = 0.22 =
// roughness^2), so three.js and Blender shade a surface as `isokit render` does. A normal map is an 8-bit RGB PNG in
// tangent space (glTF convention: +Y green, bitangent = cross(N, T) * T.w), sampled with TEXCOORD_0.
struct SceneMaterial {
    std::string name;
    std::array<float, 4> base_color{0.6724f, 0.6445f, 0.5776f, 1.0f};  // linear RGBA (the renderer's sRGB #D6D2C8)
    float metallic = 0.0f;
    float roughness = 0.45f;
    bool double_sided = false;                     // true only for open surfaces
    std::vector<std::uint8_t> normal_texture_png;  // empty: no normal map
};

// One mesh of the scene. texcoords and tangents are either empty or one per vertex; tangents are
// unit xyz with w = +-1 (MikkTSpace), required when the material has a normal map.
struct SceneMesh {
    std::string name;
    const TriangleMesh* mesh = nullptr;
    const std::vector<Vec2f>* texcoords = nullptr;
    const std::vector<Vec4f>* tangents = nullptr;
    SceneMaterial material;
    std::optional<double> iso;  // written to the mesh's extras when given
};

struct Scene {
    std::vector<SceneMesh> meshes;
    // Column-major 4x4 (glTF node.matrix) of the root node: world units and axes -> glTF.
    std::array<double, 16> root{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

// Linear RGBA of surface i of a scene: the renderer's surface colour, then the Okabe-Ito
// colour-blind-safe colours (orange, sky blue, green, ...), repeating after 8.
std::array<float, 4> palette_color(std::size_t i);

// The house material for `mesh` with the given colour: double-sided only when the surface is open
// (has boundary edges), so that its inside shows where the surface was cut.
SceneMaterial surface_material(const TriangleMesh& mesh, const std::array<float, 4>& base_color, std::string name = {});

// Writes `scene` as .glb or .gltf (+ .bin and one PNG per normal map beside it, named
// <stem>_normal<k>.png, all committed together); the format comes from the name or options.format.
// Compression (options.draco / options.meshopt) applies to every mesh and every attribute: Draco
// quantises TEXCOORD_0 to options.draco.texcoord_bits and keeps tangents lossless; meshopt stores
// [0, 1] texture coordinates as normalized u16 and tangents octahedrally with w exactly +-1.
// options.placement must be the identity (Scene::root is the placement). An empty mesh is left out
// (glTF has no empty accessors); a scene of empty meshes has no nodes. Throws Error naming the path and the mesh for a
// bad mesh, attribute counts that differ, a tangent w other than +-1, a normal map without texture coordinates and
// tangents or that is not a PNG, a root with a determinant <= 0, or any I/O failure (no file is left behind).
void write_scene(const std::string& path, const Scene& scene, const ExportOptions& options = {});

}  // namespace isokit
