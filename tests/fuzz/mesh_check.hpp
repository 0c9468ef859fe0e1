#pragma once
// Consistency of a mesh read back by the PLY and glTF readers: what every consumer (renderer,
// metrics) indexes without further checks.
#include "harness_support.hpp"
#include "isokit/export/mesh_io.hpp"

namespace isokit::fuzz {

inline void check_mesh_file(const MeshFile& file) {
    const TriangleMesh& m = file.mesh;
    if (!m.normals.empty() && m.normals.size() != m.positions.size()) fail("normals and positions differ in count");
    if (file.points && !m.indices.empty()) fail("a point cloud with indices");
    if (m.indices.size() % 3 != 0) fail("index count not a multiple of 3");
    for (std::uint32_t i : m.indices)
        if (i >= m.positions.size()) fail("index " + std::to_string(i) + " out of range");
}

template <class Read>
void read_mesh_and_check(Read&& read) {
    try {
        check_mesh_file(read());
    } catch (const Error& e) {
        const std::string message = e.what();
        if (message.find(scratch().dir()) == std::string::npos)
            fail("error message does not name the file: \"" + message + "\"");
    }
}

}  // namespace isokit::fuzz
