#include <catch2/catch.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "isokit/export/mesh_io.hpp"
#include "test_meshes.hpp"

using namespace isokit;
using namespace isokit::test;

TEST_CASE("OBJ and OFF through OpenMesh keep positions, normals and a closed topology", "[openmesh]") {
    const std::string dir = scratch("openmesh");
    const TriangleMesh m = icosphere(3, 2.0, {1, 1, 1});
    for (const char* name : {"/m.obj", "/m.off"}) {
        INFO(name);
        write_mesh(dir + name, m);
        const TriangleMesh r = read_mesh(dir + name);
        REQUIRE(r.positions.size() == m.positions.size());
        CHECK(r.indices == m.indices);
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            CHECK(r.positions[i] == m.positions[i]);  // 9 significant digits: exact floats
            CHECK(angle_deg(r.normals[i], m.normals[i]) < 1e-4);
        }
        // OpenMesh's own view of the file: a closed genus-0 surface (V - E + F = 2, no boundary).
        OpenMesh::TriMesh_ArrayKernelT<> om;
        REQUIRE(OpenMesh::IO::read_mesh(om, dir + name));
        CHECK(long(om.n_vertices()) - long(om.n_edges()) + long(om.n_faces()) == 2);
        std::size_t boundary = 0;
        for (auto h : om.halfedges()) boundary += om.is_boundary(h);
        CHECK(boundary == 0);
    }
}
