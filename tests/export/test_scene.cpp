// write_scene: several named meshes under one root node, materials, TEXCOORD_0 / TANGENT / normal
// maps, with and without compression, read back per mesh.
#include <catch2/catch.hpp>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "isokit/error.hpp"
#include "isokit/export/gltf_frame.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/export/scene.hpp"
#include "isokit/mesh_components.hpp"
#include "test_meshes.hpp"

using namespace isokit;
using namespace isokit::test;
using json = nlohmann::json;

namespace {

// An LPS head frame in mm: +Y up, anterior (-y) to +Z, 1 mm = 0.001 m.
std::array<double, 16> head_root() {
    const Vec3 up{0, 0, 1};
    return gltf_root(metres_per_unit("mm"), up, forward_axis(up, "LPS"));
}

}  // namespace

TEST_CASE("write_scene: two named meshes under the root, stored floats read back bit for bit", "[scene]") {
    const std::string dir = scratch("scene_two");
    const TriangleMesh a = icosphere(3, 40.0, {0, 0, 100}), b = icosphere(2, 10.0, {5, -20, 80});
    Scene scene;
    scene.root = head_root();
    scene.meshes.push_back({"skin", &a, nullptr, nullptr, surface_material(a, palette_color(0)), 500.0});
    scene.meshes.push_back({"bone", &b, nullptr, nullptr, surface_material(b, palette_color(1)), 1200.0});
    for (const char* name : {"/s.glb", "/s.gltf"}) {
        INFO(name);
        write_scene(dir + name, scene);
        const json d = gltf_json(dir + name);
        REQUIRE(d["scenes"][0]["nodes"] == json::array({0}));
        CHECK(d["nodes"][0]["children"] == json::array({1, 2}));
        CHECK(d["nodes"][0]["matrix"] == json(scene.root));
        CHECK(d["meshes"][0]["name"] == "skin");
        CHECK(d["meshes"][1]["name"] == "bone");
        CHECK(d["meshes"][1]["extras"]["iso"] == 1200.0);
        CHECK(d["materials"].size() == 2);
        CHECK(d["meshes"][1]["primitives"][0]["material"] == 1);
        const json& m1 = d["materials"][1]["pbrMetallicRoughness"];
        CHECK(m1["baseColorFactor"][0].get<float>() == palette_color(1)[0]);
        CHECK(m1["metallicFactor"] == 0.0);
        CHECK(m1["roughnessFactor"].get<double>() == Approx(0.45));
        CHECK_FALSE(d["materials"][0].contains("doubleSided"));  // closed spheres
        const MeshFile f = read_mesh_file(dir + name);
        REQUIRE(f.parts.size() == 2);
        CHECK(f.parts[0].name == "skin");
        CHECK(f.parts[0].mesh.positions == a.positions);
        CHECK(f.parts[0].mesh.normals == a.normals);
        CHECK(f.parts[0].mesh.indices == a.indices);
        CHECK(f.parts[1].mesh.positions == b.positions);
        CHECK(f.parts[1].root == scene.root);
        // The merged mesh is in glTF's frame: metres, superior (+z) up as +Y, anterior (-y) as +Z.
        REQUIRE(f.mesh.positions.size() == a.positions.size() + b.positions.size());
        const Vec3f p = f.mesh.positions[a.positions.size()], q = b.positions[0];
        CHECK(p[0] == Approx(0.001 * q[0]));
        CHECK(p[1] == Approx(0.001 * q[2]));
        CHECK(p[2] == Approx(-0.001 * q[1]));
    }
}

TEST_CASE("write_scene: an open surface is double-sided, a closed one is not", "[scene]") {
    const TriangleMesh g = grid(4), s = icosphere(1);
    CHECK(boundary_edge_count(g) == 12);
    CHECK(boundary_edge_count(s) == 0);
    CHECK(surface_material(g, palette_color(0)).double_sided);
    CHECK_FALSE(surface_material(s, palette_color(0)).double_sided);
}

TEST_CASE("write_scene: TEXCOORD_0, TANGENT and a normal map, plain, Draco and meshopt", "[scene]") {
    const std::string dir = scratch("scene_textured");
    const TriangleMesh m = icosphere(3, 2.0, {1, 2, 3});
    std::vector<Vec2f> uv;
    std::vector<Vec4f> tangents;
    sphere_uv_tangents(m, {1, 2, 3}, uv, tangents);
    SceneMaterial mat = surface_material(m, palette_color(2));
    mat.normal_texture_png = flat_normal_map_png();
    Scene scene;
    scene.meshes.push_back({"textured", &m, &uv, &tangents, mat, std::nullopt});
    ExportOptions plain, draco, meshopt;
    draco.draco.enabled = true;
    meshopt.meshopt.enabled = true;
    const std::pair<const char*, ExportOptions> kinds[] = {{"plain", plain}, {"draco", draco}, {"meshopt", meshopt}};
    for (const auto& [kind, o] : kinds) {
        for (const char* ext : {".glb", ".gltf"}) {
            const std::string path = dir + "/" + kind + ext;
            INFO(path);
            write_scene(path, scene, o);
            const json d = gltf_json(path);
            const json& mt = d["materials"][0];
            CHECK(mt["normalTexture"]["index"] == 0);
            CHECK(mt["normalTexture"]["texCoord"] == 0);
            CHECK(mt["normalTexture"]["scale"] == 1);
            CHECK(d["samplers"][0] ==
                  json({{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}}));
            if (std::string(ext) == ".glb") {
                CHECK(d["images"][0]["mimeType"] == "image/png");
                CHECK(d["images"][0].contains("bufferView"));
            } else {
                CHECK(d["images"][0]["uri"] == std::string(kind) + "_normal0.png");
                CHECK(slurp(dir + "/" + kind + "_normal0.png") ==
                      std::string(mat.normal_texture_png.begin(), mat.normal_texture_png.end()));
            }
            const MeshFile f = read_mesh_file(path);
            REQUIRE(f.parts.size() == 1);
            const MeshFilePart& p = f.parts[0];
            REQUIRE(p.texcoords.size() == p.mesh.positions.size());
            REQUIRE(p.tangents.size() == p.mesh.positions.size());
            // Decoded vertex k stands for input vertex match[k] (Draco renumbers; the others keep the order).
            std::vector<std::size_t> match(p.mesh.positions.size());
            for (std::size_t k = 0; k < match.size(); ++k) {
                if (std::string(kind) != "draco") {
                    match[k] = k;
                    continue;
                }
                double best = 1e30;
                for (std::size_t i = 0; i < m.positions.size(); ++i) {
                    const double e = length(to_double(m.positions[i]) - to_double(p.mesh.positions[k]));
                    if (e < best) best = e, match[k] = i;
                }
            }
            // Plain: exact. Draco: 14 bits over the [0, 1] range. meshopt: normalized u16.
            const double uv_tol = std::string(kind) == "plain"   ? 0
                                  : std::string(kind) == "draco" ? 0.5 / 16383 * 1.01
                                                                 : 0.5 / 65535 * 1.01;
            double worst_uv = 0, worst_t = 0;
            for (std::size_t k = 0; k < match.size(); ++k) {
                const std::size_t i = match[k];
                worst_uv = std::max({worst_uv, double(std::abs(p.texcoords[k][0] - uv[i][0])),
                                     double(std::abs(p.texcoords[k][1] - uv[i][1]))});
                worst_t = std::max(worst_t, angle_deg({p.tangents[k][0], p.tangents[k][1], p.tangents[k][2]},
                                                      {tangents[i][0], tangents[i][1], tangents[i][2]}));
                REQUIRE(p.tangents[k][3] == tangents[i][3]);  // w exactly +-1
            }
            CHECK(worst_uv <= uv_tol);
            CHECK(worst_t < 0.5);
        }
    }
}

TEST_CASE("write_scene: bad scenes are refused and nothing is written", "[scene]") {
    const std::string dir = scratch("scene_bad");
    const TriangleMesh m = icosphere(1);
    std::vector<Vec2f> uv;
    std::vector<Vec4f> tangents;
    sphere_uv_tangents(m, {0, 0, 0}, uv, tangents);
    Scene scene;
    scene.meshes.push_back({"a", &m, &uv, &tangents, surface_material(m, palette_color(0)), std::nullopt});
    SECTION("tangent w") {
        tangents[3][3] = 0.5f;
        CHECK_THROWS_WITH(write_scene(dir + "/x.glb", scene), Catch::Contains("w is"));
    }
    SECTION("normal map that is not a PNG") {
        scene.meshes[0].material.normal_texture_png = {1, 2, 3, 4, 5, 6, 7, 8, 9};
        CHECK_THROWS_WITH(write_scene(dir + "/x.glb", scene), Catch::Contains("not a PNG"));
    }
    SECTION("normal map without texture coordinates") {
        scene.meshes[0].material.normal_texture_png = flat_normal_map_png();
        scene.meshes[0].texcoords = nullptr;
        CHECK_THROWS_WITH(write_scene(dir + "/x.gltf", scene), Catch::Contains("needs texture coordinates"));
    }
    SECTION("mirroring root") {
        scene.root = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        CHECK_THROWS_WITH(write_scene(dir + "/x.glb", scene), Catch::Contains("positive determinant"));
    }
    SECTION("PLY") { CHECK_THROWS_WITH(write_scene(dir + "/x.ply", scene), Catch::Contains(".gltf or .glb")); }
    CHECK(files_in(dir) == 0);
}

TEST_CASE("gltf_root: metres, up to +Y, anterior to +Z, positive determinant", "[scene]") {
    auto apply = [](const std::array<double, 16>& m, const Vec3& v) {
        return Vec3{m[0] * v[0] + m[4] * v[1] + m[8] * v[2], m[1] * v[0] + m[5] * v[1] + m[9] * v[2],
                    m[2] * v[0] + m[6] * v[1] + m[10] * v[2]};
    };
    for (const char* space : {"LPS", "RAS", ""}) {
        for (const char* up_name : {"+x", "-x", "+y", "-y", "+z", "-z"}) {
            INFO(space << " up " << up_name);
            const Vec3 up = parse_world_axis(up_name), fwd = forward_axis(up, space);
            const auto m = gltf_root(0.001, up, fwd);
            const Vec3 u = apply(m, up), f = apply(m, fwd);
            CHECK(u[1] == Approx(0.001));
            CHECK(f[2] == Approx(0.001));
            const Vec3 c = cross(apply(m, {1, 0, 0}), apply(m, {0, 1, 0}));
            CHECK(dot(c, apply(m, {0, 0, 1})) > 0);  // a rotation: no mirror
        }
    }
    // The face of an LPS or RAS head (anterior) looks at a default camera (+Z).
    CHECK(apply(gltf_root(1, {0, 0, 1}, forward_axis({0, 0, 1}, "LPS")), {0, -1, 0})[2] == Approx(1));
    CHECK(apply(gltf_root(1, {0, 0, 1}, forward_axis({0, 0, 1}, "RAS")), {0, 1, 0})[2] == Approx(1));
    CHECK(metres_per_unit("in") == 0.0254);
    CHECK_THROWS_WITH(metres_per_unit("furlong"), Catch::Contains("furlong"));
    CHECK_THROWS_WITH(parse_world_axis("+w"), Catch::Contains("+w"));
}
