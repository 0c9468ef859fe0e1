// Writes one file of every kind isokit exports, for the ecosystem checks in tests/js (glTF-Validator,
// draco3d, three.js in Chromium), plus what each should contain: OUT/manifest.json lists the files,
// and OUT/<name>.expected.bin holds the written positions then normals as little-endian float32.
// Usage: export_fixtures OUT_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../test_meshes.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"
#include "isokit/export/gltf_frame.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/export/scene.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"

using namespace isokit;
using json = nlohmann::json;

namespace {

struct Writer {
    std::string dir;
    json manifest = json::array();

    void expected(const std::string& name, const std::vector<Vec3f>& p, const std::vector<Vec3f>& n) {
        std::string bytes(reinterpret_cast<const char*>(p.data()), p.size() * sizeof(Vec3f));
        bytes.append(reinterpret_cast<const char*>(n.data()), n.size() * sizeof(Vec3f));
        write_file_atomically(dir + "/" + name + ".expected.bin", bytes);
    }

    void add(const std::string& base, const TriangleMesh* mesh, const PointCloud* points, const ExportOptions& o,
             const std::string& compression, const Scene* scene = nullptr) {
        for (const char* ext : {".glb", ".gltf"}) {
            const std::string file = base + ext;
            const std::string path = dir + "/" + file;
            if (scene) write_scene(path, *scene, o);
            else if (mesh) write_mesh(path, *mesh, o);
            else write_points(path, *points, o);
            // What a loader must find: for Draco the decoded vertex count (Edgebreaker may renumber).
            const MeshFile back = read_mesh_file(path);
            const auto& pos = mesh ? mesh->positions : points->positions;
            json e = {{"file", file},
                      {"expected", base + ".expected.bin"},
                      {"kind", mesh ? "mesh" : "points"},
                      {"compression", compression},
                      {"written_vertices", pos.size()},
                      {"vertices", back.mesh.positions.size()},
                      {"triangles", back.mesh.indices.size() / 3},
                      {"same_order", compression != "draco"}};
            // Scenes: the written data is in world units under a root node (Scene::root).
            if (scene) e["root"] = scene->root;
            const Bounds b = bounds_of(pos);
            const double extent = b.empty() ? 0 : std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
            // Tolerances from the documented quantisation (BENCHMARKS.md "Export"): positions half a
            // step along each axis, normals the measured maximum at 12 bits (0.058 deg) with margin.
            if (compression == "draco") {
                e["position_tolerance"] =
                    std::sqrt(3.0) * extent / ((1 << o.draco.position_bits) - 1) * 0.5 * 1.05 + 1e-6;
                e["normal_tolerance_deg"] = 0.1;
            } else if (compression == "meshopt") {
                e["position_tolerance"] =
                    std::sqrt(3.0) * extent / ((1 << o.meshopt.position_bits) - 1) * 0.5 * 1.05 + 1e-6;
                // Measured maxima on the torus: 8 bits 1.26 deg, 10 bits 0.24, 12 bits 0.058.
                const int nb = o.meshopt.normal_bits;
                e["normal_tolerance_deg"] = nb <= 8 ? 1.5 : nb <= 10 ? 0.3 : nb <= 12 ? 0.1 : 0.03;
            } else {
                e["position_tolerance"] = 1e-6 * std::max(1.0, extent);
                e["normal_tolerance_deg"] = 0.01;
            }
            if (scene)  // compared in the root's frame: the unit change scales the tolerance
                e["position_tolerance"] =
                    e["position_tolerance"].get<double>() * std::hypot(scene->root[0], scene->root[1], scene->root[2]);
            manifest.push_back(e);
        }
        expected(base, mesh ? mesh->positions : points->positions, mesh ? mesh->normals : points->normals);
    }
};

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: export_fixtures OUT_DIR\n");
        return 2;
    }
    try {
        Writer w{argv[1]};
        std::filesystem::create_directories(w.dir);
        ExportOptions plain, draco, meshopt;
        plain.metadata = {"hand-built icosphere", 0.0, "analytic", std::nullopt, std::nullopt, "", "", {}};
        draco = meshopt = plain;
        draco.draco.enabled = true;
        meshopt.meshopt.enabled = true;
        ExportOptions meshopt8 = meshopt;
        meshopt8.meshopt.normal_bits = 8;

        const TriangleMesh sphere = test::icosphere(4, 2.0, {1, -1, 0.5});
        const PointCloud points = test::sphere_points(3);
        const TriangleMesh big = test::grid(257);  // 66049 vertices: u32 indices
        w.add("sphere", &sphere, nullptr, plain, "none");
        w.add("sphere_draco", &sphere, nullptr, draco, "draco");
        w.add("sphere_meshopt", &sphere, nullptr, meshopt, "meshopt");
        w.add("grid_u32", &big, nullptr, plain, "none");
        w.add("grid_u32_draco", &big, nullptr, draco, "draco");
        w.add("grid_u32_meshopt", &big, nullptr, meshopt, "meshopt");
        w.add("points", nullptr, &points, plain, "none");
        w.add("points_meshopt", nullptr, &points, meshopt, "meshopt");
        w.add("points_meshopt8", nullptr, &points, meshopt8, "meshopt");
        const TriangleMesh empty_mesh;
        const PointCloud empty_points;
        w.add("empty_mesh", &empty_mesh, nullptr, plain, "none");
        w.add("empty_mesh_draco", &empty_mesh, nullptr, draco, "none");
        w.add("empty_points", nullptr, &empty_points, meshopt, "none");

        // Marching cubes on the paper's torus, as the CLI would export it.
        const Sample torus = make_sample(parse_sample_spec("sample:torus:64x64x32"));
        const GradientField field(torus.volume, make_filter(parse_filter("goss:4:7")));
        const TriangleMesh tm = marching_cubes(torus.volume, torus.iso, field);
        ExportOptions tp = plain;
        tp.metadata = {"sample:torus:64x64x32", torus.iso, "goss:4:7", 4.0, 7, "", "", {}};
        ExportOptions td = tp, to = tp;
        td.draco.enabled = true;
        to.meshopt.enabled = true;
        w.add("torus", &tm, nullptr, tp, "none");
        w.add("torus_draco", &tm, nullptr, td, "draco");
        w.add("torus_meshopt", &tm, nullptr, to, "meshopt");

        // A head-like scan in an LPS frame, millimetres: an ellipsoid 150 x 190 x 230 mm (x left,
        // y posterior, z superior) with a nose toward anterior (-y), as two surfaces (skin at 0,
        // an inner shell at 0.5). Two meshes under the metres / +Y-up root node.
        Volume head = make_volume({64, 80, 96}, VoxelType::f32, "head");
        head.spacing = {2.5, 2.5, 2.5};
        head.origin = {-80, -100, -120};
        head.space = "LPS";
        head.unit = "mm";
        head.source = "head-like ellipsoid";
        auto& hv = std::get<std::vector<float>>(head.voxels);
        for (std::size_t k = 0; k < head.dims[2]; ++k)
            for (std::size_t j = 0; j < head.dims[1]; ++j)
                for (std::size_t i = 0; i < head.dims[0]; ++i) {
                    const Vec3 p = head.position(double(i), double(j), double(k));
                    const double e = 1 - std::pow(p[0] / 75, 2) - std::pow(p[1] / 95, 2) - std::pow(p[2] / 115, 2);
                    const double nose =
                        0.6 *
                        std::exp(-(std::pow(p[0] / 8, 2) + std::pow((p[1] + 95) / 8, 2) + std::pow(p[2] / 14, 2)));
                    hv[head.index(i, j, k)] = float(e + nose);
                }
        const GradientField head_field(head, make_filter(parse_filter("goss:4:7")));
        const TriangleMesh skin = marching_cubes(head, 0.0, head_field), shell = marching_cubes(head, 0.5, head_field);
        Scene head_scene;
        head_scene.root = gltf_root(metres_per_unit(head.unit), {0, 0, 1}, forward_axis({0, 0, 1}, head.space));
        head_scene.meshes.push_back({"skin", &skin, nullptr, nullptr, surface_material(skin, palette_color(0)), 0.0});
        head_scene.meshes.push_back(
            {"shell", &shell, nullptr, nullptr, surface_material(shell, palette_color(1)), 0.5});
        TriangleMesh both = skin;  // what a loader must see, in node order
        both.positions.insert(both.positions.end(), shell.positions.begin(), shell.positions.end());
        both.normals.insert(both.normals.end(), shell.normals.begin(), shell.normals.end());
        for (auto i : shell.indices) both.indices.push_back(i + std::uint32_t(skin.positions.size()));
        ExportOptions hp = plain;
        hp.metadata = {head.source, std::nullopt, "goss:4:7", 4.0, 7, head.unit, head.space, {}};
        ExportOptions hd = hp, hm = hp;
        hd.draco.enabled = true;
        hm.meshopt.enabled = true;
        w.add("head", &both, nullptr, hp, "none", &head_scene);
        w.add("head_draco", &both, nullptr, hd, "draco", &head_scene);
        w.add("head_meshopt", &both, nullptr, hm, "meshopt", &head_scene);

        // Texture coordinates, tangents and a normal map on every encoding.
        const TriangleMesh ts = test::icosphere(3, 2.0, {1, 2, 3});
        std::vector<Vec2f> uv;
        std::vector<Vec4f> tangents;
        test::sphere_uv_tangents(ts, {1, 2, 3}, uv, tangents);
        Scene textured;
        textured.meshes.push_back(
            {"textured", &ts, &uv, &tangents, surface_material(ts, palette_color(2)), std::nullopt});
        textured.meshes[0].material.normal_texture_png = test::flat_normal_map_png();
        w.add("textured", &ts, nullptr, plain, "none", &textured);
        w.add("textured_draco", &ts, nullptr, draco, "draco", &textured);
        w.add("textured_meshopt", &ts, nullptr, meshopt, "meshopt", &textured);

        write_file_atomically(w.dir + "/manifest.json", w.manifest.dump(1) + "\n");
        std::printf("export_fixtures: %zu files in %s\n", w.manifest.size(), w.dir.c_str());
    } catch (const Error& e) {
        std::fprintf(stderr, "export_fixtures: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
