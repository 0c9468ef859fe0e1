// Random damage to valid files of every format must end in an Error naming the file or in a sane
// mesh (indices in range, finite values) -- never in a crash, a hang or a huge allocation.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "isokit/error.hpp"
#include "isokit/export/mesh_io.hpp"
#include "test_meshes.hpp"

using namespace isokit;
using namespace isokit::test;

TEST_CASE("Randomly corrupted files never crash the readers", "[robust]") {
    const std::string dir = scratch("corruption");
    const TriangleMesh m = icosphere(2);
    ExportOptions ascii, draco, meshopt;
    ascii.ascii = true;
    draco.draco.enabled = true;
    meshopt.meshopt.enabled = true;
    const std::pair<const char*, ExportOptions> kinds[] = {{"a.ply", {}},    {"b.ply", ascii},   {"c.glb", {}},
                                                           {"d.glb", draco}, {"e.glb", meshopt}, {"f.gltf", meshopt}};
    std::mt19937 rng(12345);
    int errors = 0, decoded = 0;
    for (const auto& [name, options] : kinds) {
        const std::string path = dir + "/" + name;
        write_mesh(path, m, options);
        // For .gltf the JSON is damaged; its .bin stays intact.
        const std::string good = slurp(path);
        for (int trial = 0; trial < 150; ++trial) {
            std::string bad = good;
            const int flips = 1 + static_cast<int>(rng() % 8);
            for (int k = 0; k < flips; ++k) bad[rng() % bad.size()] = static_cast<char>(rng());
            if (trial % 5 == 0) bad.resize(rng() % bad.size());
            spit(path, bad);
            try {
                const MeshFile f = read_mesh_file(path);
                ++decoded;
                REQUIRE(f.mesh.normals.size() == f.mesh.positions.size());
                for (auto i : f.mesh.indices) REQUIRE(i < f.mesh.positions.size());
                for (const auto& p : f.mesh.positions)
                    REQUIRE((std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])));
            } catch (const Error& e) {
                ++errors;
                REQUIRE(std::string(e.what()).find(path) != std::string::npos);
            }
        }
    }
    INFO(errors << " errors, " << decoded << " decoded");
    CHECK(errors > 0);
}
