#include "isokit/surface/triangle_cells.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isokit {

Dims triangle_cell(const Volume& volume, const TriangleMesh& mesh, std::size_t t) {
    Dims cell{0, 0, 0};
    for (int a = 0; a < 3; ++a) {
        double sum = 0;
        for (int c = 0; c < 3; ++c) sum += mesh.positions[mesh.indices[3 * t + c]][a];
        const double index = (sum / 3 - volume.origin[a]) / volume.spacing[a];
        // A volume of n voxels along an axis has n - 1 cells (a flat axis of 1 voxel has none: 0).
        const double last = volume.dims[a] >= 2 ? static_cast<double>(volume.dims[a] - 2) : 0.0;
        cell[a] = static_cast<std::size_t>(std::clamp(std::floor(index), 0.0, last));
    }
    return cell;
}

TriangleMesh keep_masked_cells(const TriangleMesh& mesh, const Volume& volume, const Volume& mask) {
    if (mask.dims != volume.dims) {
        std::ostringstream m;
        m << "mask: dimensions " << mask.dims[0] << " x " << mask.dims[1] << " x " << mask.dims[2]
          << " differ from the volume's " << volume.dims[0] << " x " << volume.dims[1] << " x " << volume.dims[2];
        throw Error(m.str());
    }
    constexpr std::uint32_t unused = ~std::uint32_t(0);
    std::vector<std::uint32_t> remap(mesh.vertex_count(), unused);
    std::vector<std::uint32_t> kept;
    kept.reserve(mesh.indices.size());
    visit(mask, [&](auto view) {
        for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
            const Dims c = triangle_cell(volume, mesh, t);
            const auto upper = [&](int a) { return std::min(c[a] + 1, volume.dims[a] - 1); };
            if (view.raw(upper(0), upper(1), upper(2)) == 0) continue;
            for (int k = 0; k < 3; ++k) kept.push_back(mesh.indices[3 * t + k]);
        }
    });
    for (std::uint32_t v : kept) remap[v] = 0;
    TriangleMesh out;
    for (std::size_t v = 0; v < remap.size(); ++v) {
        if (remap[v] == unused) continue;
        remap[v] = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(mesh.positions[v]);
        if (v < mesh.normals.size()) out.normals.push_back(mesh.normals[v]);
    }
    out.indices.reserve(kept.size());
    for (std::uint32_t v : kept) out.indices.push_back(remap[v]);
    return out;
}

std::vector<float> cell_value_spread(const TriangleMesh& mesh, const Volume& volume) {
    // Each triangle's spread goes straight into its vertices, in parallel: a maximum does not
    // depend on the order it is taken in, so the result is the same for any thread count.
    std::vector<float> spread(mesh.vertex_count(), 0.0f);
    visit(volume, [&](auto view) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangle_count(), 4096), [&](const auto& range) {
            for (std::size_t t = range.begin(); t != range.end(); ++t) {
                const Dims c = triangle_cell(volume, mesh, t);
                double lo = view.value(c[0], c[1], c[2]), hi = lo;
                for (int corner = 1; corner < 8; ++corner) {
                    const std::size_t i = std::min(c[0] + (corner & 1), volume.dims[0] - 1);
                    const std::size_t j = std::min(c[1] + ((corner >> 1) & 1), volume.dims[1] - 1);
                    const std::size_t k = std::min(c[2] + ((corner >> 2) & 1), volume.dims[2] - 1);
                    const double value = view.value(i, j, k);
                    lo = std::min(lo, value);
                    hi = std::max(hi, value);
                }
                const float s = static_cast<float>(hi - lo);
                for (int q = 0; q < 3; ++q) {
                    std::atomic_ref<float> slot(spread[mesh.indices[3 * t + q]]);
                    float old = slot.load(std::memory_order_relaxed);
                    while (s > old && !slot.compare_exchange_weak(old, s, std::memory_order_relaxed)) {}
                }
            }
        });
    });
    return spread;
}

}  // namespace isokit
