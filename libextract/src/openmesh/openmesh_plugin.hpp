#pragma once
// Private: what isokit does with OpenMesh (OBJ/OFF writing, the `openmesh` decimator), in a plug-in
// of its own, isokit-openmesh.so, loaded on first use. Linked into the library, OpenMesh was mapped
// and initialised (its IO manager registers a dozen readers and writers) by every process, though
// only these two rarely chosen paths use it: ~1 ms of start-up and 1 MiB resident (issue 16).
// The host (openmesh_library.cpp, in isokit::core) and the plug-in (openmesh_plugin.cpp) are built
// together; the table carries isokit's version and the layout of what crosses it, and a plug-in of
// another build is refused. Plug-in functions never throw: they return false with a message.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "isokit/mesh.hpp"

namespace isokit {

struct OpenMeshGeometry {
    std::span<const Vec3f> positions, normals;
    std::span<const std::uint32_t> indices;  // three per triangle; empty for points
};

struct OpenMeshPlugin {
    const char* version;  // isokit::version of the plug-in's build
    std::size_t layout;   // openmesh_plugin_layout() of the plug-in's build
    // The OBJ or OFF text ("obj"/"off") of `g` with vertex normals, 9 significant digits.
    bool (*encode)(const OpenMeshGeometry& g, const char* format, std::string& text, std::string& error);
    // OpenMesh's Decimater on `fine` down to `target` faces: the coarse triangles as fine vertex ids.
    bool (*decimate)(const TriangleMesh& fine, std::size_t target, std::vector<std::uint32_t>& indices,
                     std::string& error);
};

// Changes when anything crossing the table changes size.
constexpr std::size_t openmesh_plugin_layout() {
    return sizeof(OpenMeshPlugin) + 1000 * sizeof(OpenMeshGeometry) + 1000000 * sizeof(TriangleMesh);
}

// The plug-in's entry point (extern "C", the one symbol it exports).
inline constexpr const char* kOpenMeshPluginEntry = "isokit_openmesh_plugin";
inline constexpr const char* kOpenMeshPluginFile = "isokit-openmesh.so";

// The loaded plug-in, found on the first call (thread-safe) and kept for the process's life: first
// by the loader's search from the calling program (its RUNPATH: the build tree's or the install's
// lib/isokit), then in the install directory. Throws Error naming what needs it, where it looked
// and why it failed.
const OpenMeshPlugin& openmesh_plugin(const std::string& needed_by);

}  // namespace isokit
