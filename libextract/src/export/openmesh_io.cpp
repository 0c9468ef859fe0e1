#include "openmesh_io.hpp"

#include "../openmesh/openmesh_plugin.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"

namespace isokit {

void write_openmesh(const std::string& path, const GeometryView& g, ExportFormat format, bool durable) {
    check_geometry(path, g);
    const char* ext = format == ExportFormat::obj ? "obj" : "off";
    const OpenMeshGeometry om{
        *g.positions, *g.normals,
        g.points() ? std::span<const std::uint32_t>() : std::span<const std::uint32_t>(*g.indices)};
    std::string text, error;
    if (!openmesh_plugin(path + ": " + (format == ExportFormat::obj ? "OBJ" : "OFF") + " output")
             .encode(om, ext, text, error))
        throw Error(path + ": " + error);
    write_file_atomically(path, text, durable);
}

}  // namespace isokit
