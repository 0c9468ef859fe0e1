#pragma once
// Draco compression of a triangle mesh for KHR_draco_mesh_compression (Edgebreaker connectivity,
// quantised positions and texture coordinates, octahedral normals, tangents as a lossless generic
// attribute so that their w stays exactly +-1).
#include <cstdint>
#include <string>
#include <vector>

#include "geometry_view.hpp"
#include "isokit/export/export_options.hpp"
#include "isokit/mesh.hpp"

namespace isokit {

// Draco unique attribute ids, for the extension's `attributes`; -1: absent.
struct DracoAttributeIds {
    int position = -1, normal = -1, texcoord = -1, tangent = -1;
};

// What a decoder gets back: Edgebreaker renumbers vertices (and may split non-manifold ones), so the
// glTF accessors must describe this, not the input.
struct DracoMesh {
    TriangleMesh mesh;
    std::vector<Vec2f> texcoords;  // empty unless encoded
    std::vector<Vec4f> tangents;   // empty unless encoded
};

struct DracoPayload {
    std::vector<std::uint8_t> bytes;  // the Draco bitstream (one glTF bufferView)
    DracoAttributeIds ids;
    DracoMesh decoded;
};

// Encodes and decodes once to learn the decoded counts and bounds. texcoords / tangents: null or one
// per vertex. Throws Error naming `path` if Draco fails. An empty mesh is not encodable (the caller
// writes it uncompressed).
DracoPayload encode_draco(const std::string& path, const GeometryView& mesh, const std::vector<Vec2f>* texcoords,
                          const std::vector<Vec4f>* tangents, const DracoOptions& options);

// Decodes a Draco mesh bitstream: attributes by unique id (normal, texcoord, tangent < 0: none);
// throws Error naming `path` for a malformed stream, a missing attribute or a wrong component count.
DracoMesh decode_draco(const std::string& path, const std::uint8_t* data, std::size_t size,
                       const DracoAttributeIds& ids);

}  // namespace isokit
