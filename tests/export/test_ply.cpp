#include <catch2/catch.hpp>

#include <cstring>

#include "isokit/error.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/version.hpp"
#include "test_meshes.hpp"

using namespace isokit;
using namespace isokit::test;

namespace {

void require_same(const TriangleMesh& a, const TriangleMesh& b) {
    REQUIRE(a.positions.size() == b.positions.size());
    REQUIRE(a.normals.size() == b.normals.size());
    REQUIRE(a.indices == b.indices);
    // Bit-exact, not approximately equal.
    REQUIRE(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3f)) == 0);
    REQUIRE(std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(Vec3f)) == 0);
}

}  // namespace

TEST_CASE("PLY binary: the layout other tools read, and a byte-exact round trip", "[ply]") {
    const std::string dir = scratch("ply_binary");
    const TriangleMesh m = icosphere(3, 1.5, {0.25, -1, 2});
    ExportOptions o;
    o.metadata.volume = "sample:sphere";
    o.metadata.iso = 0.5;
    o.metadata.filter = "goss:4:7";
    write_mesh(dir + "/a.ply", m, o);
    const std::string bytes = slurp(dir + "/a.ply");
    const std::size_t end = bytes.find("end_header\n") + 11;
    const std::string header = bytes.substr(0, end);
    CHECK(header.rfind("ply\nformat binary_little_endian 1.0\n", 0) == 0);
    CHECK(header.find("element vertex 642\n"
                      "property float x\nproperty float y\nproperty float z\n"
                      "property float nx\nproperty float ny\nproperty float nz\n"
                      "element face 1280\nproperty list uchar uint vertex_indices\nend_header\n") != std::string::npos);
    CHECK(header.find("comment filter goss:4:7\n") != std::string::npos);
    REQUIRE(bytes.size() == end + 642 * 24 + 1280 * 13);
    // The first vertex's x as little-endian float, and the first face's count byte.
    float x0;
    std::memcpy(&x0, bytes.data() + end, 4);
    CHECK(x0 == m.positions[0][0]);
    CHECK(bytes[end + 642 * 24] == 3);

    const MeshFile f = read_mesh_file(dir + "/a.ply");
    CHECK_FALSE(f.points);
    CHECK(f.generator == std::string("isokit ") + isokit::version);
    require_same(f.mesh, m);
    write_mesh(dir + "/b.ply", f.mesh, o);
    CHECK(slurp(dir + "/b.ply") == bytes);
}

TEST_CASE("PLY ASCII: shortest round-trip numbers, exact round trip", "[ply]") {
    const std::string dir = scratch("ply_ascii");
    const TriangleMesh m = icosphere(2, 0.1f, {1e-3, 7, -3});
    ExportOptions o;
    o.ascii = true;
    write_mesh(dir + "/a.ply", m, o);
    const std::string text = slurp(dir + "/a.ply");
    CHECK(text.find("format ascii 1.0\n") != std::string::npos);
    CHECK(text.find("\n3 ") != std::string::npos);
    const TriangleMesh r = read_mesh(dir + "/a.ply");
    require_same(r, m);
    write_mesh(dir + "/b.ply", r, o);
    CHECK(slurp(dir + "/b.ply") == text);
    // ASCII and binary hold the same mesh.
    write_mesh(dir + "/c.ply", m);
    require_same(read_mesh(dir + "/c.ply"), r);
}

TEST_CASE("PLY points: a vertex element and no faces", "[ply]") {
    const std::string dir = scratch("ply_points");
    const PointCloud p = sphere_points(2);
    for (bool ascii : {false, true}) {
        ExportOptions o;
        o.ascii = ascii;
        write_points(dir + "/p.ply", p, o);
        CHECK(slurp(dir + "/p.ply").find("element face") == std::string::npos);
        const MeshFile f = read_mesh_file(dir + "/p.ply");
        CHECK(f.points);
        CHECK(f.mesh.positions == p.positions);
        CHECK(f.mesh.normals == p.normals);
        CHECK(read_points(dir + "/p.ply").positions.size() == p.size());
        CHECK_THROWS_AS(read_mesh(dir + "/p.ply"), Error);
    }
}

TEST_CASE("PLY empty mesh and empty point cloud are valid files", "[ply][empty]") {
    const std::string dir = scratch("ply_empty");
    write_mesh(dir + "/m.ply", TriangleMesh{});
    write_points(dir + "/p.ply", PointCloud{});
    const std::string m = slurp(dir + "/m.ply");
    CHECK(m.find("element vertex 0\n") != std::string::npos);
    CHECK(m.find("element face 0\n") != std::string::npos);
    const MeshFile fm = read_mesh_file(dir + "/m.ply");
    CHECK_FALSE(fm.points);
    CHECK(fm.mesh.positions.empty());
    CHECK(read_mesh_file(dir + "/p.ply").points);
}

TEST_CASE("PLY from other tools: big-endian doubles, quads, extra properties and elements", "[ply]") {
    const std::string dir = scratch("ply_foreign");
    std::string s =
        "ply\r\nformat binary_big_endian 1.0\r\nobj_info made by hand\r\nelement vertex 4\r\n"
        "property double x\r\nproperty double y\r\nproperty double z\r\nproperty uchar red\r\n"
        "element face 1\r\nproperty uchar flags\r\nproperty list int short vertex_index\r\n"
        "element edge 1\r\nproperty int a\r\nproperty int b\r\nend_header\r\n";
    auto be = [&](const void* p, int n) {
        const auto* b = static_cast<const char*>(p);
        for (int k = n - 1; k >= 0; --k) s += b[k];
    };
    const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (auto& v : xyz) {
        for (double c : v) be(&c, 8);
        s += char(200);
    }
    s += char(0);
    const std::int32_t four = 4;
    be(&four, 4);
    for (std::int16_t i : {0, 1, 2, 3}) be(&i, 2);
    const std::int32_t a = 0, b = 1;
    be(&a, 4);
    be(&b, 4);
    spit(dir + "/q.ply", s);
    const TriangleMesh m = read_mesh(dir + "/q.ply");
    REQUIRE(m.positions.size() == 4);
    CHECK(m.positions[2] == Vec3f{1, 1, 0});
    CHECK(m.indices == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
    // No normals in the file: area-weighted from the counter-clockwise quad, +z.
    for (const auto& n : m.normals) CHECK(n == Vec3f{0, 0, 1});

    // The same with the index list as the face's only property (the reader's direct path), a
    // pentagon among the quads, and then a binary face of two vertices, which is refused.
    std::string t =
        "ply\nformat binary_big_endian 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list uchar uint vertex_indices\nend_header\n";
    s.swap(t);
    const float xyz5[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 0.5f, 0}};
    for (auto& v : xyz5)
        for (float c : v) be(&c, 4);
    s += char(4);
    for (std::uint32_t i : {0u, 1u, 2u, 3u}) be(&i, 4);
    s += char(5);
    for (std::uint32_t i : {4u, 0u, 1u, 2u, 3u}) be(&i, 4);
    spit(dir + "/direct.ply", s);
    const TriangleMesh d = read_mesh(dir + "/direct.ply");
    CHECK(d.positions[4] == Vec3f{-1, 0.5f, 0});
    CHECK(d.indices == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 4, 0, 1, 4, 1, 2, 4, 2, 3});
    spit(dir + "/cut.ply", s.substr(0, s.size() - 3));
    CHECK_THROWS_WITH(read_mesh(dir + "/cut.ply"), Catch::Contains("cut.ply") && Catch::Contains("ends early"));
    s.resize(s.size() - 2 - 9 * 4);  // drop both faces
    s.replace(s.find("element face 2"), 14, "element face 1");
    s += char(2);
    for (std::uint32_t i : {0u, 1u}) be(&i, 4);
    spit(dir + "/two.ply", s);
    CHECK_THROWS_WITH(read_mesh(dir + "/two.ply"),
                      Catch::Contains("two.ply") && Catch::Contains("face 0 has 2 vertices"));
}

TEST_CASE("PLY malformed files throw Error naming the file", "[ply][robust]") {
    const std::string dir = scratch("ply_bad");
    write_mesh(dir + "/good.ply", icosphere(1));
    const std::string good = slurp(dir + "/good.ply");
    const std::string header = good.substr(0, good.find("end_header\n") + 11);
    struct Case {
        const char* name;
        std::string content;
    };
    std::string bad_index = good;
    bad_index[bad_index.size() - 4] = char(0x7F);  // last face's last index -> huge
    const Case cases[] = {
        {"truncated", good.substr(0, good.size() - 7)},
        {"header only", header},
        {"not ply", "plx\nformat ascii 1.0\nend_header\n"},
        {"no end_header", "ply\nformat ascii 1.0\nelement vertex 1\n"},
        {"bad format", "ply\nformat binary_middle_endian 1.0\nend_header\n"},
        {"bad type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n1\n"},
        {"huge count",
         "ply\nformat binary_little_endian 1.0\nelement vertex 99999999999\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n"},
        {"index out of range", bad_index},
        {"ascii garbage",
         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
         "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n1 2 x 0 0 1\n"},
        {"ascii nan",
         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
         "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n1 2 nan 0 0 1\n"},
        // List lengths that must not drive a loop (fuzz_ply: 2.2e49 in an extra element).
        {"huge list length",
         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
         "element edge 1\nproperty list uchar int v\nend_header\n0 0 0\n2.2e49 1\n"},
        {"fractional list length",
         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
         "property float z\nelement edge 1\nproperty list uchar int v\nend_header\n0 0 0\n1.5 1\n"},
        {"huge index",
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty uchar flag\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 1 0\n0 3 0 1 1e124\n"},
        {"nan index",
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty uchar flag\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 1 0\n0 3 0 1 nan\n"},
        {"two-vertex face",
         "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uchar uint vertex_indices\nend_header\n0 0 0\n1 0 0\n2 0 1\n"},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        const std::string path = dir + "/bad.ply";
        spit(path, c.content);
        try {
            read_mesh_file(path);
            FAIL("no error for " << c.name);
        } catch (const Error& e) {
            CHECK(std::string(e.what()).find(path) != std::string::npos);
        }
    }
    CHECK_THROWS_WITH(read_mesh_file(dir + "/missing.ply"), Catch::Contains("missing.ply"));
}
