#pragma once
// Stanford PLY. Written: binary little-endian (default) or ASCII, vertex properties
// `float x y z nx ny nz`, faces `list uchar uint vertex_indices`, point clouds without a face
// element; provenance as `comment` lines. Read: ASCII and binary of either byte order, any scalar
// property types, polygons fan-triangulated, unknown elements and properties skipped.
#include <optional>
#include <string>

#include "geometry_view.hpp"
#include "isokit/export/export_options.hpp"
#include "isokit/export/mesh_io.hpp"

namespace isokit {

// The header write_ply writes: binary or ASCII per options, provenance comments, `vertices`
// vertices and, unless nullopt (a point cloud), `triangles` faces. For writers that stream the body.
std::string ply_header(std::size_t vertices, std::optional<std::size_t> triangles, const ExportOptions& options);

void write_ply(const std::string& path, const GeometryView& geometry, const ExportOptions& options);
MeshFile read_ply(const std::string& path);

}  // namespace isokit
