#include "isokit/render/point_spacing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "isokit/mesh.hpp"

namespace isokit::render {

double estimate_point_spacing(const std::vector<Vec3f>& positions) {
    const std::size_t n = positions.size();
    if (n < 2) return 0;
    const Bounds b = bounds_of(positions);
    const double diagonal = length(b.hi - b.lo);
    if (!(diagonal > 0)) return 0;
    // Points on a surface: about sqrt(n) of them across the box. Cells of that size hold a few
    // points each; the nearest neighbour is then almost always within one ring of cells.
    const double cell = diagonal / std::sqrt(static_cast<double>(n));
    auto key = [&](long x, long y, long z) {
        return (static_cast<std::uint64_t>(x & 0x1FFFFF) << 42) | (static_cast<std::uint64_t>(y & 0x1FFFFF) << 21) |
               static_cast<std::uint64_t>(z & 0x1FFFFF);
    };
    auto coord = [&](double v, double lo) { return static_cast<long>(std::floor((v - lo) / cell)); };
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3f& p = positions[i];
        grid[key(coord(p[0], b.lo[0]), coord(p[1], b.lo[1]), coord(p[2], b.lo[2]))].push_back(
            static_cast<std::uint32_t>(i));
    }
    const std::size_t samples = std::min<std::size_t>(n, 2048);
    std::vector<double> nearest;
    nearest.reserve(samples);
    for (std::size_t s = 0; s < samples; ++s) {
        const std::size_t i = s * n / samples;
        const Vec3 p = to_double(positions[i]);
        const long cx = coord(p[0], b.lo[0]), cy = coord(p[1], b.lo[1]), cz = coord(p[2], b.lo[2]);
        double best = std::numeric_limits<double>::infinity();
        // Grow the searched block of cells until it surely holds the nearest point: a point found
        // at distance d is beaten only by points within d, which lie inside ring ceil(d / cell).
        for (long ring = 1; ring <= 8; ++ring) {
            for (long dz = -ring; dz <= ring; ++dz)
                for (long dy = -ring; dy <= ring; ++dy)
                    for (long dx = -ring; dx <= ring; ++dx) {
                        if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) < ring && ring > 1)
                            continue;  // inner cells: seen already
                        const auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
                        if (it == grid.end()) continue;
                        for (std::uint32_t j : it->second) {
                            const double d = length(to_double(positions[j]) - p);
                            if (d > 0) best = std::min(best, d);
                        }
                    }
            if (best <= ring * cell) break;
        }
        if (std::isfinite(best)) nearest.push_back(best);
    }
    if (nearest.empty()) return 0;
    std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
    return nearest[nearest.size() / 2];
}

}  // namespace isokit::render
