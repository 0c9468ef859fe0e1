#include <catch2/catch.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "isokit/export/mesh_io.hpp"
#include "test_meshes.hpp"

using namespace isokit;
using namespace isokit::test;

// Read back with OpenMesh itself (isokit does not read OBJ/OFF; these files are our own).
TEST_CASE("OBJ and OFF through OpenMesh keep positions, normals and a closed topology", "[openmesh]") {
    const std::string dir = scratch("openmesh");
    const TriangleMesh m = icosphere(3, 2.0, {1, 1, 1});
    const ExportOptions defaults;  // a named object: GCC 12 warns falsely (maybe-uninitialized) on the temporary
    for (const char* name : {"/m.obj", "/m.off"}) {
        INFO(name);
        write_mesh(dir + name, m, defaults);
        OpenMesh::TriMesh_ArrayKernelT<> om;
        om.request_vertex_normals();
        OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexNormal;
        REQUIRE(OpenMesh::IO::read_mesh(om, dir + name, opt));
        REQUIRE(opt.check(OpenMesh::IO::Options::VertexNormal));
        REQUIRE(om.n_vertices() == m.positions.size());
        REQUIRE(om.n_faces() == m.triangle_count());
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            const auto v = om.vertex_handle(static_cast<int>(i));
            const auto p = om.point(v);
            const auto n = om.normal(v);
            CHECK(Vec3f{p[0], p[1], p[2]} == m.positions[i]);  // 9 significant digits: exact floats
            CHECK(angle_deg({n[0], n[1], n[2]}, m.normals[i]) < 1e-4);
        }
        std::size_t f = 0;
        for (auto face : om.faces()) {
            std::vector<std::uint32_t> corners;
            for (auto v : om.fv_range(face)) corners.push_back(static_cast<std::uint32_t>(v.idx()));
            CHECK(corners == std::vector<std::uint32_t>(m.indices.begin() + 3 * f, m.indices.begin() + 3 * f + 3));
            ++f;
        }
        CHECK_THROWS_WITH(read_mesh(dir + name), Catch::Contains("reads only PLY and glTF"));
        // A closed genus-0 surface: V - E + F = 2 and no boundary.
        CHECK(long(om.n_vertices()) - long(om.n_edges()) + long(om.n_faces()) == 2);
        std::size_t boundary = 0;
        for (auto h : om.halfedges()) boundary += om.is_boundary(h);
        CHECK(boundary == 0);
    }
}
