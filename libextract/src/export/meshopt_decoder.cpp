#include <meshoptimizer.h>

#include "isokit/error.hpp"
#include "meshopt_encoder.hpp"

namespace isokit {

std::vector<std::uint8_t> meshopt_decode_view(const std::string& path, const std::uint8_t* data, std::size_t size,
                                              std::size_t count, std::size_t stride, const std::string& mode,
                                              const std::string& filter) {
    auto fail = [&](const std::string& what) { return Error(path + ": EXT_meshopt_compression: " + what); };
    if (stride == 0 || stride > 256) throw fail("bad byteStride " + std::to_string(stride));
    // meshopt's codecs expand at most ~64x (2 header bits per 16-byte group of a byte channel); a
    // count beyond that is malformed, and must not become an allocation.
    if (count > (size * 64 + 4096) / stride)
        throw fail("count " + std::to_string(count) + " cannot be encoded in " + std::to_string(size) + " bytes");
    std::vector<std::uint8_t> out(count * stride);
    int rc = 0;
    if (mode == "ATTRIBUTES") {
        if (stride % 4 != 0) throw fail("ATTRIBUTES needs a byteStride divisible by 4");
        rc = meshopt_decodeVertexBuffer(out.data(), count, stride, data, size);
    } else if (mode == "TRIANGLES") {
        if ((stride != 2 && stride != 4) || count % 3 != 0) throw fail("bad TRIANGLES view");
        rc = meshopt_decodeIndexBuffer(out.data(), count, stride, data, size);
    } else if (mode == "INDICES") {
        if (stride != 2 && stride != 4) throw fail("bad INDICES view");
        rc = meshopt_decodeIndexSequence(out.data(), count, stride, data, size);
    } else {
        throw fail("unknown mode '" + mode + "'");
    }
    if (rc != 0) throw fail("malformed " + mode + " data");
    if (filter == "OCTAHEDRAL") {
        if (mode != "ATTRIBUTES" || (stride != 4 && stride != 8)) throw fail("OCTAHEDRAL needs byteStride 4 or 8");
        meshopt_decodeFilterOct(out.data(), count, stride);
    } else if (filter != "NONE" && !filter.empty()) {
        throw fail("filter '" + filter + "' is not supported");
    }
    return out;
}

}  // namespace isokit
