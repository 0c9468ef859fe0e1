// glTF reader: inputs starting with the GLB magic are read as input.glb, others as input.gltf
// (JSON; buffers by data URI or by a file name such as the scratch folder's data.raw).
#include <cstring>

#include "mesh_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace isokit;
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::string path = fuzz::scratch().write(glb ? "input.glb" : "input.gltf", data, size);
    fuzz::read_mesh_and_check([&] { return read_mesh_file(path); });
    return 0;
}
