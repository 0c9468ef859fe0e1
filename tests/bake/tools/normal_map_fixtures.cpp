// Writes baked GLB files for the real-client checks (three.js: tests/js/normal_map_three.mjs,
// Blender: tests/bake/blender_normal_pass.py) from isokit's bake pipeline (bake_surface, goss:4):
//   fine.glb        the marching-cubes surface with its gradient normals;
//   coarse.glb      the decimated mesh with its vertex normals, no map;
//   coarse_map.glb  the decimated mesh with uv, MikkTSpace tangents and the baked normal map.
// A small GLB writer of its own until `isokit bake` (write_scene) writes these files.
// Usage: normal_map_fixtures OUT_DIR [SAMPLE_SPEC] [FACE_FRACTION] [TEXTURE_SIZE]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../bake_meshes.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/bake/bake_pipeline.hpp"
#include "isokit/error.hpp"

using namespace isokit;
using json = nlohmann::json;

namespace {

// A minimal glTF 2.0 binary: one mesh, one material (normal map if png is not empty).
void write_glb(const std::string& path, const TriangleMesh& m, const std::vector<Vec2f>* uvs,
               const std::vector<Vec4f>* tangents, const std::string& png) {
    std::string bin;
    json doc = {{"asset", {{"version", "2.0"}, {"generator", "isokit normal_map_fixtures"}}},
                {"scene", 0},
                {"scenes", {{{"nodes", {0}}}}},
                {"nodes", {{{"mesh", 0}}}},
                {"bufferViews", json::array()},
                {"accessors", json::array()}};
    auto view = [&](const void* data, std::size_t bytes, int target) {
        while (bin.size() % 4) bin.push_back('\0');
        json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
        if (target) v["target"] = target;
        bin.append(static_cast<const char*>(data), bytes);
        doc["bufferViews"].push_back(v);
        return int(doc["bufferViews"].size() - 1);
    };
    auto accessor = [&](const void* data, std::size_t count, int components, const char* type, int gl_type,
                        int target) {
        const std::size_t size = gl_type == 5126 || gl_type == 5125 ? 4 : 2;
        json a = {{"bufferView", view(data, count * components * size, target)},
                  {"componentType", gl_type},
                  {"count", count},
                  {"type", type}};
        doc["accessors"].push_back(a);
        return int(doc["accessors"].size() - 1);
    };
    const std::size_t n = m.vertex_count();
    json attributes;
    attributes["POSITION"] = accessor(m.positions.data(), n, 3, "VEC3", 5126, 34962);
    const Bounds b = bounds_of(m.positions);
    doc["accessors"][attributes["POSITION"].get<int>()]["min"] = {float(b.lo[0]), float(b.lo[1]), float(b.lo[2])};
    doc["accessors"][attributes["POSITION"].get<int>()]["max"] = {float(b.hi[0]), float(b.hi[1]), float(b.hi[2])};
    attributes["NORMAL"] = accessor(m.normals.data(), n, 3, "VEC3", 5126, 34962);
    if (uvs) attributes["TEXCOORD_0"] = accessor(uvs->data(), n, 2, "VEC2", 5126, 34962);
    if (tangents) attributes["TANGENT"] = accessor(tangents->data(), n, 4, "VEC4", 5126, 34962);
    const int indices = accessor(m.indices.data(), m.indices.size(), 1, "SCALAR", 5125, 34963);
    json material = {{"pbrMetallicRoughness",
                      {{"baseColorFactor", {0.8, 0.8, 0.8, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 0.5}}}};
    if (!png.empty()) {
        doc["images"] = {{{"bufferView", view(png.data(), png.size(), 0)}, {"mimeType", "image/png"}}};
        doc["samplers"] = {{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}}};
        doc["textures"] = {{{"sampler", 0}, {"source", 0}}};
        material["normalTexture"] = {{"index", 0}};
    }
    doc["materials"] = {material};
    doc["meshes"] = {{{"primitives", {{{"attributes", attributes}, {"indices", indices}, {"material", 0}}}}}};
    while (bin.size() % 4) bin.push_back('\0');
    doc["buffers"] = {{{"byteLength", bin.size()}}};
    std::string text = doc.dump();
    while (text.size() % 4) text.push_back(' ');
    std::string glb;
    auto u32 = [&](std::uint32_t v) { glb.append(reinterpret_cast<const char*>(&v), 4); };
    u32(0x46546C67);
    u32(2);
    u32(std::uint32_t(12 + 8 + text.size() + 8 + bin.size()));
    u32(std::uint32_t(text.size()));
    u32(0x4E4F534A);
    glb += text;
    u32(std::uint32_t(bin.size()));
    u32(0x004E4942);
    glb += bin;
    write_file_atomically(path, glb);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argc > 5) {
        std::fprintf(stderr, "usage: normal_map_fixtures OUT_DIR [SAMPLE_SPEC] [FACE_FRACTION] [TEXTURE_SIZE]\n");
        return 2;
    }
    try {
        const std::string dir = argv[1];
        const std::string spec = argc > 2 ? argv[2] : "sample:torus:128x128x64";
        const double fraction = argc > 3 ? std::stod(argv[3]) : 0.01;
        const int size = argc > 4 ? std::stoi(argv[4]) : 1024;
        std::filesystem::create_directories(dir);
        const Sample sample = make_sample(parse_sample_spec(spec));
        const GradientField field(sample.volume, make_filter(parse_filter("goss:4")));
        const TriangleMesh fine = marching_cubes(sample.volume, sample.iso, field);
        BakePipelineOptions options;
        options.faces.percent = 100 * fraction;
        options.texture_size = size;
        const BakeResult baked = bake_surface(sample.volume, sample.iso, field, options);
        const AtlasMesh& atlas = baked.atlas;
        const std::string png(baked.png.begin(), baked.png.end());
        write_glb(dir + "/fine.glb", fine, nullptr, nullptr, "");
        write_glb(dir + "/coarse.glb", atlas.mesh, nullptr, nullptr, "");
        write_glb(dir + "/coarse_map.glb", atlas.mesh, &atlas.uvs, &baked.tangents, png);
        const TriangleMesh& coarse = atlas.mesh;
        std::printf("fine %zu triangles, coarse %zu, atlas %d charts, fill %.3f, %d^2\n", fine.triangle_count(),
                    coarse.triangle_count(), atlas.charts, atlas.fill, size);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "normal_map_fixtures: %s\n", e.what());
        return 1;
    }
    return 0;
}
