#include "meshopt_encoder.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>

namespace isokit {

QuantizedPositions quantize_positions(const std::vector<Vec3f>& positions, int bits) {
    QuantizedPositions q;
    const Bounds b = bounds_of(positions);
    if (b.empty()) return q;
    const double extent = std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
    const double levels = std::ldexp(1.0, bits) - 1;
    // One step for every axis: a non-uniform node scale would shear the normals in viewers.
    q.scale = extent > 0 ? extent / levels : 1.0;
    q.translation = b.lo;
    q.xyzw.resize(positions.size() * 4);
    q.min = {0xFFFF, 0xFFFF, 0xFFFF};
    for (std::size_t i = 0; i < positions.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
            const double t = std::round((positions[i][a] - b.lo[a]) / q.scale);
            const auto v = static_cast<std::uint16_t>(std::clamp(t, 0.0, levels));
            q.xyzw[4 * i + a] = v;
            q.min[a] = std::min(q.min[a], v);
            q.max[a] = std::max(q.max[a], v);
        }
        q.xyzw[4 * i + 3] = 0;
    }
    return q;
}

std::vector<std::uint8_t> encode_octahedral_normals(const std::vector<Vec3f>& normals, int bits, std::size_t& stride) {
    stride = bits <= 8 ? 4 : 8;
    std::vector<float> in(normals.size() * 4);
    for (std::size_t i = 0; i < normals.size(); ++i) {
        for (int a = 0; a < 3; ++a) in[4 * i + a] = normals[i][a];
        in[4 * i + 3] = 0;
    }
    std::vector<std::uint8_t> out(normals.size() * stride);
    if (!normals.empty()) meshopt_encodeFilterOct(out.data(), normals.size(), stride, bits, in.data());
    return out;
}

std::vector<std::uint8_t> meshopt_encode_attributes(const void* data, std::size_t count, std::size_t stride) {
    std::vector<std::uint8_t> out(meshopt_encodeVertexBufferBound(count, stride));
    out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), data, count, stride));
    return out;
}

std::vector<std::uint8_t> meshopt_encode_triangles(const std::vector<std::uint32_t>& indices,
                                                   std::size_t vertex_count) {
    std::vector<std::uint8_t> out(meshopt_encodeIndexBufferBound(indices.size(), vertex_count));
    out.resize(meshopt_encodeIndexBuffer(out.data(), out.size(), indices.data(), indices.size()));
    return out;
}

}  // namespace isokit
