#pragma once
// The pieces of EXT_meshopt_compression + KHR_mesh_quantization: quantise positions to u16 on a
// uniform grid (so that a uniform node scale undoes it and normals are unaffected), octahedral
// normals as normalized int8/int16 (meshopt's OCTAHEDRAL filter), and meshoptimizer's vertex and
// index codecs.
#include <cstdint>
#include <string>
#include <vector>

#include "isokit/mesh.hpp"

namespace isokit {

struct QuantizedPositions {
    std::vector<std::uint16_t> xyzw;  // 4 per vertex (w = 0): byteStride 8 keeps 4-byte alignment
    Vec3 translation{0, 0, 0};        // position = translation + scale * q
    double scale = 1;
    std::array<std::uint16_t, 3> min{0, 0, 0}, max{0, 0, 0};
};
// bits in 1..16: q spans 0..2^bits - 1 along the longest axis of the bounds.
QuantizedPositions quantize_positions(const std::vector<Vec3f>& positions, int bits);

// Octahedral encoding with `bits` per component (meshopt_encodeFilterOct): stride 4 (int8, bits
// <= 8) or 8 (int16). Returns count * stride bytes.
std::vector<std::uint8_t> encode_octahedral_normals(const std::vector<Vec3f>& normals, int bits, std::size_t& stride);

std::vector<std::uint8_t> meshopt_encode_attributes(const void* data, std::size_t count, std::size_t stride);
std::vector<std::uint8_t> meshopt_encode_triangles(const std::vector<std::uint32_t>& indices, std::size_t vertex_count);

// Decodes one EXT_meshopt_compression bufferView (mode "ATTRIBUTES", "TRIANGLES" or "INDICES",
// filter "NONE" or "OCTAHEDRAL") into count * stride bytes; throws Error naming `path` when the
// data is malformed or the combination is unsupported.
std::vector<std::uint8_t> meshopt_decode_view(const std::string& path, const std::uint8_t* data, std::size_t size,
                                              std::size_t count, std::size_t stride, const std::string& mode,
                                              const std::string& filter);

}  // namespace isokit
