// Dividing cubes (Cline, Lorensen et al. 1988) with normals from an adjustable gradient filter.
//
// Work is split into slabs of kSlab cell layers along z, a partition that depends only on the
// volume, so the output (slab results concatenated in slab order) is the same for any number of
// threads. Within a crossed cell, subcells are found by recursive halving of the cell's n^3 index
// box: a trilinear function takes its extremes over a box at the box's corners, so a box whose 8
// corner values lie on one side of the iso value holds no crossed subcell and is skipped whole.
// That costs O(n^2 log n) corner evaluations per cell instead of n^3 and stores nothing beyond a
// small fixed stack. The same per-layer code serves streamed slabs (dividing_cubes_slab.hpp): it
// reads voxels through a window of planes and places points by the whole volume's indices.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include "isokit/error.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/surface/dividing_cubes.hpp"
#include "isokit/surface/dividing_cubes_slab.hpp"
#include "trilinear_cell.hpp"

namespace isokit {

namespace {

constexpr std::size_t kSlab = 8;  // cell layers per slab: two GradientCache bricks (4 points) deep
constexpr int kNewtonSteps = 6;
constexpr std::size_t kBytesPerPoint = 2 * sizeof(Vec3f);

bool inside(double value, double iso) { return value >= iso; }

bool straddles(const std::array<double, 8>& v, double iso) {
    const bool first = inside(v[0], iso);
    for (int c = 1; c < 8; ++c)
        if (inside(v[c], iso) != first) return true;
    return false;
}

template <class T>
void load_cell(const VolumeView<T>& view, std::size_t i, std::size_t j, std::size_t k, std::array<double, 8>& v) {
    for (int c = 0; c < 8; ++c) v[c] = view.value(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
}

struct Geometry {
    Dims cells{0, 0, 0};
    std::size_t first = 0;  // the volume's plane held as plane 0 of the voxels read (a window)
    std::size_t z0 = 0;     // cell layers [z0, z1) are worked on, in tasks of kSlab layers
    std::size_t z1 = 0;
    std::size_t slabs() const { return z1 > z0 ? (z1 - z0 + kSlab - 1) / kSlab : 0; }
    std::size_t z_begin(std::size_t s) const { return z0 + s * kSlab; }
    std::size_t z_end(std::size_t s) const { return std::min(z1, z0 + (s + 1) * kSlab); }
};

template <class T>
std::size_t count_crossed(const VolumeView<T>& view, const Geometry& g, std::size_t slab, double iso) {
    std::size_t count = 0;
    std::array<double, 8> v{};
    for (std::size_t k = g.z_begin(slab); k < g.z_end(slab); ++k)
        for (std::size_t j = 0; j < g.cells[1]; ++j)
            for (std::size_t i = 0; i < g.cells[0]; ++i) {
                load_cell(view, i, j, k - g.first, v);
                count += straddles(v, iso);
            }
    return count;
}

struct SlabResult {
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;
    std::size_t points = 0;  // counted (count pass) or placed
    std::size_t crossed = 0;  // count pass: crossed cells
    std::size_t peak_bricks = 0;  // count pass: the most bricks the task's gradient cache holds at once
    double moved_sum = 0, moved_max = 0;
};

// Replays the gradient cache's bricks for the count pass: which bricks the crossed cells of a task
// touch, dropped as GradientCache::release_below drops them (bricks wholly below the cell layer),
// so that `peak` is what the emit pass's cache will hold at most. Cells of layer k touch grid
// points k and k + 1, so only two brick layers are ever live.
class BrickTally {
public:
    explicit BrickTally(const Dims& cells)
        : bx_((cells[0] + 1 + kEdge - 1) / kEdge), by_((cells[1] + 1 + kEdge - 1) / kEdge) {
        for (auto& s : seen_) s.assign(bx_ * by_, 0);
    }
    void start_layer(std::size_t k) {
        for (int s = 0; s < 2; ++s)
            if (layer_[s] >= 0 && std::size_t(layer_[s]) < k / kEdge) clear(s);
    }
    void mark_cell(std::size_t i, std::size_t j, std::size_t k) {
        for (std::size_t dk = 0; dk < 2; ++dk) {
            const std::size_t bk = (k + dk) / kEdge;
            const int s = int(bk % 2);
            if (layer_[s] != std::int64_t(bk)) {
                clear(s);
                layer_[s] = std::int64_t(bk);
            }
            for (std::size_t dj = 0; dj < 2; ++dj)
                for (std::size_t di = 0; di < 2; ++di) {
                    std::uint8_t& b = seen_[s][(i + di) / kEdge + bx_ * ((j + dj) / kEdge)];
                    count_[s] += b == 0;
                    b = 1;
                }
        }
    }
    void end_layer() { peak = std::max(peak, count_[0] + count_[1]); }
    std::size_t peak = 0;

private:
    static constexpr std::size_t kEdge = GradientCache::kBrickEdge;
    void clear(int s) {
        if (count_[s] > 0) std::fill(seen_[s].begin(), seen_[s].end(), std::uint8_t(0));
        count_[s] = 0;
        layer_[s] = -1;
    }
    std::size_t bx_, by_;
    std::array<std::vector<std::uint8_t>, 2> seen_;
    std::array<std::int64_t, 2> layer_{-1, -1};
    std::array<std::size_t, 2> count_{0, 0};
};

// Unit normal -g/|g| of the filter gradient; where that is zero (a flat spot of the filtered
// field), the trilinear function's own gradient; where that vanishes too (a saddle), the direction
// from the cell's inside corners to its outside ones, which is never zero for a crossed cell
// unless they balance exactly.
Vec3 outward_normal(const detail::TrilinearCell& cell, double u, double v, double w, double iso) {
    auto unit = [](const Vec3& g, Vec3& out) {
        out = normalized_or_zero(-1.0 * g);
        return out != Vec3{0, 0, 0};
    };
    Vec3 n{};
    if (unit(cell.interpolated_gradient(u, v, w), n)) return n;
    if (unit(cell.derivative(u, v, w), n)) return n;
    Vec3 toward_inside{0, 0, 0};
    for (int c = 0; c < 8; ++c) {
        const Vec3 corner{static_cast<double>(c & 1) * cell.spacing[0],
                          static_cast<double>((c >> 1) & 1) * cell.spacing[1],
                          static_cast<double>((c >> 2) & 1) * cell.spacing[2]};
        toward_inside = toward_inside + (inside(cell.value[c], iso) ? 1.0 : -1.0) * corner;
    }
    if (unit(toward_inside, n)) return n;
    return {0, 0, 1};
}

// Newton steps x <- x - (F(x) - iso) grad F / |grad F|^2 on the cell's trilinear function F,
// confined to the subcell box [lo, hi] (local coordinates), so every point stays in the subcell
// that produced it. Confinement is an active set: an axis whose step would push the point out
// through a face it already lies on is frozen and the Newton step is recomputed over the other
// axes, so a point whose subcell the surface only clips at a corner slides along the face to the
// crossing instead of sticking where the gradient line leaves the box.
Vec3 project_onto_surface(const detail::TrilinearCell& cell, Vec3 uvw, const Vec3& lo, const Vec3& hi, double iso) {
    for (int step = 0; step < kNewtonSteps; ++step) {
        const double f = cell.at(uvw[0], uvw[1], uvw[2]) - iso;
        if (f == 0) break;
        Vec3 d = cell.derivative(uvw[0], uvw[1], uvw[2]);
        bool frozen[3] = {false, false, false};
        Vec3 delta{0, 0, 0};
        for (int pass = 0; pass < 3; ++pass) {
            const double dd = dot(d, d);
            if (!(dd > 0) || !std::isfinite(dd)) return uvw;
            bool changed = false;
            for (int a = 0; a < 3; ++a) {
                delta[a] = -f * d[a] / dd / cell.spacing[a];
                if (!frozen[a] && ((uvw[a] <= lo[a] && delta[a] < 0) || (uvw[a] >= hi[a] && delta[a] > 0))) {
                    frozen[a] = true;
                    d[a] = 0;
                    changed = true;
                }
            }
            if (!changed) break;
        }
        double change = 0;
        for (int a = 0; a < 3; ++a) {
            const double next = frozen[a] ? uvw[a] : std::clamp(uvw[a] + delta[a], lo[a], hi[a]);
            change += std::abs(next - uvw[a]);
            uvw[a] = next;
        }
        if (change < 1e-12) break;
    }
    return uvw;
}

// Calls `found(box)` for every crossed subcell of a crossed cell, in a fixed order (lower halves
// first), from the cell's values alone.
struct SubBox {
    int lo[3], hi[3];  // subcell index range [lo, hi) per axis
};
template <class Found>
void crossed_subcells(const detail::TrilinearCell& cell, int n, double iso, Found&& found) {
    const double inv_n = 1.0 / n;
    // Halving the longest side: depth <= 3 * ceil(log2 n) + 1, each level leaves one box pending.
    std::array<SubBox, 64> stack{};
    std::size_t top = 0;
    stack[top++] = SubBox{{0, 0, 0}, {n, n, n}};
    while (top > 0) {
        const SubBox b = stack[--top];
        std::array<double, 8> corner{};
        for (int c = 0; c < 8; ++c)
            corner[c] = cell.at(((c & 1) ? b.hi[0] : b.lo[0]) * inv_n, ((c & 2) ? b.hi[1] : b.lo[1]) * inv_n,
                                ((c & 4) ? b.hi[2] : b.lo[2]) * inv_n);
        if (!straddles(corner, iso)) continue;
        int axis = 0;
        for (int a = 1; a < 3; ++a)
            if (b.hi[a] - b.lo[a] > b.hi[axis] - b.lo[axis]) axis = a;
        if (b.hi[axis] - b.lo[axis] > 1) {
            const int mid = (b.lo[axis] + b.hi[axis]) / 2;
            SubBox lower = b, upper = b;
            lower.hi[axis] = mid;
            upper.lo[axis] = mid;
            stack[top++] = upper;  // lower half is popped first: a fixed, thread-free order
            stack[top++] = lower;
            continue;
        }
        found(b);
    }
}

// Task `slab` of g: its points (kPlace) or only their number (the count pass of streaming).
template <bool kPlace, class T>
void run_slab(const VolumeView<T>& view, const Volume& volume, const GradientField* field, const Geometry& g,
              std::size_t slab, double iso, int n, bool project, SlabResult& out) {
    std::optional<GradientCache> cache;
    std::optional<BrickTally> tally;
    if (kPlace) cache.emplace(*field);
    else tally.emplace(g.cells);
    detail::TrilinearCell cell;
    cell.spacing = volume.spacing;
    const double inv_n = 1.0 / n;

    for (std::size_t k = g.z_begin(slab); k < g.z_end(slab); ++k) {
        if (kPlace) cache->release_below(k);
        else tally->start_layer(k);
        for (std::size_t j = 0; j < g.cells[1]; ++j)
            for (std::size_t i = 0; i < g.cells[0]; ++i) {
                load_cell(view, i, j, k - g.first, cell.value);
                if (!straddles(cell.value, iso)) continue;
                if (!kPlace) {
                    ++out.crossed;
                    crossed_subcells(cell, n, iso, [&](const SubBox&) { ++out.points; });
                    tally->mark_cell(i, j, k);
                    continue;
                }
                for (int c = 0; c < 8; ++c)
                    cell.gradient[c] = cache->at_grid(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
                crossed_subcells(cell, n, iso, [&](const SubBox& b) {
                    // A crossed subcell: one point at its centre.
                    const Vec3 centre{(b.lo[0] + 0.5) * inv_n, (b.lo[1] + 0.5) * inv_n, (b.lo[2] + 0.5) * inv_n};
                    Vec3 uvw = centre;
                    if (project) {
                        const Vec3 lo{b.lo[0] * inv_n, b.lo[1] * inv_n, b.lo[2] * inv_n};
                        const Vec3 hi{b.hi[0] * inv_n, b.hi[1] * inv_n, b.hi[2] * inv_n};
                        uvw = project_onto_surface(cell, centre, lo, hi, iso);
                        Vec3 moved{};
                        for (int a = 0; a < 3; ++a) moved[a] = (uvw[a] - centre[a]) * cell.spacing[a];
                        const double m = length(moved);
                        out.moved_sum += m;
                        out.moved_max = std::max(out.moved_max, m);
                    }
                    const Vec3 p = volume.position(static_cast<double>(i) + uvw[0], static_cast<double>(j) + uvw[1],
                                                   static_cast<double>(k) + uvw[2]);
                    out.positions.push_back(to_float(p));
                    out.normals.push_back(to_float(outward_normal(cell, uvw[0], uvw[1], uvw[2], iso)));
                    ++out.points;
                });
            }
        if (!kPlace) tally->end_layer();
    }
    if (!kPlace) out.peak_bricks = tally->peak;
}

// The tasks' results in task order as one cloud (each freed as it is copied).
PointCloud concatenate(std::vector<SlabResult>& parts, double spacing) {
    PointCloud cloud;
    cloud.spacing = spacing;
    std::size_t total = 0;
    for (const SlabResult& p : parts) total += p.positions.size();
    cloud.positions.reserve(total);
    cloud.normals.reserve(total);
    for (SlabResult& p : parts) {
        cloud.positions.insert(cloud.positions.end(), p.positions.begin(), p.positions.end());
        cloud.normals.insert(cloud.normals.end(), p.normals.begin(), p.normals.end());
        p = SlabResult{};  // free as we go
    }
    return cloud;
}

template <class F>
void in_arena(int threads, F&& f) {
    if (threads > 0) tbb::task_arena(threads).execute(f);
    else f();
}

std::size_t saturating_mul(std::size_t a, std::size_t b) {
    if (a != 0 && b > std::numeric_limits<std::size_t>::max() / a) return std::numeric_limits<std::size_t>::max();
    return a * b;
}

}  // namespace

double dividing_cubes_point_spacing(const Volume& volume, int subdivisions) {
    return std::max({volume.spacing[0], volume.spacing[1], volume.spacing[2]}) / subdivisions;
}

PointCloud dividing_cubes(const Volume& volume, double iso, const GradientField& field,
                          const DividingCubesOptions& options, DividingCubesStats* stats) {
    const Timer timer;
    const std::string what = volume.source.empty() ? std::string("volume") : volume.source;
    if (!std::isfinite(iso)) throw Error("dividing cubes on " + what + ": iso value must be finite");
    if (field.volume().dims != volume.dims)
        throw Error("dividing cubes on " + what + ": the gradient field belongs to a volume of other dimensions");
    check_finite(volume, what);
    const int n = dividing_cubes_subdivisions(volume, options);

    Geometry g;
    for (int a = 0; a < 3; ++a) g.cells[a] = volume.dims[a] > 0 ? volume.dims[a] - 1 : 0;
    const bool any_cells = g.cells[0] > 0 && g.cells[1] > 0 && g.cells[2] > 0;
    g.z1 = any_cells ? g.cells[2] : 0;

    std::vector<std::size_t> crossed(g.slabs(), 0);
    std::vector<SlabResult> parts(g.slabs());
    std::size_t total_crossed = 0, estimate = 0;

    in_arena(options.threads, [&] {
        visit(volume, [&](auto view) {
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g.slabs(), 1),
                              [&](const tbb::blocked_range<std::size_t>& r) {
                                  for (std::size_t s = r.begin(); s != r.end(); ++s)
                                      crossed[s] = count_crossed(view, g, s, iso);
                              });
            for (std::size_t c : crossed) total_crossed += c;
            // A plane crosses on average (|n_x| + |n_y| + |n_z|) / h^2 cells of edge h per unit area,
            // so n^2 times as many subcells of edge h / n: about n^2 points per crossed cell.
            estimate = saturating_mul(total_crossed, static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
            // Peak: the per-slab parts and the concatenated cloud exist together for a moment.
            const std::size_t limit = options.max_bytes ? options.max_bytes : physical_memory_bytes();
            if (estimate > limit / (2 * kBytesPerPoint)) {
                std::ostringstream m;
                m << "dividing cubes on " << what << ": about " << estimate << " points (" << total_crossed
                  << " crossed cells, " << n << "^2 points each) need about "
                  << static_cast<double>(saturating_mul(estimate, 2 * kBytesPerPoint)) / (1 << 20)
                  << " MiB, more than the limit of " << static_cast<double>(limit) / (1 << 20)
                  << " MiB; ask for a coarser point spacing";
                throw Error(m.str());
            }
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g.slabs(), 1),
                              [&](const tbb::blocked_range<std::size_t>& r) {
                                  for (std::size_t s = r.begin(); s != r.end(); ++s) {
                                      parts[s].positions.reserve(crossed[s] * n * n);
                                      parts[s].normals.reserve(crossed[s] * n * n);
                                      run_slab<true>(view, volume, &field, g, s, iso, n, options.project, parts[s]);
                                  }
                              });
        });
    });

    double moved_sum = 0, moved_max = 0;
    for (const SlabResult& p : parts) {
        moved_sum += p.moved_sum;
        moved_max = std::max(moved_max, p.moved_max);
    }
    PointCloud cloud = concatenate(parts, dividing_cubes_point_spacing(volume, n));
    const std::size_t total = cloud.size();
    if (options.frame == Frame::world) to_world(volume, cloud);
    if (stats) {
        stats->subdivisions = n;
        stats->crossed_cells = total_crossed;
        stats->estimated_points = estimate;
        stats->seconds = timer.seconds();
        stats->mean_projection = options.project && total ? moved_sum / static_cast<double>(total) : 0;
        stats->max_projection = options.project ? moved_max : 0;
    }
    return cloud;
}

namespace {

// The cell layers of `cells` that a volume of nz planes has ([0, nz - 1)), as tasks over a window
// whose plane 0 is plane `first`.
Geometry slab_geometry(const Volume& planes, std::size_t first, std::size_t nz, ZRange cells, const char* what) {
    Geometry g;
    g.cells = {planes.dims[0] > 0 ? planes.dims[0] - 1 : 0, planes.dims[1] > 0 ? planes.dims[1] - 1 : 0,
               nz > 0 ? nz - 1 : 0};
    g.first = first;
    g.z0 = std::min(cells.begin, g.cells[2]);
    g.z1 = std::min(cells.end, g.cells[2]);
    if (g.cells[0] == 0 || g.cells[1] == 0) g.z1 = g.z0;
    if (g.z1 > g.z0 && (first > g.z0 || first + planes.dims[2] < g.z1 + 1))
        throw Error(std::string("dividing cubes: ") + what + " of cell layers " + std::to_string(g.z0) + ".." +
                    std::to_string(g.z1 - 1) + " needs planes " + std::to_string(g.z0) + ".." + std::to_string(g.z1) +
                    ", the buffer holds " + std::to_string(first) + ".." + std::to_string(first + planes.dims[2] - 1));
    return g;
}

}  // namespace

PointSlabCounts dividing_cubes_slab_count(const Volume& planes, std::size_t first_plane, std::size_t nz, double iso,
                                          ZRange cells, int subdivisions, int threads) {
    if (!std::isfinite(iso)) throw Error("dividing cubes: iso value " + std::to_string(iso) + " is not finite");
    if (subdivisions < 1) throw Error("dividing cubes: subdivisions must be >= 1");
    const Geometry g = slab_geometry(planes, first_plane, nz, cells, "the count");
    std::vector<SlabResult> parts(g.slabs());
    in_arena(threads, [&] {
        visit(planes, [&](auto view) {
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g.slabs(), 1),
                              [&](const tbb::blocked_range<std::size_t>& r) {
                                  for (std::size_t s = r.begin(); s != r.end(); ++s)
                                      run_slab<false>(view, planes, nullptr, g, s, iso, subdivisions, false, parts[s]);
                              });
        });
    });
    PointSlabCounts counts;
    for (std::size_t s = 0; s < parts.size(); ++s) {
        counts.points += parts[s].points;
        counts.crossed_cells += parts[s].crossed;
        counts.task_bricks_most = std::max<std::uint64_t>(counts.task_bricks_most, parts[s].peak_bricks);
        counts.task_bricks_sum += parts[s].peak_bricks;
    }
    return counts;
}

PointCloud dividing_cubes_slab(const GradientField& field, double iso, ZRange cells, int subdivisions,
                               const DividingCubesOptions& options) {
    if (!std::isfinite(iso)) throw Error("dividing cubes: iso value " + std::to_string(iso) + " is not finite");
    if (subdivisions < 1) throw Error("dividing cubes: subdivisions must be >= 1");
    const Volume& planes = field.volume();
    const Geometry g = slab_geometry(planes, field.first_plane(), field.total_planes(), cells, "the slab");
    std::vector<SlabResult> parts(g.slabs());
    in_arena(options.threads, [&] {
        visit(planes, [&](auto view) {
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g.slabs(), 1),
                              [&](const tbb::blocked_range<std::size_t>& r) {
                                  for (std::size_t s = r.begin(); s != r.end(); ++s)
                                      run_slab<true>(view, planes, &field, g, s, iso, subdivisions, options.project,
                                                     parts[s]);
                              });
        });
    });
    PointCloud cloud = concatenate(parts, dividing_cubes_point_spacing(planes, subdivisions));
    if (options.frame == Frame::world) to_world(planes, cloud);
    return cloud;
}

}  // namespace isokit
