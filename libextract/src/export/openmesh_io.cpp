#include "openmesh_io.hpp"

// MeshIO must come before the mesh kernel so that the readers/writers register themselves.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <sstream>

#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"

namespace isokit {

namespace {

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// OpenMesh reports progress ("[OBJWriter] : write file") on stdout, where it would corrupt the
// CLI's --json output; silence its log streams for the duration of one call.
class QuietOpenMesh {
public:
    QuietOpenMesh() : out_(omout().is_enabled()), log_(omlog().is_enabled()) {
        omout().disable();
        omlog().disable();
    }
    ~QuietOpenMesh() {
        if (out_) omout().enable();
        if (log_) omlog().enable();
    }

private:
    bool out_, log_;
};

}  // namespace

void write_openmesh(const std::string& path, const GeometryView& g, ExportFormat format) {
    check_geometry(path, g);
    OMesh m;
    m.request_vertex_normals();
    std::vector<OMesh::VertexHandle> vh(g.vertex_count());
    const auto& p = *g.positions;
    const auto& n = *g.normals;
    for (std::size_t i = 0; i < p.size(); ++i) {
        vh[i] = m.add_vertex(OMesh::Point(p[i][0], p[i][1], p[i][2]));
        m.set_normal(vh[i], OMesh::Normal(n[i][0], n[i][1], n[i][2]));
    }
    if (!g.points()) {
        const auto& idx = *g.indices;
        for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
            if (!m.add_face(vh[idx[t]], vh[idx[t + 1]], vh[idx[t + 2]]).is_valid())
                throw Error(
                    path + ": triangle " + std::to_string(t / 3) +
                    " makes the mesh non-manifold, which OpenMesh's OBJ/OFF writer cannot store; use PLY or glTF");
        }
    }
    std::ostringstream out;
    const QuietOpenMesh quiet;
    const std::string ext = format == ExportFormat::obj ? "obj" : "off";
    // 9 significant digits read back to the same float.
    if (!OpenMesh::IO::write_mesh(m, out, ext, OpenMesh::IO::Options::VertexNormal, 9))
        throw Error(path + ": OpenMesh could not write the " + ext + " data");
    write_file_atomically(path, out.str());
}

}  // namespace isokit
