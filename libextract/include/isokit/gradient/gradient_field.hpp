#pragma once
// The gradient of a volume under a chosen filter, computed only where it is asked for.
//
// There is never a full 3-vector copy of the volume: at_grid() computes the gradient of one grid
// point from the voxels around it (1-D convolution along each axis, or the 3x3x3 stencil), in
// physical units (each component divided by the spacing of its axis). Indices outside the volume
// are clamped to the border, so a border row sees its own value repeated (a one-sided estimate).
// GradientCache remembers grid points already computed, so each is computed once per cache.
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "isokit/gradient/filter.hpp"
#include "isokit/vec.hpp"
#include "isokit/volume.hpp"

namespace isokit {

class GradientField {
public:
    // Keeps a reference to the volume: it must outlive the field.
    GradientField(const Volume& volume, GradientFilter filter);

    // The field of a volume of `total_planes` z-planes of which `planes` holds planes first_plane ..
    // first_plane + planes.dims[2] - 1 (same nx, ny, spacing and origin as the whole volume): the
    // slab of a streamed extraction. Indices and positions stay those of the whole volume. Each point
    // asked for must have every plane the filter reaches held (or lie where the whole volume's edge
    // clamps it): then its gradient equals the whole volume's bit for bit.
    GradientField(const Volume& planes, GradientFilter filter, std::size_t first_plane, std::size_t total_planes);

    // Gradient of the values at grid point (i, j, k), in value units per physical unit.
    Vec3 at_grid(std::size_t i, std::size_t j, std::size_t k) const;

    // Gradients of the run of grid points (i0 .. i0 + count - 1, j, k) into three arrays (one per
    // component). Same values as at_grid; the loops run along x so that the compiler vectorises them.
    void at_row(std::size_t i0, std::size_t count, std::size_t j, std::size_t k, double* gx, double* gy,
                double* gz) const;

    // Gradients of the grid points (is[q], j, k), q < n, into out[q]: the same values as at_grid, for
    // the scattered points of one row a surface needs (one dispatch per row, not per point).
    void at_points(const std::uint32_t* is, std::size_t n, std::size_t j, std::size_t k, Vec3* out) const;

    // Trilinear interpolation of the grid gradients at a physical position (clamped to the grid).
    // Uncached: for random access. Hot loops use GradientCache.
    Vec3 interpolate(const Vec3& position) const;

    const Volume& volume() const { return *volume_; }
    std::size_t first_plane() const { return first_plane_; }
    std::size_t total_planes() const { return total_planes_; }
    const GradientFilter& filter() const { return filter_; }

private:
    struct Impl;  // the typed evaluator chosen once for the voxel type, and the folded taps
    const Volume* volume_;
    GradientFilter filter_;
    std::size_t first_plane_ = 0;
    std::size_t total_planes_ = 0;  // of the whole volume
    std::shared_ptr<const Impl> impl_;
};

// Remembers gradients of grid points, in bricks of 4x4x4 allocated on first use. Not thread-safe:
// each worker owns one (results do not depend on which worker computed a point).
class GradientCache {
public:
    // Bricks are kBrickEdge^3 grid points; each takes about kBrickBytes (gradients, flags, hash node).
    static constexpr std::size_t kBrickEdge = 4;
    static constexpr std::size_t kBrickBytes = 1600;

    explicit GradientCache(const GradientField& field);
    ~GradientCache();
    GradientCache(GradientCache&&) noexcept;

    Vec3 at_grid(std::size_t i, std::size_t j, std::size_t k);
    Vec3 interpolate(const Vec3& position);
    // Frees bricks lying wholly below slice z (for sweeps along z).
    void release_below(std::size_t z);
    std::size_t computed_points() const { return computed_; }
    std::size_t bytes() const;

private:
    struct Brick;
    const GradientField* field_;
    std::unordered_map<std::uint64_t, std::unique_ptr<Brick>> bricks_;
    // Extraction visits neighbouring points in turn, so most look-ups hit the brick of the last one.
    std::uint64_t last_key_ = ~std::uint64_t(0);
    Brick* last_brick_ = nullptr;
    std::size_t computed_ = 0;
};

}  // namespace isokit
