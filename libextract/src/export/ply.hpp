#pragma once
// Stanford PLY. Written: binary little-endian (default) or ASCII, vertex properties
// `float x y z nx ny nz`, faces `list uchar uint vertex_indices`, point clouds without a face
// element; provenance as `comment` lines. Read: ASCII and binary of either byte order, any scalar
// property types, polygons fan-triangulated, unknown elements and properties skipped.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "geometry_view.hpp"
#include "isokit/export/export_options.hpp"
#include "isokit/export/mesh_io.hpp"

namespace isokit {

// The header write_ply writes: binary or ASCII per options, provenance comments, `vertices`
// vertices and, unless nullopt (a point cloud), `triangles` faces. For writers that stream the body.
std::string ply_header(std::size_t vertices, std::optional<std::size_t> triangles, const ExportOptions& options);

// Binary PLY body records, little-endian whatever the host: a vertex is x y z nx ny nz as floats
// (kPlyVertexRecord bytes), a face the count byte 3 and three u32 indices (kPlyFaceRecord bytes).
constexpr std::size_t kPlyVertexRecord = 24, kPlyFaceRecord = 13;

// Packs `count` vertices into `out` (count * kPlyVertexRecord bytes).
void pack_ply_vertices(const Vec3f* positions, const Vec3f* normals, std::size_t count, unsigned char* out);
// Packs `count` triangles (3 * count indices) into `out` (count * kPlyFaceRecord bytes), adding
// `base` to every index (a slab's indices are relative to its first vertex).
void pack_ply_faces(const std::uint32_t* indices, std::size_t count, std::uint64_t base, unsigned char* out);

void write_ply(const std::string& path, const GeometryView& geometry, const ExportOptions& options);
MeshFile read_ply(const std::string& path);

}  // namespace isokit
