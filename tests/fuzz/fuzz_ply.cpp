// PLY reader: ASCII and binary of either byte order, any property types, polygons.
#include "mesh_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace isokit;
    const std::string path = fuzz::scratch().write("input.ply", data, size);
    fuzz::read_mesh_and_check([&] { return read_mesh_file(path); });
    return 0;
}
