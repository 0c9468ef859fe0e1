#pragma once
// The meshes of a glTF/PLY file as the renderer shows them: each glTF mesh in its material's base
// colour, with its normal map decoded (render and compare --baked). Mapping only: the shading is the
// renderer's (Scene::set_color, Scene::set_normal_map).
#include <optional>
#include <string>
#include <vector>

#include "isokit/export/mesh_io.hpp"
#include "isokit/metrics/normal_error.hpp"
#include "isokit/render/embree_scene.hpp"
#include "isokit/render/normal_map.hpp"

namespace isokit::cli {

// One mesh to render, with its look.
struct Surface {
    TriangleMesh mesh;
    std::string name;
    std::optional<double> iso;
    std::optional<render::Rgb> color;  // none: the renderer's surface colour
    float opacity = 1;
    std::vector<Vec2f> texcoords;  // with normal_map, one per vertex
    std::vector<Vec4f> tangents;
    std::optional<render::NormalTexture> normal_map;
    std::optional<NormalErrors> error;  // with --color-by error
};

// Linear RGB of a linear RGBA colour (glTF baseColorFactor, palette_color).
render::Rgb linear_rgb(const std::array<float, 4>& c);

// Where a glTF part is drawn: `scene` puts it in its scene (the root node applied, glTF's +Y up
// turned into the renderer's +z up: an isokit scene comes back in its volume's world frame, in
// metres, any other stands upright); `world` keeps it below the root node, i.e. in the world units
// and frame of the volume isokit extracted it from (to match a surface extracted on the spot).
enum class PartFrame { scene, world };

// A glTF part with its material's colour and, when `use_map`, its normal map. A map the renderer
// cannot apply is an Error naming `file` and the mesh: sampled with a TEXCOORD other than 0, no
// TEXCOORD_0, no TANGENT (no tangents are generated), an image that does not decode.
Surface file_surface(const std::string& file, MeshFilePart part, bool use_map, PartFrame frame);

// Every mesh of a mesh file (PLY: one, in its own units; glTF: one per part). Throws like file_surface.
std::vector<Surface> file_surfaces(const std::string& file, MeshFile mesh_file, bool use_map, PartFrame frame);

// Adds the surface to the scene with its colour, opacity and normal map (moved out of `s`);
// returns the geometry id (Scene::no_geometry for an empty mesh).
std::size_t add_surface(render::Scene& scene, Surface& s);

}  // namespace isokit::cli
