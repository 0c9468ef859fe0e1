// Writes normal-mapped GLB files for the real-client checks (three.js: tests/js/normal_map_three.mjs,
// Blender: tests/bake/blender_normal_pass.py), built here from isokit's atlas and tangents and a
// simple bake of the filter's normals (goss:4), so that the clients' decoding of TEXCOORD_0,
// TANGENT and normalTexture is tested on its own:
//   fine.glb        the marching-cubes surface with its gradient normals;
//   coarse.glb      that surface decimated (meshoptimizer) with the kept vertices' normals;
//   coarse_map.glb  the coarse mesh with uv, MikkTSpace tangents and a tangent-space normal map
//                   holding, per texel, the filter's normal at the iso-surface point found from
//                   the texel's coarse point along its interpolated normal.
// Usage: normal_map_fixtures OUT_DIR [SAMPLE_SPEC] [FACE_FRACTION] [TEXTURE_SIZE]
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

#include <meshoptimizer.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../bake_meshes.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/bake/tangents.hpp"
#include "isokit/error.hpp"

using namespace isokit;
using json = nlohmann::json;

namespace {

Vec3 unit(const Vec3& v) { return (1 / length(v)) * v; }

// A minimal glTF 2.0 binary: one mesh, one material (normal map if png is not empty).
void write_glb(const std::string& path, const TriangleMesh& m, const std::vector<Vec2f>* uvs,
               const std::vector<Vec4f>* tangents, const std::string& png) {
    std::string bin;
    json doc = {{"asset", {{"version", "2.0"}, {"generator", "isokit normal_map_fixtures"}}},
                {"scene", 0}, {"scenes", {{{"nodes", {0}}}}}, {"nodes", {{{"mesh", 0}}}},
                {"bufferViews", json::array()}, {"accessors", json::array()}};
    auto view = [&](const void* data, std::size_t bytes, int target) {
        while (bin.size() % 4) bin.push_back('\0');
        json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
        if (target) v["target"] = target;
        bin.append(static_cast<const char*>(data), bytes);
        doc["bufferViews"].push_back(v);
        return int(doc["bufferViews"].size() - 1);
    };
    auto accessor = [&](const void* data, std::size_t count, int components, const char* type, int gl_type, int target) {
        const std::size_t size = gl_type == 5126 || gl_type == 5125 ? 4 : 2;
        json a = {{"bufferView", view(data, count * components * size, target)}, {"componentType", gl_type},
                  {"count", count}, {"type", type}};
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
    json material = {{"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.8, 0.8, 1}}, {"metallicFactor", 0},
                                               {"roughnessFactor", 0.5}}}};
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

TriangleMesh decimate(const TriangleMesh& fine, double fraction) {
    std::vector<std::uint32_t> kept(fine.indices.size());
    const std::size_t target = std::size_t(double(fine.triangle_count()) * fraction) * 3;
    float error = 0;
    kept.resize(meshopt_simplify(kept.data(), fine.indices.data(), fine.indices.size(), &fine.positions[0][0],
                                 fine.vertex_count(), sizeof(Vec3f), target, 0.05f, 0, &error));
    TriangleMesh coarse;
    std::vector<std::uint32_t> remap(fine.vertex_count(), UINT32_MAX);
    for (std::uint32_t v : kept) {
        if (remap[v] == UINT32_MAX) {
            remap[v] = std::uint32_t(coarse.positions.size());
            coarse.positions.push_back(fine.positions[v]);
            coarse.normals.push_back(fine.normals[v]);
        }
        coarse.indices.push_back(remap[v]);
    }
    return coarse;
}

// The tangent-space normal map: per texel whose centre lies in a triangle, the filter's normal at
// the surface point reached by Newton steps (on the analytic function) from the interpolated
// position along the interpolated normal, in the frame (T, cross(N, T) w, N); empty texels take
// the mean of filled neighbours.
std::string bake(const AtlasMesh& a, const std::vector<Vec4f>& tangents, const Sample& sample, const GradientField& field) {
    const int size = a.texture_size;
    std::vector<Vec3> map(std::size_t(size) * size, Vec3{0, 0, 0});
    std::vector<char> filled(map.size(), 0);
    for (std::size_t t = 0; t < a.mesh.triangle_count(); ++t) {
        const std::uint32_t* v = &a.mesh.indices[3 * t];
        double x[3], y[3];
        for (int i = 0; i < 3; ++i) x[i] = a.uvs[v[i]][0] * size, y[i] = a.uvs[v[i]][1] * size;
        const double area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
        if (area == 0) continue;
        const int x0 = std::max(0, int(std::floor(std::min({x[0], x[1], x[2]})))),
                  x1 = std::min(size - 1, int(std::ceil(std::max({x[0], x[1], x[2]}))));
        const int y0 = std::max(0, int(std::floor(std::min({y[0], y[1], y[2]})))),
                  y1 = std::min(size - 1, int(std::ceil(std::max({y[0], y[1], y[2]}))));
        for (int py = y0; py <= y1; ++py)
            for (int px = x0; px <= x1; ++px) {
                const double sx = px + 0.5, sy = py + 0.5;
                double w[3];
                for (int i = 0; i < 3; ++i) {
                    const int j = (i + 1) % 3, k = (i + 2) % 3;
                    w[i] = ((x[k] - x[j]) * (sy - y[j]) - (y[k] - y[j]) * (sx - x[j])) / area;
                }
                if (w[0] < 0 || w[1] < 0 || w[2] < 0) continue;
                Vec3 p{0, 0, 0}, n{0, 0, 0}, tg{0, 0, 0};
                for (int i = 0; i < 3; ++i) {
                    p = p + w[i] * to_double(a.mesh.positions[v[i]]);
                    n = n + w[i] * to_double(a.mesh.normals[v[i]]);
                    tg = tg + w[i] * Vec3{tangents[v[i]][0], tangents[v[i]][1], tangents[v[i]][2]};
                }
                n = unit(n);
                Vec3 q = p;
                for (int it = 0; it < 8; ++it) {  // f(q + s n) = iso along the normal
                    const double f = sample.truth.value(q) - sample.iso, d = dot(sample.truth.gradient(q), n);
                    if (!(std::fabs(d) > 1e-12)) break;
                    const double step = std::clamp(-f / d, -1.0, 1.0);
                    q = q + step * n;
                    if (std::fabs(step) < 1e-6) break;
                }
                const Vec3 truth = unit(-1 * field.interpolate(q));
                const Vec3 T = unit(tg - dot(tg, n) * n);
                const Vec3 B = double(tangents[v[0]][3]) * cross(n, T);
                const std::size_t at = std::size_t(py) * size + px;
                map[at] = {dot(truth, T), dot(truth, B), std::max(dot(truth, n), 0.0)};
                filled[at] = 1;
            }
    }
    for (int ring = 0; ring < 16; ++ring) {
        std::vector<char> next = filled;
        for (int py = 0; py < size; ++py)
            for (int px = 0; px < size; ++px) {
                const std::size_t at = std::size_t(py) * size + px;
                if (filled[at]) continue;
                Vec3 sum{0, 0, 0};
                int count = 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int qx = px + dx, qy = py + dy;
                        if (qx < 0 || qy < 0 || qx >= size || qy >= size || !filled[std::size_t(qy) * size + qx]) continue;
                        sum = sum + map[std::size_t(qy) * size + qx];
                        ++count;
                    }
                if (count) map[at] = (1.0 / count) * sum, next[at] = 1;
            }
        filled.swap(next);
    }
    std::vector<unsigned char> rgb(map.size() * 3);
    for (std::size_t i = 0; i < map.size(); ++i) {
        const Vec3 m = filled[i] ? unit(map[i]) : Vec3{0, 0, 1};
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = (unsigned char)std::lround(std::clamp(127.5 * (m[c] + 1), 0.0, 255.0));
    }
    std::string png;
    stbi_write_png_to_func([](void* ctx, void* data, int n) { static_cast<std::string*>(ctx)->append(static_cast<char*>(data), n); },
                           &png, size, size, 3, rgb.data(), size * 3);
    return png;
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
        const TriangleMesh coarse = decimate(fine, fraction);
        AtlasMesh atlas = build_atlas(coarse, {size, 1, 2});
        const std::vector<Vec4f> tangents = mikktspace_tangents(atlas);
        write_glb(dir + "/fine.glb", fine, nullptr, nullptr, "");
        write_glb(dir + "/coarse.glb", coarse, nullptr, nullptr, "");
        write_glb(dir + "/coarse_map.glb", atlas.mesh, &atlas.uvs, &tangents, bake(atlas, tangents, sample, field));
        std::printf("fine %zu triangles, coarse %zu, atlas %d charts, fill %.3f, %d^2\n", fine.triangle_count(),
                    coarse.triangle_count(), atlas.charts, atlas.fill, size);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "normal_map_fixtures: %s\n", e.what());
        return 1;
    }
    return 0;
}
