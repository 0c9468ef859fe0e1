#include "geometry_view.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

#include "isokit/error.hpp"

namespace isokit {

GeometryView view_of(const TriangleMesh& mesh) { return {&mesh.positions, &mesh.normals, &mesh.indices}; }

GeometryView view_of(const PointCloud& points) { return {&points.positions, &points.normals, nullptr}; }

void check_vertex_limit(const std::string& path, std::uint64_t vertex_count) {
    if (vertex_count > 0xFFFFFFFFull)
        throw Error(path + ": " + std::to_string(vertex_count) +
                    " vertices are more than u32 indices can address (at most 4294967295); refusing to write");
}

void check_glb_size(const std::string& path, std::uint64_t total_bytes) {
    if (total_bytes > glb_max_bytes)
        throw Error(path + ": the GLB would be " + std::to_string(total_bytes) +
                    " bytes, beyond the format's 2 GiB limit (2147483647 bytes); write .gltf + .bin or use "
                    "Draco or meshopt compression");
}

namespace {

// True when every float of the block is finite: x - x is 0 for finite x and NaN for NaN and Inf,
// summed in independent lanes so the sweep vectorises. The caller rescans for the message.
bool all_finite(const float* f, std::size_t n) {
    constexpr std::size_t kLanes = 16;
    float flag[kLanes] = {};
    std::size_t i = 0;
    for (; i + kLanes <= n; i += kLanes)
        for (std::size_t l = 0; l < kLanes; ++l) flag[l] += f[i + l] - f[i + l];
    for (std::size_t l = 0; i < n; ++i, ++l) flag[l] += f[i] - f[i];
    bool ok = true;
    for (float x : flag) ok = ok && x == 0;
    return ok;
}

// The first offending vertex or index, with the message users see; only reached once the fast
// parallel sweep has found something wrong.
[[noreturn]] void throw_first_bad(const std::string& path, const GeometryView& g) {
    const auto& p = *g.positions;
    const auto& n = *g.normals;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int a = 0; a < 3; ++a)
            if (!std::isfinite(p[i][a]) || !std::isfinite(n[i][a]))
                throw Error(path + ": vertex " + std::to_string(i) + " has a non-finite position or normal");
    const std::vector<std::uint32_t> none;
    const auto& idx = g.indices ? *g.indices : none;
    for (std::size_t i = 0; i < idx.size(); ++i)
        if (idx[i] >= p.size())
            throw Error(path + ": index " + std::to_string(i) + " is " + std::to_string(idx[i]) +
                        ", but there are only " + std::to_string(p.size()) + " vertices");
    throw Error(path + ": invalid geometry");
}

}  // namespace

void check_geometry(const std::string& path, const GeometryView& g) {
    const auto& p = *g.positions;
    const auto& n = *g.normals;
    check_vertex_limit(path, p.size());
    if (n.size() != p.size())
        throw Error(path + ": " + std::to_string(p.size()) + " positions but " + std::to_string(n.size()) +
                    " normals; every vertex needs one normal");
    if (g.indices && g.indices->size() % 3 != 0)
        throw Error(path + ": " + std::to_string(g.indices->size()) + " indices is not a whole number of triangles");
    // One parallel sweep over the arrays (they are about to be written, so this is the pass that
    // brings them into cache); the order of blocks does not matter for a yes/no answer.
    constexpr std::size_t kBlock = std::size_t(1) << 16;
    const std::size_t floats = 3 * p.size(), nidx = g.indices ? g.indices->size() : 0;
    const std::size_t vblocks = (floats + kBlock - 1) / kBlock, iblocks = (nidx + kBlock - 1) / kBlock;
    const auto* pf = reinterpret_cast<const float*>(p.data());
    const auto* nf = reinterpret_cast<const float*>(n.data());
    const std::uint32_t* idx = g.indices ? g.indices->data() : nullptr;
    const std::uint32_t count = static_cast<std::uint32_t>(p.size());
    const bool ok = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, vblocks + iblocks), true,
        [&](const tbb::blocked_range<std::size_t>& r, bool acc) {
            for (std::size_t b = r.begin(); acc && b != r.end(); ++b) {
                if (b < vblocks) {
                    const std::size_t at = b * kBlock, len = std::min(floats, at + kBlock) - at;
                    acc = all_finite(pf + at, len) && all_finite(nf + at, len);
                } else {
                    const std::size_t at = (b - vblocks) * kBlock, end = std::min(nidx, at + kBlock);
                    std::uint32_t top = 0;
                    for (std::size_t i = at; i < end; ++i) top = idx[i] > top ? idx[i] : top;
                    acc = top < count;
                }
            }
            return acc;
        },
        [](bool a, bool b) { return a && b; });
    if (!ok) throw_first_bad(path, g);
}

}  // namespace isokit
