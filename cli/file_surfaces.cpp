#include "file_surfaces.hpp"

#include "isokit/error.hpp"

namespace isokit::cli {

namespace {

// (x, y, z) -> (x, -z, y) after `root`: glTF's +Y up becomes the renderer's +z up.
std::array<double, 16> renderer_frame(const std::array<double, 16>& root) {
    std::array<double, 16> m{};
    for (int col = 0; col < 4; ++col) {
        m[col * 4 + 0] = root[col * 4 + 0];
        m[col * 4 + 1] = -root[col * 4 + 2];
        m[col * 4 + 2] = root[col * 4 + 1];
        m[col * 4 + 3] = root[col * 4 + 3];
    }
    return m;
}

}  // namespace

render::Rgb linear_rgb(const std::array<float, 4>& c) { return {c[0], c[1], c[2]}; }

Surface file_surface(const std::string& file, MeshFilePart part, bool use_map, PartFrame frame) {
    const std::string what = file + ": mesh '" + part.name + "'";
    if (frame == PartFrame::scene) part = transformed(std::move(part), renderer_frame(part.root));
    Surface s;
    s.name = part.name;
    s.mesh = std::move(part.mesh);
    if (!part.material) return s;
    const MeshFileMaterial& m = *part.material;
    s.color = linear_rgb(m.base_color);
    if (!use_map || m.normal_texture.empty()) return s;
    if (m.normal_texcoord != 0)
        throw Error(what + ": its normal map is sampled with TEXCOORD_" + std::to_string(m.normal_texcoord) +
                    "; isokit reads TEXCOORD_0 only (--no-normal-map renders it without the map)");
    if (part.texcoords.empty())
        throw Error(what + ": it has a normal map but no TEXCOORD_0 (--no-normal-map renders it without the map)");
    if (part.tangents.empty())
        throw Error(what +
                    ": it has a normal map and TEXCOORD_0 but no TANGENT; isokit uses the file's tangents and "
                    "computes none (isokit bake exports them; --no-normal-map renders it without the map)");
    s.normal_map = render::decode_normal_texture(m.normal_texture, file + ": " + m.normal_texture_name);
    s.normal_map->scale = m.normal_scale;
    s.texcoords = std::move(part.texcoords);
    s.tangents = std::move(part.tangents);
    return s;
}

std::vector<Surface> file_surfaces(const std::string& file, MeshFile mesh_file, bool use_map, PartFrame frame) {
    std::vector<Surface> out;
    if (mesh_file.parts.empty()) {  // PLY
        out.emplace_back().mesh = std::move(mesh_file.mesh);
        return out;
    }
    for (MeshFilePart& part : mesh_file.parts) out.push_back(file_surface(file, std::move(part), use_map, frame));
    return out;
}

std::size_t add_surface(render::Scene& scene, Surface& s) {
    const std::size_t id =
        scene.add_mesh(s.mesh, s.error ? std::span<const float>(s.error->degrees) : std::span<const float>{});
    if (s.color) scene.set_color(id, *s.color);
    if (s.opacity < 1) scene.set_opacity(id, s.opacity);
    if (s.normal_map) scene.set_normal_map(id, s.texcoords, s.tangents, std::move(*s.normal_map));
    return id;
}

}  // namespace isokit::cli
