// Format dispatch and the option checks that do not belong to any one format.
#include "isokit/export/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "gltf.hpp"
#include "isokit/error.hpp"
#include "openmesh_io.hpp"
#include "ply.hpp"

namespace isokit {

namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

const char* name_of(ExportFormat f) {
    switch (f) {
        case ExportFormat::ply:
            return "PLY";
        case ExportFormat::gltf:
            return ".gltf";
        case ExportFormat::glb:
            return "GLB";
        case ExportFormat::obj:
            return "OBJ";
        case ExportFormat::off:
            return "OFF";
        case ExportFormat::automatic:
            break;
    }
    return "automatic";
}

void check_range(const std::string& path, const char* option, int value, int lo, int hi) {
    if (value < lo || value > hi)
        throw Error(path + ": " + option + " must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                    std::to_string(value));
}

void check_options(const std::string& path, ExportFormat f, bool points, const ExportOptions& o) {
    const bool gltf = f == ExportFormat::gltf || f == ExportFormat::glb;
    if (o.ascii && f != ExportFormat::ply)
        throw Error(path + ": ASCII output applies to PLY only, not " + std::string(name_of(f)));
    if (o.draco.enabled && o.meshopt.enabled) throw Error(path + ": choose one of Draco and meshopt compression");
    if ((o.draco.enabled || o.meshopt.enabled) && !gltf)
        throw Error(path + ": " + (o.draco.enabled ? "Draco" : "meshopt") +
                    " compression needs a .gltf or .glb output, not " + name_of(f));
    if (o.draco.enabled && points)
        throw Error(path +
                    ": Draco compresses triangle meshes only (KHR_draco_mesh_compression has no points); "
                    "use meshopt for point clouds");
    if (o.draco.enabled) {
        check_range(path, "Draco position bits", o.draco.position_bits, 8, 30);
        check_range(path, "Draco normal bits", o.draco.normal_bits, 4, 16);
        check_range(path, "Draco speed", o.draco.speed, 0, 10);
        check_range(path, "Draco texcoord bits", o.draco.texcoord_bits, 14, 30);
    }
    if (o.meshopt.enabled) {
        check_range(path, "meshopt position bits", o.meshopt.position_bits, 8, 16);
        check_range(path, "meshopt normal bits", o.meshopt.normal_bits, 4, 16);
    }
    for (double v : o.placement)
        if (!std::isfinite(v)) throw Error(path + ": the placement matrix holds a non-finite value");
}

void write_any(const std::string& path, const GeometryView& g, const ExportOptions& o) {
    const ExportFormat f = export_format_for(path, o.format);
    check_options(path, f, g.points(), o);
    switch (f) {
        case ExportFormat::ply:
            write_ply(path, g, o);
            return;
        case ExportFormat::gltf:
            write_gltf_points(path, g, o, false);
            return;  // meshes go through write_scene
        case ExportFormat::glb:
            write_gltf_points(path, g, o, true);
            return;
        case ExportFormat::obj:
        case ExportFormat::off:
            write_openmesh(path, g, f, o.durable);
            return;
        case ExportFormat::automatic:
            break;
    }
    throw Error(path + ": no format");
}

}  // namespace

ExportFormat export_format_for(const std::string& path, ExportFormat requested) {
    if (requested != ExportFormat::automatic) return requested;
    const std::string ext = lower_extension(path);
    if (ext == ".ply") return ExportFormat::ply;
    if (ext == ".gltf") return ExportFormat::gltf;
    if (ext == ".glb") return ExportFormat::glb;
    if (ext == ".obj") return ExportFormat::obj;
    if (ext == ".off") return ExportFormat::off;
    throw Error(path + ": cannot tell the output format from the name; use .ply, .gltf, .glb, .obj or .off" +
                (ext.empty() ? std::string(" (or give the format explicitly)") : std::string()));
}

void write_scene(const std::string& path, const Scene& scene, const ExportOptions& o) {
    const ExportFormat f = export_format_for(path, o.format);
    if (f != ExportFormat::gltf && f != ExportFormat::glb)
        throw Error(path + ": a scene of several meshes is written as .gltf or .glb (PLY, OBJ and OFF hold one mesh)");
    check_options(path, f, false, o);
    if (!is_identity(o.placement))
        throw Error(path + ": write_scene takes the placement as Scene::root, not ExportOptions::placement");
    const auto& r = scene.root;
    const double det =
        r[0] * (r[5] * r[10] - r[9] * r[6]) - r[4] * (r[1] * r[10] - r[9] * r[2]) + r[8] * (r[1] * r[6] - r[5] * r[2]);
    if (!(det > 0))
        throw Error(path +
                    ": Scene::root must have a positive determinant (a rotation and a scale; a mirrored frame "
                    "reverses the triangles' winding instead)");
    write_gltf_scene(path, scene, o, f == ExportFormat::glb);
}

void write_mesh(const std::string& path, const TriangleMesh& mesh, const ExportOptions& options) {
    const ExportFormat f = export_format_for(path, options.format);
    if (f == ExportFormat::gltf || f == ExportFormat::glb) {
        // The one-mesh scene, placed by options.placement.
        check_options(path, f, false, options);
        Scene scene;
        scene.root = options.placement;
        scene.meshes.push_back({"isokit surface", &mesh, nullptr, nullptr, surface_material(mesh, palette_color(0)),
                                options.metadata.iso});
        write_gltf_scene(path, scene, options, f == ExportFormat::glb);
        return;
    }
    write_any(path, view_of(mesh), options);
}

void write_points(const std::string& path, const PointCloud& points, const ExportOptions& options) {
    write_any(path, view_of(points), options);
}

MeshFile read_mesh_file(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".ply") return read_ply(path);
    if (ext == ".gltf" || ext == ".glb") return read_gltf(path);
    if (ext == ".obj" || ext == ".off")
        throw Error(path +
                    ": isokit writes OBJ/OFF but reads only PLY and glTF/GLB (OpenMesh's OBJ reader is not "
                    "safe on damaged files)");
    // No telling extension: look at the first bytes.
    std::ifstream in(path, std::ios::binary);
    char magic[4] = {0, 0, 0, 0};
    in.read(magic, 4);
    if (std::string(magic, 3) == "ply") return read_ply(path);
    if (std::string(magic, 4) == "glTF" || magic[0] == '{') return read_gltf(path);
    throw Error(path + ": unknown mesh format (expected PLY, glTF, GLB, OBJ or OFF)");
}

TriangleMesh read_mesh(const std::string& path) {
    MeshFile f = read_mesh_file(path);
    if (f.points && !f.mesh.positions.empty()) throw Error(path + ": holds points, not a triangle mesh");
    return std::move(f.mesh);
}

PointCloud read_points(const std::string& path) {
    MeshFile f = read_mesh_file(path);
    if (!f.points && !f.mesh.indices.empty()) throw Error(path + ": holds a triangle mesh, not points");
    PointCloud p;
    p.positions = std::move(f.mesh.positions);
    p.normals = std::move(f.mesh.normals);
    return p;
}

}  // namespace isokit
