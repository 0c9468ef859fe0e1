// Writes meshes with isokit's MikkTSpace tangents for tests/js/mikktspace_compare.mjs, which
// recomputes them with the reference implementation (npm `mikktspace`). Each OUT/<name>.bin holds
// what a glTF client reads, de-indexed: uint32 corner count n, then float32 little-endian positions
// (3n), normals (3n), uvs (2n) and isokit's TANGENT (4n) per corner, from mikktspace_tangents (the
// per-vertex tangents after splitting). OUT/manifest.json lists the names.
// Usage: tangent_fixtures OUT_DIR
#include <cstdio>
#include <filesystem>
#include <string>

#include "../bake_meshes.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/bake/tangents.hpp"
#include "isokit/error.hpp"

using namespace isokit;

namespace {

template <class T>
void append(std::string& bytes, const T& value) {
    bytes.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

void write(const std::string& dir, const std::string& name, AtlasMesh a) {
    const std::vector<Vec4f> tangents = mikktspace_tangents(a);
    std::string bytes;
    append(bytes, std::uint32_t(a.mesh.indices.size()));
    for (std::uint32_t v : a.mesh.indices) append(bytes, a.mesh.positions[v]);
    for (std::uint32_t v : a.mesh.indices) append(bytes, a.mesh.normals[v]);
    for (std::uint32_t v : a.mesh.indices) append(bytes, a.uvs[v]);
    for (std::uint32_t v : a.mesh.indices) append(bytes, tangents[v]);
    write_file_atomically(dir + "/" + name + ".bin", bytes);
    std::printf("%s: %zu triangles, %zu vertices\n", name.c_str(), a.mesh.triangle_count(), a.mesh.vertex_count());
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: tangent_fixtures OUT_DIR\n");
        return 2;
    }
    try {
        const std::string dir = argv[1];
        std::filesystem::create_directories(dir);
        write(dir, "uv_sphere", test::uv_sphere(64, 32));
        write(dir, "irregular", test::irregular_mesh());
        write(dir, "mirrored", test::mirrored_grid(24));
        write(dir, "torus_atlas", build_atlas(test::sample_surface("sample:torus:64x64x32"), {1024, 1, 2}));
        write(dir, "marschner_lobb_atlas",
              build_atlas(test::sample_surface("sample:marschner-lobb:41x41x41"), {1024, 1, 2}));
        write_file_atomically(dir + "/manifest.json",
                              R"(["uv_sphere", "irregular", "mirrored", "torus_atlas", "marschner_lobb_atlas"])");
    } catch (const Error& e) {
        std::fprintf(stderr, "tangent_fixtures: %s\n", e.what());
        return 1;
    }
    return 0;
}
