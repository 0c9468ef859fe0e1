#pragma once
// OBJ and OFF through OpenMesh's own writers (positions and vertex normals), in the OpenMesh
// plug-in (src/openmesh/openmesh_plugin.hpp). OpenMesh stores a
// half-edge mesh, so a non-manifold triangle is refused with an Error rather than dropped.
// Write-only: OpenMesh 9.0's OBJ reader corrupts the heap on damaged input (found by
// tests/export/test_corruption.cpp), so isokit does not read OBJ/OFF.
#include <string>

#include "geometry_view.hpp"
#include "isokit/export/export_options.hpp"
#include "isokit/export/mesh_io.hpp"

namespace isokit {

// format: ExportFormat::obj or ExportFormat::off. Written atomically (`durable`: AtomicFile's).
void write_openmesh(const std::string& path, const GeometryView& geometry, ExportFormat format, bool durable);

}  // namespace isokit
