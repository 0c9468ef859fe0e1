#pragma once
// Draco compression of a triangle mesh for KHR_draco_mesh_compression (Edgebreaker connectivity,
// quantised positions, octahedral normals).
#include <cstdint>
#include <string>
#include <vector>

#include "geometry_view.hpp"
#include "isokit/export/export_options.hpp"
#include "isokit/mesh.hpp"

namespace isokit {

struct DracoPayload {
    std::vector<std::uint8_t> bytes;  // the Draco bitstream (one glTF bufferView)
    int position_id = -1, normal_id = -1;  // Draco unique attribute ids, for the extension's `attributes`
    // The mesh a decoder gets back: Edgebreaker renumbers vertices (and may split non-manifold ones),
    // so the glTF accessors must describe this, not the input.
    TriangleMesh decoded;
};

// Encodes and decodes once to learn the decoded counts and bounds. Throws Error naming `path` if
// Draco fails. An empty mesh is not encodable (the caller writes it uncompressed).
DracoPayload encode_draco(const std::string& path, const GeometryView& mesh, const DracoOptions& options);

// Decodes a Draco mesh bitstream: attributes by unique id (normal_id < 0: none); throws Error naming
// `path` for a malformed stream, a missing attribute or a wrong component count.
TriangleMesh decode_draco(const std::string& path, const std::uint8_t* data, std::size_t size, int position_id,
                          int normal_id);

}  // namespace isokit
