#pragma once
// The export module's entry points: write a mesh or point cloud in the format its name asks for,
// read one back. Every write is atomic (isokit/atomic_file.hpp): on any failure the target keeps
// its previous content and an isokit::Error names the path and the problem.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "isokit/export/export_options.hpp"
#include "isokit/mesh.hpp"

namespace isokit {

// Writes a triangle mesh: .ply (binary LE, or ASCII), .gltf (+ .bin beside it) or .glb (optionally
// Draco or meshopt compressed), .obj, .off. Throws Error for a bad mesh (index out of range, sizes
// that differ, NaN/Inf, more vertices than u32 indices can address), a size beyond a format's
// limit (GLB 2 GiB), options that do not fit the format (Draco for PLY), or any I/O failure.
void write_mesh(const std::string& path, const TriangleMesh& mesh, const ExportOptions& options = {});

// Writes oriented points: PLY without faces, glTF/GLB with mode POINTS (meshopt allowed; Draco is
// refused: KHR_draco_mesh_compression covers triangles only), OBJ/OFF vertices only.
void write_points(const std::string& path, const PointCloud& points, const ExportOptions& options = {});

// A primitive's glTF material as far as isokit reads it: the metallic-roughness base colour and the
// normal map. The texture stays encoded (the image's bytes as the file holds them, PNG or JPEG);
// decoding is the consumer's (the renderer's) business.
struct MeshFileMaterial {
    std::string name;
    std::array<float, 4> base_color{1, 1, 1, 1};  // linear RGBA (baseColorFactor; glTF's default is white)
    bool double_sided = false;
    std::vector<std::uint8_t> normal_texture;  // encoded image; empty: no normalTexture
    std::string normal_texture_name;           // for messages: the image's uri, or "image K (bufferView V)"
    float normal_scale = 1;                    // normalTexture.scale
    int normal_texcoord = 0;                   // normalTexture.texCoord: which TEXCOORD_n it is sampled with
};

// One glTF mesh primitive as its scene holds it: `mesh` has the transforms of the nodes below the
// scene's top-level node applied (for isokit's scenes: the stored floats bit for bit, or the meshopt
// dequantisation), `root` is that top-level node's matrix (Scene::root).
struct MeshFilePart {
    std::string name;  // glTF mesh name
    TriangleMesh mesh;
    std::vector<Vec2f> texcoords;              // TEXCOORD_0, if present
    std::vector<Vec4f> tangents;               // TANGENT, if present
    std::optional<MeshFileMaterial> material;  // none: the primitive names no material
    std::array<double, 16> root{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

// `part` with the column-major 4x4 matrix `m` applied: positions, normals (inverse transpose,
// renormalised), tangents (linear part, renormalised; w flips under a mirroring m). With m =
// part.root it is the part in scene coordinates, as MeshFile::mesh holds it.
MeshFilePart transformed(MeshFilePart part, const std::array<double, 16>& m);

// What a file held. positions/normals are in scene coordinates (glTF: every node transform applied;
// for isokit's files with identity placement that is the written positions, bit for bit): all
// meshes of a scene in one, in node order.
struct MeshFile {
    TriangleMesh mesh;                // indices empty for point clouds
    bool points = false;              // PLY without a face element, glTF mode POINTS
    std::string generator;            // glTF asset.generator or the PLY "generator" comment, if any
    std::vector<MeshFilePart> parts;  // glTF: one per primitive with data; empty for PLY
};

// Reads .ply (binary LE/BE, ASCII), .gltf/.glb (plain, Draco, meshopt); throws Error naming the file
// for anything malformed, truncated or unsupported (OBJ/OFF included: they are write-only), a
// normalTexture's image included (missing file, bad bufferView or data URI).
MeshFile read_mesh_file(const std::string& path);
// Same, insisting on triangles / points.
TriangleMesh read_mesh(const std::string& path);
PointCloud read_points(const std::string& path);

// Resolves the format of `path` (extension, or options.format when given); throws Error naming the
// path when it cannot.
ExportFormat export_format_for(const std::string& path, ExportFormat requested = ExportFormat::automatic);

}  // namespace isokit
