// isokit-openmesh.so: OBJ/OFF through OpenMesh's writers and OpenMesh's Decimater (see
// openmesh_plugin.hpp for why this is a plug-in). Everything here is hidden but the entry point.
#include "openmesh_plugin.hpp"

// MeshIO must come before the mesh kernel so that the readers/writers register themselves.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <exception>
#include <sstream>

#include "../bake/fine_side.hpp"
#include "isokit/version.hpp"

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

bool encode(const OpenMeshGeometry& g, const char* format, std::string& text, std::string& error) try {
    OMesh m;
    m.request_vertex_normals();
    std::vector<OMesh::VertexHandle> vh(g.positions.size());
    for (std::size_t i = 0; i < g.positions.size(); ++i) {
        const auto& p = g.positions[i];
        const auto& n = g.normals[i];
        vh[i] = m.add_vertex(OMesh::Point(p[0], p[1], p[2]));
        m.set_normal(vh[i], OMesh::Normal(n[0], n[1], n[2]));
    }
    for (std::size_t t = 0; t + 2 < g.indices.size(); t += 3) {
        if (!m.add_face(vh[g.indices[t]], vh[g.indices[t + 1]], vh[g.indices[t + 2]]).is_valid()) {
            error = "triangle " + std::to_string(t / 3) +
                    " makes the mesh non-manifold, which OpenMesh's OBJ/OFF writer cannot store; use PLY or glTF";
            return false;
        }
    }
    std::ostringstream out;
    const QuietOpenMesh quiet;
    // 9 significant digits read back to the same float.
    if (!OpenMesh::IO::write_mesh(m, out, format, OpenMesh::IO::Options::VertexNormal, 9)) {
        error = std::string("OpenMesh could not write the ") + format + " data";
        return false;
    }
    text = std::move(out).str();
    return true;
} catch (const std::exception& e) {
    error = std::string("OpenMesh: ") + e.what();
    return false;
}

// Refuses a collapse after which a face around the moved vertex would leave the side of the fine
// surface (keeps_side against the fine vertex normals, kept in a vertex property).
template <class MeshT>
class ModFineSideT : public OpenMesh::Decimater::ModBaseT<MeshT> {
public:
    DECIMATING_MODULE(ModFineSideT, MeshT, FineSide);
    explicit ModFineSideT(MeshT& mesh) : Base(mesh, true) {}
    void set_normals(OpenMesh::VPropHandleT<Vec3> normals) { normals_ = normals; }

    float collapse_priority(const CollapseInfo& ci) override {
        MeshT& m = Base::mesh();
        auto p = [&](typename MeshT::VertexHandle v) {
            const auto& q = v == ci.v0 ? ci.p1 : m.point(v);
            return Vec3{q[0], q[1], q[2]};
        };
        for (auto f = m.cvf_iter(ci.v0); f.is_valid(); ++f) {
            if (*f == ci.fl || *f == ci.fr) continue;
            auto fv = m.cfv_iter(*f);
            const auto a = *fv, b = *++fv, c = *++fv;
            auto n = [&](typename MeshT::VertexHandle v) { return m.property(normals_, v == ci.v0 ? ci.v1 : v); };
            if (!keeps_side(p(a), p(b), p(c), n(a), n(b), n(c))) return float(Base::ILLEGAL_COLLAPSE);
        }
        return float(Base::LEGAL_COLLAPSE);
    }

private:
    OpenMesh::VPropHandleT<Vec3> normals_;
};

bool decimate(const TriangleMesh& fine, std::size_t target, std::vector<std::uint32_t>& indices,
              std::string& error) try {
    OMesh m;
    std::vector<OMesh::VertexHandle> handles(fine.vertex_count());
    OpenMesh::VPropHandleT<std::uint32_t> origin;
    OpenMesh::VPropHandleT<Vec3> normals;
    m.add_property(origin);
    m.add_property(normals);
    for (std::size_t v = 0; v < fine.vertex_count(); ++v) {
        const auto& p = fine.positions[v];
        handles[v] = m.add_vertex(OMesh::Point(p[0], p[1], p[2]));
        m.property(origin, handles[v]) = static_cast<std::uint32_t>(v);
        m.property(normals, handles[v]) = to_double(fine.normals[v]);
    }
    for (std::size_t t = 0; t < fine.triangle_count(); ++t) {
        const std::uint32_t* v = &fine.indices[3 * t];
        if (!m.add_face(handles[v[0]], handles[v[1]], handles[v[2]]).is_valid()) {
            error = "the mesh is not edge-manifold at triangle " + std::to_string(t) + " (OpenMesh refused it)";
            return false;
        }
    }
    m.request_face_normals();  // ModNormalFlipping compares against them (and would say so on stderr)
    m.update_face_normals();
    m.request_vertex_status();
    m.request_edge_status();
    m.request_face_status();
    for (const auto v : m.vertices())
        if (m.is_boundary(v)) m.status(v).set_locked(true);

    using Decimater = OpenMesh::Decimater::DecimaterT<OMesh>;
    Decimater dec(m);
    OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle flipping;
    OpenMesh::Decimater::ModAspectRatioT<OMesh>::Handle aspect;
    typename ModFineSideT<OMesh>::Handle side;
    dec.add(quadric);
    dec.add(flipping);
    dec.add(aspect);
    dec.add(side);
    dec.module(quadric).unset_max_err();
    // Progressive limits between one collapse and the next; the fine-surface side is ModFineSideT's.
    dec.module(flipping).set_max_normal_deviation(60.0);
    dec.module(aspect).set_aspect_ratio(10.0f);
    dec.module(side).set_normals(normals);
    dec.initialize();
    dec.decimate_to_faces(0, target);
    m.garbage_collection();

    indices.clear();
    indices.reserve(3 * m.n_faces());
    for (const auto f : m.faces())
        for (const auto v : m.fv_range(f)) indices.push_back(m.property(origin, v));
    return true;
} catch (const std::exception& e) {
    error = std::string("OpenMesh: ") + e.what();
    return false;
}

const OpenMeshPlugin plugin{version, openmesh_plugin_layout(), encode, decimate};

}  // namespace

}  // namespace isokit

extern "C" __attribute__((visibility("default"))) const isokit::OpenMeshPlugin* isokit_openmesh_plugin() {
    return &isokit::plugin;
}
