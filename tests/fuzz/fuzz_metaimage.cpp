// MetaImage reader (.mha with LOCAL data, .mhd naming data.raw / data.gz / data.zlib in the
// scratch folder; raw or compressed).
#include "harness_support.hpp"
#include "isokit/io/read_volume.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace isokit;
    const std::string path = fuzz::scratch().write("input.mha", data, size);
    fuzz::read_and_check([&] { return read_metaimage(path, ReadOptions{fuzz::max_bytes}); });
    return 0;
}
