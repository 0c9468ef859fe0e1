#pragma once
// glTF 2.0: .gltf (JSON + a .bin beside it, both committed together) and .glb. One node (with the
// placement matrix unless it is the identity), one mesh, one primitive: TRIANGLES with u16 indices
// when every index fits below 65535, else u32, or POINTS without indices. Optional compression:
// KHR_draco_mesh_compression (triangles) or EXT_meshopt_compression + KHR_mesh_quantization.
// An empty mesh or point cloud is a scene holding one node without a mesh (glTF forbids
// zero-count accessors), with the provenance still in asset.extras.
#include <string>

#include "geometry_view.hpp"
#include "isokit/export/export_options.hpp"
#include "isokit/export/mesh_io.hpp"

namespace isokit {

// binary: GLB container. A .gltf whose target is a device (no folder for a .bin) embeds the buffer
// as a base64 data URI.
void write_gltf(const std::string& path, const GeometryView& geometry, const ExportOptions& options,
                bool binary);
MeshFile read_gltf(const std::string& path);

}  // namespace isokit
