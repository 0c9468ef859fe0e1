// The renderer on normal-mapped glTF: the texture sampling and tangent frame glTF prescribes, a baked
// torus read back from its GLB against the fine mesh (per-pixel shading normals under one camera),
// and the base colours of a multi-mesh scene.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "isokit/bake/bake_pipeline.hpp"
#include "isokit/error.hpp"
#include "isokit/export/mesh_io.hpp"
#include "isokit/export/scene.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/render/normal_map.hpp"
#include "isokit/render/render.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"

using namespace isokit;
using namespace isokit::render;

namespace {

std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("isokit_render_nm_" + name)).string();
}

NormalTexture texture_of(int w, int h, std::vector<std::uint8_t> rgb) {
    NormalTexture t;
    t.width = w;
    t.height = h;
    t.rgb = std::move(rgb);
    return t;
}

}  // namespace

TEST_CASE("normal textures are sampled bilinearly between texel centres, clamped to the edge") {
    // Two texels side by side: red channel 0 and 255, i.e. x = -1 and +1.
    const NormalTexture t = texture_of(2, 1, {0, 128, 255, 255, 128, 255});
    CHECK(sample_normal_texture(t, 0.25, 0.5)[0] == Approx(-1));  // first texel's centre
    CHECK(sample_normal_texture(t, 0.75, 0.5)[0] == Approx(1));
    CHECK(sample_normal_texture(t, 0.5, 0.5)[0] == Approx(0).margin(1e-12));  // half way
    CHECK(sample_normal_texture(t, 0.375, 0.5)[0] == Approx(-0.5));
    CHECK(sample_normal_texture(t, -3.0, 0.5)[0] == Approx(-1));  // clamp to edge, no wrap
    CHECK(sample_normal_texture(t, 7.0, 9.0)[0] == Approx(1));
    CHECK(sample_normal_texture(t, 0.25, 0.5)[2] == Approx(1));
    NormalTexture scaled = t;
    scaled.scale = 0.5f;  // scales x and y, not z
    CHECK(sample_normal_texture(scaled, 0.25, 0.5)[0] == Approx(-0.5));
    CHECK(sample_normal_texture(scaled, 0.25, 0.5)[2] == Approx(1));
}

TEST_CASE("the mapped normal is T x + B y + N z with B = cross(N, T) w") {
    const Vec3 n{0, 0, 1}, t{1, 0, 0};
    const Vec3 up = apply_normal_map(n, t, 1, {0, 1, 0});  // +Y green: along B = cross(N, T) = +y
    CHECK(up[1] == Approx(1));
    const Vec3 down = apply_normal_map(n, t, -1, {0, 1, 0});  // w = -1 mirrors the bitangent
    CHECK(down[1] == Approx(-1));
    const Vec3 flat = apply_normal_map(n, t, 1, {0, 0, 1});
    CHECK(flat[2] == Approx(1));
    const Vec3 tilted = apply_normal_map(n, t, 1, {1, 0, 1});
    CHECK(tilted[0] == Approx(std::sqrt(0.5)));
    CHECK(tilted[2] == Approx(std::sqrt(0.5)));
    CHECK(apply_normal_map(n, {0, 0, 0}, 1, {1, 0, 0})[2] == Approx(1));  // no tangent: the normal
}

TEST_CASE("an image that does not decode is an error naming it") {
    const std::vector<std::uint8_t> junk{0x89, 'P', 'N', 'G', 1, 2, 3, 4, 5};
    CHECK_THROWS_WITH(decode_normal_texture(junk, "t.gltf: n.png"),
                      Catch::Contains("t.gltf: n.png") && Catch::Contains("does not decode"));
    CHECK_THROWS_AS(decode_normal_texture({}, "x"), Error);
}

TEST_CASE("a baked torus read from its GLB shades like the fine mesh, its map at least halving the angle") {
    const Sample s = make_sample(parse_sample_spec("sample:torus:96x96x48"));
    const GradientField field(s.volume, make_filter(parse_filter("goss:4")));
    const TriangleMesh fine = marching_cubes(s.volume, s.iso, field);
    BakePipelineOptions bo;
    bo.faces.percent = 2;
    bo.texture_size = 512;
    const BakeResult baked = bake_surface(s.volume, s.iso, field, bo);
    REQUIRE(baked.atlas.mesh.triangle_count() < fine.triangle_count() / 20);

    isokit::Scene scene_desc;
    SceneMesh sm;
    sm.name = "baked";
    sm.mesh = &baked.atlas.mesh;
    sm.texcoords = &baked.atlas.uvs;
    sm.tangents = &baked.tangents;
    sm.material = surface_material(baked.atlas.mesh, palette_color(0));
    sm.material.normal_texture_png = baked.png;
    scene_desc.meshes.push_back(sm);
    const std::string path = temp_path("torus.glb");
    write_scene(path, scene_desc);
    MeshFile file = read_mesh_file(path);
    std::filesystem::remove(path);
    REQUIRE(file.parts.size() == 1);
    const MeshFilePart& part = file.parts[0];
    REQUIRE(part.material);
    CHECK(part.material->normal_texture == baked.png);  // the GLB's image, byte for byte
    CHECK(part.material->normal_scale == 1.0f);
    REQUIRE(part.tangents.size() == part.mesh.positions.size());
    const NormalTexture map = decode_normal_texture(part.material->normal_texture, "torus.glb");
    CHECK(map.width == baked.map.size);
    CHECK(map.rgb == baked.map.rgb);

    const Device device;
    RenderOptions ro;
    ro.width = ro.height = 320;
    render::Scene fine_scene(device);
    fine_scene.add_mesh(fine);
    fine_scene.commit();
    const Camera camera = fit_camera(fine_scene.bounds(), CameraOptions{}, ro.width, ro.height);
    const NormalImage reference = render_normals(fine_scene, camera, ro);

    // Renders the coarse mesh with `texture` (or without a map) under the fine mesh's camera.
    auto angle_to_fine = [&](const NormalTexture* texture) {
        render::Scene coarse(device);
        const std::size_t id = coarse.add_mesh(part.mesh);
        if (texture) coarse.set_normal_map(id, part.texcoords, part.tangents, *texture);
        coarse.commit();
        const NormalImageDifference d = compare_normal_images(render_normals(coarse, camera, ro), reference);
        CHECK(d.angle.count > 20000);
        return d.angle.mean;
    };
    NormalTexture flipped = map;
    for (std::size_t i = 1; i < flipped.rgb.size(); i += 3) flipped.rgb[i] = 255 - flipped.rgb[i];
    const double with_map = angle_to_fine(&map), without_map = angle_to_fine(nullptr),
                 green_flipped = angle_to_fine(&flipped);
    INFO("per-pixel mean angle to the fine mesh: with map " << with_map << ", without " << without_map
                                                            << ", green flipped " << green_flipped);
    CHECK(with_map <= 0.5 * without_map);
    CHECK(green_flipped > with_map * 1.5);
}

TEST_CASE("each mesh of a glTF scene shows its material's base colour") {
    // Two unit squares facing +z (toward an eye straight above), one per mesh, side by side.
    TriangleMesh left, right;
    for (TriangleMesh* m : {&left, &right}) {
        const float x0 = m == &left ? -1.1f : 0.1f;
        m->positions = {{x0, -0.5f, 0}, {x0 + 1, -0.5f, 0}, {x0 + 1, 0.5f, 0}, {x0, 0.5f, 0}};
        m->normals.assign(4, Vec3f{0, 0, 1});
        m->indices = {0, 1, 2, 0, 2, 3};
    }
    isokit::Scene scene_desc;
    scene_desc.meshes.push_back(
        {"left", &left, nullptr, nullptr, surface_material(left, {0.8f, 0.1f, 0.05f, 1}), std::nullopt});
    scene_desc.meshes.push_back(
        {"right", &right, nullptr, nullptr, surface_material(right, {0.05f, 0.3f, 0.7f, 1}), std::nullopt});
    const std::string path = temp_path("two.gltf");
    write_scene(path, scene_desc);
    const MeshFile file = read_mesh_file(path);
    std::filesystem::remove(path);
    std::filesystem::remove(temp_path("two.bin"));
    REQUIRE(file.parts.size() == 2);

    const Device device;
    render::Scene scene(device);
    for (const MeshFilePart& p : file.parts) {
        REQUIRE(p.material);
        const auto& c = p.material->base_color;
        scene.set_color(scene.add_mesh(p.mesh), Rgb{c[0], c[1], c[2]});
    }
    scene.commit();
    RenderOptions ro;
    ro.width = 200;
    ro.height = 100;
    ro.key_light = 0;  // the headlight alone: n.l = n.h = 1 on a face seen head-on
    CameraOptions co;
    co.elevation = 90;
    co.ortho = true;
    const Camera camera = fit_camera(scene.bounds(), co, ro.width, ro.height);
    const Image image = render_image(scene, camera, ro);
    for (const MeshFilePart& p : file.parts) {
        const auto& c = p.material->base_color;
        const Rgb albedo{c[0], c[1], c[2]};
        const LightSample headlight{{0, 0, 1}, ro.headlight, true};
        const Rgb8 expected = to_srgb8(shade_blinn_phong({0, 0, 1}, {0, 0, 1}, albedo, ro.material, {&headlight, 1}));
        const Vec3 centre = to_double(p.mesh.positions[0]) + Vec3{0.5, 0.5, 0};
        const ImagePoint at = project(camera, centre, ro.width, ro.height);
        const Rgb8 got = pixel(image, static_cast<int>(at.x), static_cast<int>(at.y));
        INFO(p.name << ": got " << int(got.r) << " " << int(got.g) << " " << int(got.b) << ", expected "
                    << int(expected.r) << " " << int(expected.g) << " " << int(expected.b));
        CHECK(got == expected);
    }
}
