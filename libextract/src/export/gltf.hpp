#pragma once
// glTF 2.0: .gltf (JSON + a .bin beside it, both committed together) and .glb. A root node (its
// matrix unless it is the identity) with one child node per mesh, each mesh one primitive:
// TRIANGLES with u16 indices when every index fits below 65535, else u32, or POINTS without indices. Optional
// compression: KHR_draco_mesh_compression (triangles) or EXT_meshopt_compression + KHR_mesh_quantization. An empty mesh
// is left out of its scene (glTF forbids zero-count accessors); a file with nothing to show holds a scene without
// nodes, with the provenance still in asset.extras.
#include <string>

#include "geometry_view.hpp"
#include "isokit/export/export_options.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/export/scene.hpp"

namespace isokit {

// binary: GLB container. A .gltf whose target is a device (no folder for a .bin) embeds the buffer
// (and any PNG) as base64 data URIs. The options were checked by the caller (mesh_io.cpp).
void write_gltf_scene(const std::string& path, const Scene& scene, const ExportOptions& options, bool binary);
// Points under the same root node, with options.placement as its matrix; mode POINTS, no material.
void write_gltf_points(const std::string& path, const GeometryView& points, const ExportOptions& options, bool binary);
MeshFile read_gltf(const std::string& path);

}  // namespace isokit
