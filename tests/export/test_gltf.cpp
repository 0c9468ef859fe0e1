#include <catch2/catch.hpp>

#include <cstring>
#include <nlohmann/json.hpp>
#include "tinygltf.hpp"

#include "isokit/error.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/version.hpp"
#include "test_meshes.hpp"

using namespace isokit;
using namespace isokit::test;
using json = nlohmann::json;

namespace {

double max_angle(const TriangleMesh& a, const TriangleMesh& b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.normals.size(); ++i) worst = std::max(worst, angle_deg(a.normals[i], b.normals[i]));
    return worst;
}

// Draco renumbers vertices: match each decoded vertex to the written one nearest to it.
std::vector<std::size_t> nearest(const TriangleMesh& written, const TriangleMesh& decoded, double& worst_distance) {
    std::vector<std::size_t> match(decoded.positions.size());
    worst_distance = 0;
    for (std::size_t i = 0; i < decoded.positions.size(); ++i) {
        double best = 1e30;
        for (std::size_t j = 0; j < written.positions.size(); ++j) {
            const double d = length(to_double(decoded.positions[i]) - to_double(written.positions[j]));
            if (d < best) best = d, match[i] = j;
        }
        worst_distance = std::max(worst_distance, best);
    }
    return match;
}

}  // namespace

TEST_CASE("glTF plain: GLB and .gltf + .bin round trip exactly", "[gltf]") {
    const std::string dir = scratch("gltf_plain");
    const TriangleMesh m = icosphere(3, 2.0, {1, 2, 3});
    ExportOptions o;
    o.metadata = {"sample:sphere", 0.5, "goss", 4.0, 7, "", "", {}};
    for (const char* name : {"/m.glb", "/m.gltf"}) {
        INFO(name);
        const std::string path = dir + name;
        write_mesh(path, m, o);
        const MeshFile f = read_mesh_file(path);
        CHECK_FALSE(f.points);
        CHECK(f.generator == std::string("isokit ") + isokit::version);
        REQUIRE(f.mesh.positions.size() == m.positions.size());
        CHECK(std::memcmp(f.mesh.positions.data(), m.positions.data(), m.positions.size() * 12) == 0);
        CHECK(std::memcmp(f.mesh.normals.data(), m.normals.data(), m.normals.size() * 12) == 0);
        CHECK(f.mesh.indices == m.indices);
        const json d = gltf_json(path);
        CHECK(d["asset"]["version"] == "2.0");
        CHECK(d["asset"]["extras"]["filter"] == "goss");
        CHECK(d["asset"]["extras"]["taps"] == 7);
        CHECK(d["asset"]["extras"]["iso"] == 0.5);
        CHECK(d["meshes"][0]["primitives"][0]["mode"] == 4);
        CHECK(d["accessors"][2]["componentType"] == 5123);  // u16 indices for 642 vertices
        const Bounds b = bounds_of(m.positions);
        CHECK(d["accessors"][0]["min"][0].get<double>() == float(b.lo[0]));
        CHECK(d["accessors"][0]["max"][2].get<double>() == float(b.hi[2]));
        CHECK_FALSE(d["nodes"][0].contains("matrix"));  // positions are physical: identity placement
        CHECK_FALSE(d.contains("extensionsUsed"));
    }
    CHECK(std::filesystem::exists(dir + "/m.bin"));
    CHECK(gltf_json(dir + "/m.gltf")["buffers"][0]["uri"] == "m.bin");
    // tinygltf (the project's one compiled copy) reads both as well.
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    CHECK(loader.LoadASCIIFromFile(&model, &err, &warn, dir + "/m.gltf"));
    CHECK(model.accessors[0].count == m.positions.size());
    CHECK(loader.LoadBinaryFromFile(&model, &err, &warn, dir + "/m.glb"));
}

TEST_CASE("glTF indices switch to u32 only when u16 cannot hold them", "[gltf]") {
    const std::string dir = scratch("gltf_u32");
    const TriangleMesh small = grid(255);  // 65025 vertices: largest index 65024 < 65535
    const TriangleMesh big = grid(257);    // 66049 vertices
    write_mesh(dir + "/s.glb", small);
    write_mesh(dir + "/b.glb", big);
    CHECK(gltf_json(dir + "/s.glb")["accessors"][2]["componentType"] == 5123);
    CHECK(gltf_json(dir + "/b.glb")["accessors"][2]["componentType"] == 5125);
    CHECK(read_mesh(dir + "/b.glb").indices == big.indices);
}

TEST_CASE("glTF points: mode POINTS without indices, GLB and .gltf", "[gltf]") {
    const std::string dir = scratch("gltf_points");
    const PointCloud p = sphere_points(2);
    for (const char* name : {"/p.glb", "/p.gltf"}) {
        write_points(dir + name, p);
        const MeshFile f = read_mesh_file(dir + name);
        CHECK(f.points);
        CHECK(f.mesh.positions == p.positions);
        CHECK(f.mesh.normals == p.normals);
        const json d = gltf_json(dir + name);
        CHECK(d["meshes"][0]["primitives"][0]["mode"] == 0);
        CHECK_FALSE(d["meshes"][0]["primitives"][0].contains("indices"));
    }
}

TEST_CASE("glTF placement becomes the node matrix and readers apply it", "[gltf]") {
    const std::string dir = scratch("gltf_placement");
    const TriangleMesh m = icosphere(1);
    ExportOptions o;
    // Mirror x, scale by 2, translate: normals must follow the inverse transpose without flipping.
    o.placement = {-2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 10, 20, 30, 1};
    write_mesh(dir + "/m.glb", m, o);
    CHECK(gltf_json(dir + "/m.glb")["nodes"][0]["matrix"][12] == 10);
    const TriangleMesh r = read_mesh(dir + "/m.glb");
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        CHECK(r.positions[i][0] == Approx(10 - 2 * m.positions[i][0]));
        CHECK(r.positions[i][1] == Approx(20 + 2 * m.positions[i][1]));
        CHECK(angle_deg(r.normals[i], {-m.normals[i][0], m.normals[i][1], m.normals[i][2]}) < 1e-3);
    }
}

TEST_CASE("Draco: KHR_draco_mesh_compression, decoded by draco and by tinygltf", "[gltf][draco]") {
    const std::string dir = scratch("gltf_draco");
    const TriangleMesh m = icosphere(4, 3.0, {0.5, 0.5, 0.5});
    ExportOptions o;
    o.draco.enabled = true;
    for (const char* name : {"/d.glb", "/d.gltf"}) {
        INFO(name);
        write_mesh(dir + name, m, o);
        const json d = gltf_json(dir + name);
        CHECK(d["extensionsUsed"] == json::array({"KHR_draco_mesh_compression"}));
        CHECK(d["extensionsRequired"] == json::array({"KHR_draco_mesh_compression"}));
        CHECK(d["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"].contains(
            "NORMAL"));
        const TriangleMesh r = read_mesh(dir + name);
        CHECK(r.positions.size() == d["accessors"][0]["count"].get<std::size_t>());
        CHECK(r.indices.size() == m.indices.size());
        double worst = 0;
        const auto match = nearest(m, r, worst);
        // 14 position bits over an extent of 6: half a step is 6 / 16383 / 2 per axis.
        CHECK(worst <= std::sqrt(3.0) * 6.0 / 16383 / 2 * 1.01);
        double worst_angle = 0;
        for (std::size_t i = 0; i < match.size(); ++i)
            worst_angle = std::max(worst_angle, angle_deg(r.normals[i], m.normals[match[i]]));
        // 12 normal bits: documented bound 0.1 degrees (BENCHMARKS.md measures the maximum).
        CHECK(worst_angle < 0.1);
    }
    // tinygltf's own Draco path (TINYGLTF_ENABLE_DRACO) agrees on the counts.
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, dir + "/d.glb"));
    const auto& pos = model.accessors[model.meshes[0].primitives[0].attributes.at("POSITION")];
    CHECK(pos.count == read_mesh(dir + "/d.glb").positions.size());
    CHECK(model.bufferViews[pos.bufferView].byteLength == pos.count * 12);
}

TEST_CASE("meshopt: EXT_meshopt_compression + KHR_mesh_quantization for meshes and points", "[gltf][meshopt]") {
    const std::string dir = scratch("gltf_meshopt");
    const TriangleMesh m = icosphere(4, 3.0, {10, -5, 2});
    ExportOptions o;
    o.meshopt.enabled = true;
    const double step = 6.0 / 16383;  // 14 bits over the extent
    for (const char* name : {"/m.glb", "/m.gltf"}) {
        INFO(name);
        write_mesh(dir + name, m, o);
        const json d = gltf_json(dir + name);
        CHECK(d["extensionsRequired"] == json::array({"EXT_meshopt_compression", "KHR_mesh_quantization"}));
        CHECK(d["accessors"][0]["componentType"] == 5123);
        CHECK(d["accessors"][1]["componentType"] == 5122);  // 12 normal bits: int16
        CHECK(d["accessors"][1]["normalized"] == true);
        CHECK(d["buffers"][1]["extensions"]["EXT_meshopt_compression"]["fallback"] == true);
        CHECK(d["nodes"][1]["scale"][0].get<double>() == Approx(step));  // nodes[0] is the root
        const TriangleMesh r = read_mesh(dir + name);
        REQUIRE(r.positions.size() == m.positions.size());
        // meshopt keeps the vertex and triangle order; its index codec may rotate a triangle's
        // corners (keeping the winding).
        REQUIRE(r.indices.size() == m.indices.size());
        for (std::size_t t = 0; t < m.indices.size(); t += 3) {
            const std::uint32_t* a = &m.indices[t];
            const std::uint32_t* b = &r.indices[t];
            const bool same = (a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) ||
                              (a[0] == b[1] && a[1] == b[2] && a[2] == b[0]) ||
                              (a[0] == b[2] && a[1] == b[0] && a[2] == b[1]);
            if (!same) FAIL("triangle " << t / 3 << " differs");
        }
        for (std::size_t i = 0; i < m.positions.size(); ++i)
            CHECK(length(to_double(r.positions[i]) - to_double(m.positions[i])) <= std::sqrt(3.0) * step / 2 * 1.01);
        CHECK(max_angle(r, m) < 0.1);  // 12 bits: 0.058 deg at most on the torus (BENCHMARKS.md)
    }
    ExportOptions p8 = o;
    p8.meshopt.normal_bits = 8;
    const PointCloud pc = sphere_points(3);
    write_points(dir + "/p.glb", pc, p8);
    const json d = gltf_json(dir + "/p.glb");
    CHECK(d["meshes"][0]["primitives"][0]["mode"] == 0);
    CHECK(d["accessors"][1]["componentType"] == 5120);  // int8
    const MeshFile f = read_mesh_file(dir + "/p.glb");
    CHECK(f.points);
    REQUIRE(f.mesh.normals.size() == pc.normals.size());
    double worst = 0;
    for (std::size_t i = 0; i < pc.normals.size(); ++i)
        worst = std::max(worst, angle_deg(f.mesh.normals[i], pc.normals[i]));
    CHECK(worst < 1.0);
}

TEST_CASE("glTF empty mesh and points: a scene without nodes, read back as empty", "[gltf][empty]") {
    const std::string dir = scratch("gltf_empty");
    ExportOptions draco;
    draco.draco.enabled = true;
    ExportOptions meshopt;
    meshopt.meshopt.enabled = true;
    for (const char* name : {"/e.glb", "/e.gltf"}) {
        for (const ExportOptions& o : {ExportOptions{}, draco, meshopt}) {
            write_mesh(dir + name, TriangleMesh{}, o);
            const json d = gltf_json(dir + name);
            CHECK_FALSE(d.contains("accessors"));
            CHECK_FALSE(d.contains("nodes"));  // the validator flags empty nodes
            CHECK_FALSE(d.contains("extensionsUsed"));
            CHECK(d["asset"]["extras"]["vertices"] == 0);
            const MeshFile f = read_mesh_file(dir + name);
            CHECK(f.mesh.positions.empty());
            CHECK_FALSE(f.points);
        }
        write_points(dir + name, PointCloud{}, meshopt);
        CHECK(read_mesh_file(dir + name).points);
    }
    CHECK_FALSE(std::filesystem::exists(dir + "/e.bin"));
}

TEST_CASE("glTF malformed files throw Error naming the file", "[gltf][robust]") {
    const std::string dir = scratch("gltf_bad");
    const TriangleMesh m = icosphere(2);
    write_mesh(dir + "/good.glb", m);
    ExportOptions dr;
    dr.draco.enabled = true;
    write_mesh(dir + "/draco.glb", m, dr);
    ExportOptions mo;
    mo.meshopt.enabled = true;
    write_mesh(dir + "/meshopt.glb", m, mo);
    write_mesh(dir + "/plain.gltf", m);
    const std::string good = slurp(dir + "/good.glb");
    std::vector<std::pair<std::string, std::string>> cases = {
        {"truncated glb", good.substr(0, good.size() - 100)},
        {"short glb", good.substr(0, 15)},
        {"bad json", "{\"asset\": {\"version\": \"2.0\"}, "},
        {"no asset", "{}"},
        {"version 1", "{\"asset\": {\"version\": \"1.0\"}}"},
        {"missing buffer file", R"({"asset":{"version":"2.0"},"buffers":[{"uri":"nothere.bin","byteLength":12}]})"},
        {"accessor past view",
         R"({"asset":{"version":"2.0"},"buffers":[{"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAA","byteLength":12}],
            "bufferViews":[{"buffer":0,"byteLength":12}],"accessors":[{"bufferView":0,"componentType":5126,"count":2,"type":"VEC3"}],
            "meshes":[{"primitives":[{"attributes":{"POSITION":0},"mode":0}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]})"},
        {"dangling index",
         R"({"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":7}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]})"},
        {"node cycle", R"({"asset":{"version":"2.0"},"nodes":[{"children":[0]}],"scenes":[{"nodes":[0]}]})"},
        {"wrong type", R"({"asset":{"version":"2.0"},"nodes":[{"mesh":"zero"}],"scenes":[{"nodes":[0]}]})"},
        {"unknown required extension", R"({"asset":{"version":"2.0"},"extensionsRequired":["KHR_fancy"]})"},
    };
    // Corrupt compressed payloads: flip bytes in the middle of the BIN chunk.
    for (const char* name : {"/draco.glb", "/meshopt.glb"}) {
        std::string b = slurp(dir + name);
        for (std::size_t k = b.size() / 2; k < b.size() / 2 + 64 && k < b.size(); ++k) b[k] = char(0xA5 ^ b[k]);
        cases.push_back({std::string("corrupt ") + name, b});
        cases.push_back({std::string("cut ") + name, b.substr(0, b.size() * 3 / 4)});
    }
    int i = 0;
    for (const auto& [what, content] : cases) {
        INFO(what);
        const bool bin = content.substr(0, 4) == "glTF";
        const std::string path = dir + "/bad" + std::to_string(i++) + (bin ? ".glb" : ".gltf");
        spit(path, content);
        try {
            const MeshFile f = read_mesh_file(path);
            // A corrupted compressed payload may still decode into *something*; it must be sane.
            CHECK(what.rfind("corrupt", 0) == 0);
            for (auto idx : f.mesh.indices) CHECK(idx < f.mesh.positions.size());
        } catch (const Error& e) {
            CHECK(std::string(e.what()).find(path) != std::string::npos);
        }
    }
    std::filesystem::remove(dir + "/plain.bin");
    CHECK_THROWS_WITH(read_mesh(dir + "/plain.gltf"), Catch::Contains("plain.bin"));

    // Indices must be unsigned and not normalized (found by fuzz_gltf: signed shorts turned
    // negative on the way to u32).
    auto indexed = [](const std::string& accessor_extra) {
        return R"({"asset":{"version":"2.0"},"buffers":[{"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAAAA","byteLength":18}],
            "bufferViews":[{"buffer":0,"byteLength":12},{"buffer":0,"byteOffset":12,"byteLength":6}],
            "accessors":[{"bufferView":0,"componentType":5126,"count":1,"type":"VEC3"},{"bufferView":1,"count":3,"type":"SCALAR",)" +
               accessor_extra + R"(}],
            "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]})";
    };
    spit(dir + "/unsigned.gltf", indexed(R"("componentType":5123)"));
    CHECK(read_mesh(dir + "/unsigned.gltf").indices == std::vector<std::uint32_t>{0, 0, 0});
    spit(dir + "/signed.gltf", indexed(R"("componentType":5122)"));
    CHECK_THROWS_WITH(read_mesh(dir + "/signed.gltf"),
                      Catch::Contains("signed.gltf") && Catch::Contains("componentType 5122"));
    // Integer fields written as huge floats (fuzz_gltf: componentType 5.1e68) are refused, not
    // converted.
    spit(dir + "/floaty.gltf", indexed(R"("componentType":5.12622e68)"));
    CHECK_THROWS_WITH(read_mesh(dir + "/floaty.gltf"),
                      Catch::Contains("floaty.gltf") && Catch::Contains("componentType"));
    std::string mode = indexed(R"("componentType":5123)");
    mode.replace(mode.find(R"("indices":1)"), 11, R"("indices":1,"mode":1e300)");
    spit(dir + "/mode.gltf", mode);
    CHECK_THROWS_WITH(read_mesh(dir + "/mode.gltf"), Catch::Contains("mode.gltf") && Catch::Contains("'mode'"));
    std::string child = indexed(R"("componentType":5123)");
    const std::string nodes = R"("nodes":[{"mesh":0}])";
    child.replace(child.find(nodes), nodes.size(), R"("nodes":[{"mesh":0,"children":[1e40]}])");
    spit(dir + "/child.gltf", child);
    CHECK_THROWS_WITH(read_mesh(dir + "/child.gltf"), Catch::Contains("child.gltf") && Catch::Contains("children"));
    spit(dir + "/normalized.gltf", indexed(R"("componentType":5123,"normalized":true)"));
    CHECK_THROWS_WITH(read_mesh(dir + "/normalized.gltf"),
                      Catch::Contains("normalized.gltf") && Catch::Contains("normalized"));
}
