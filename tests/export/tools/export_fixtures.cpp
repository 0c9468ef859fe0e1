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
#include "isokit/export/mesh_io.hpp"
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
             const std::string& compression) {
        for (const char* ext : {".glb", ".gltf"}) {
            const std::string file = base + ext;
            const std::string path = dir + "/" + file;
            if (mesh) write_mesh(path, *mesh, o);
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
            const Bounds b = bounds_of(pos);
            const double extent = b.empty() ? 0 : std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
            // Tolerances from the documented quantisation (BENCHMARKS.md "Export"): positions half a
            // step along each axis, normals the measured maximum at 12 bits (0.058 deg) with margin.
            if (compression == "draco") {
                e["position_tolerance"] = std::sqrt(3.0) * extent / ((1 << o.draco.position_bits) - 1) * 0.5 * 1.05 + 1e-6;
                e["normal_tolerance_deg"] = 0.1;
            } else if (compression == "meshopt") {
                e["position_tolerance"] = std::sqrt(3.0) * extent / ((1 << o.meshopt.position_bits) - 1) * 0.5 * 1.05 + 1e-6;
                // Measured maxima on the torus: 8 bits 1.26 deg, 10 bits 0.24, 12 bits 0.058.
                const int nb = o.meshopt.normal_bits;
                e["normal_tolerance_deg"] = nb <= 8 ? 1.5 : nb <= 10 ? 0.3 : nb <= 12 ? 0.1 : 0.03;
            } else {
                e["position_tolerance"] = 1e-6 * std::max(1.0, extent);
                e["normal_tolerance_deg"] = 0.01;
            }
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
        plain.metadata = {"hand-built icosphere", 0.0, "analytic", std::nullopt, std::nullopt, "", ""};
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
        tp.metadata = {"sample:torus:64x64x32", torus.iso, "goss:4:7", 4.0, 7, "", ""};
        ExportOptions td = tp, to = tp;
        td.draco.enabled = true;
        to.meshopt.enabled = true;
        w.add("torus", &tm, nullptr, tp, "none");
        w.add("torus_draco", &tm, nullptr, td, "draco");
        w.add("torus_meshopt", &tm, nullptr, to, "meshopt");

        write_file_atomically(w.dir + "/manifest.json", w.manifest.dump(1) + "\n");
        std::printf("export_fixtures: %zu files in %s\n", w.manifest.size(), w.dir.c_str());
    } catch (const Error& e) {
        std::fprintf(stderr, "export_fixtures: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
