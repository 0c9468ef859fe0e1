// NRRD reader (attached and detached headers; raw, gzip, ascii and hex data). A detached header
// may name the scratch folder's data.raw / data.gz (see harness_support.cpp).
#include "harness_support.hpp"
#include "isokit/io/read_volume.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace isokit;
    const std::string path = fuzz::scratch().write("input.nrrd", data, size);
    fuzz::read_and_check([&] { return read_nrrd(path, ReadOptions{fuzz::max_bytes}); });
    return 0;
}
