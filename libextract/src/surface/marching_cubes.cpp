// Marching cubes (Lorensen & Cline 1987) on the topology of the trilinear interpolant: faces resolved
// by the asymptotic decider, the cell interior by a plane-sweep tunnel test (ambiguity.hpp), the
// triangles derived from the face contours (case_table.hpp). The sweep is organised as the passes of
// Flying Edges (Schroeder, Maynard & Geveci 2015, see edge_rows.hpp), each parallel over rows or
// z-slabs: (A) classify x-edges and trim rows, (B) count vertices and triangles per row, prefix
// sums, (C) place vertices and their gradient normals, (D) write triangles. Every output element has
// a place fixed by the prefix sums, so the bytes do not depend on the thread count or scheduling.
#include "isokit/surface/marching_cubes.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#ifdef __linux__
#include <sys/mman.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "case_table.hpp"
#include "cell_config.hpp"
#include "cube_topology.hpp"
#include "edge_rows.hpp"
#include "iso_classifier.hpp"
#include "isokit/error.hpp"
#include "isokit/uninitialized_buffer.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/surface/marching_cubes_slab.hpp"

namespace isokit {
namespace {

using namespace surface_detail;

// A vertex is kept at least this fraction of its edge away from both grid points. Together with
// "value == iso counts as inside" this is the documented perturbation: vertices of edges meeting at
// a grid point whose value equals the iso value stay distinct, and no triangle has zero area.
constexpr double kMinT = 1.0 / 256;

struct EdgeCornerTable {
    std::array<std::uint8_t, 12> a{}, b{};
    constexpr EdgeCornerTable() {
        for (int e = 0; e < 12; ++e) {
            const EdgeEnds ee = edge_ends(e);
            a[e] = std::uint8_t(ee.a);
            b[e] = std::uint8_t(ee.b);
        }
    }
};
constexpr EdgeCornerTable kEdgeCorners{};

// Sizes an output array. First-touch page faults are a large share of the run time on virtual
// machines (about 10 us per 4 KiB page here, far more under load: each is a trap to the host), so
// the array lives on huge pages, and the kernel populates its pages in one call
// (MADV_POPULATE_WRITE) before the value-initialising resize, which then only writes. Pages left
// at 4 KiB still trap on their first write, but populated they cost about half (2.65 MB on 4 KiB
// pages: 4.6 ms against 9.4 ms, measured). Where the kernel lacks the call (Linux < 5.14), all
// workers fault the pages in, one byte a page. Populating the reserved bytes early is fine: no
// object lives there. glibc serves a large block from a mapping of its own, the data 16 bytes
// after its start, and Linux places an anonymous mapping whose length is a multiple of 2 MiB on a
// 2 MiB boundary: so the capacity is chosen to make the mapping such a multiple (the spare end is
// never touched). glibc maps a block of its own only above a threshold that grows to the size of
// the largest block freed (up to 32 MiB): after a first run in the process (Python calls, a server)
// the arrays would come from the heap instead, whose pages glibc trims after every free and which
// come back on 4 KiB pages (Python torus: allocation 14 ms against 3 ms). So the capacity is at
// least 34 MiB of address space: always a mapping of its own, of which only the array's pages are
// ever touched (resident memory is unchanged). Where that does not hold (other allocators,
// kernels), the advice covers the huge pages inside the block, as it always did.
template <class V>
void allocate(V& v, std::size_t n) {
    using T = typename V::value_type;
    const std::size_t bytes = n * sizeof(T);
#ifdef __linux__
    constexpr std::size_t kHuge = kHugePage, kHeader = 16, kPage = 4096;
    constexpr int kMadvCollapse = 25;        // Linux >= 6.1 (MADV_COLLAPSE; older kernels refuse it)
    constexpr int kMadvPopulateWrite = 23;   // Linux >= 5.14
    constexpr std::size_t kOwnMapping = std::size_t(34) << 20;  // above glibc's largest mmap threshold
    const bool huge = worth_a_huge_page(bytes);
    if (huge) {
        const std::size_t reserved = std::max(bytes, kOwnMapping);
        v.reserve((((reserved + 2 * kHeader + kHuge - 1) & ~(kHuge - 1)) - 2 * kHeader) / sizeof(T));
    }
    else v.reserve(n);
    const std::uintptr_t data = reinterpret_cast<std::uintptr_t>(v.data());
    const bool whole = huge && data % kHuge == kHeader;  // its mapping starts on a boundary
    const std::uintptr_t begin = whole ? data - kHeader : (data + kHuge - 1) & ~(kHuge - 1);
    const std::uintptr_t limit = (data + v.capacity() * sizeof(T) + (whole ? kHuge - 1 : 0)) & ~(kHuge - 1);
    // The last huge page only where the array fills enough of it (worth_a_huge_page).
    std::uintptr_t end = (data + bytes) & ~(kHuge - 1);
    if (worth_a_huge_page(data + bytes - end)) end += kHuge;
    end = std::min(end, limit);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
    // malloc wrote the block's header before the advice, so the first 2 MiB would be populated
    // with 4 KiB pages. For arrays of a few huge pages, collapsing it into a huge page costs less.
    if (whole && bytes <= 4 * kHuge) madvise(reinterpret_cast<void*>(begin), kHuge, kMadvCollapse);
    const std::uintptr_t first = data & ~(kPage - 1), last = (data + bytes + kPage - 1) & ~(kPage - 1);
    const bool populated = bytes >= kPage && madvise(reinterpret_cast<void*>(first), last - first,
                                                     kMadvPopulateWrite) == 0;
#else
    v.reserve(n);
    const bool populated = false;
#endif
    constexpr std::size_t kChunk = std::size_t(1) << 20;
    if (!populated && bytes >= 2 * kChunk) {
        auto* raw = reinterpret_cast<unsigned char*>(v.data());
        constexpr std::size_t kStep = 4096;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, (bytes + kChunk - 1) / kChunk, 1), [&](const auto& r) {
            for (std::size_t c = r.begin(); c != r.end(); ++c)
                for (std::size_t b = c * kChunk; b < std::min(bytes, (c + 1) * kChunk); b += kStep) raw[b] = 0;
        });
    }
    v.resize(n);
}

// Index-grid output into the volume's world frame: positions, every normal array, and the winding
// (reversed under a flip so that front faces stay outside).
void to_world(const Volume& volume, std::vector<Vec3f>& positions, std::span<std::vector<Vec3f>> normals,
              std::vector<std::uint32_t>& indices) {
    positions_to_world(volume, positions);
    for (auto& n : normals) normals_to_world(volume, n);
    winding_to_world(volume, indices);
}

inline Vec3f unit_or_zero(const Vec3& g) { return to_float(normalized_or_zero(-1.0 * g)); }

// The rows a run owns, local z of the region: vertices of rows [lo, hi) and triangles of cell rows
// [0, hi). A slab's region starts one row below its own (lo = 1) so that the fallback normals of its
// first row see the triangles of the cell row below, and ends two rows above (hi = nz - 2): the row
// at hi gives the vertex numbers (and positions) the top cell row shares with the next slab.
struct OwnedRows {
    std::size_t lo = 0, hi = SIZE_MAX;
};

template <class T>
class Extractor {
public:
    // `view` covers the region only (its dims; the volume's strides); `at` is its first grid point.
    Extractor(const Volume& volume, const VolumeView<T>& view, const Dims& at, double iso,
              std::span<const GradientField* const> fields, OwnedRows own = {})
        : volume_(volume),
          view_(view),
          cls_(view, iso),
          fields_(fields),
          table_(case_table()),
          at_(at),
          nx_(view.dims[0]),
          ny_(view.dims[1]),
          nz_(view.dims[2]),
          rows_(),
          own_{own.lo, std::min(own.hi, nz_)} {
        allocate(rows_, ny_ * nz_);
        for (int cs = 0; cs < 256; ++cs)
            needs_values_[cs] =
                table_.ambiguous_face_count[cs] > 0 || table_.entries[table_.first_entry[cs]].cycle_count >= 2;
    }

    // With `count_only`, stops after the counts (st.vertices and st.triangles: what the owned rows hold).
    MultiNormalMesh run(int threads, MarchingCubesStats& st, bool count_only = false) {
        MultiNormalMesh mesh;
        Timer timer;
        // (A) x-edges of every row.
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ny_ * nz_, 64), [&](const auto& r) {
            for (std::size_t q = r.begin(); q != r.end(); ++q) scan_row(q % ny_, q / ny_);
        });
        // (B) counts per row, then their prefix sums.
        std::atomic<std::size_t> tunnels{0}, unresolved{0};
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ny_ * nz_, 16), [&](const auto& r) {
            TunnelCount local;
            std::vector<std::uint8_t> scratch(nx_);
            for (std::size_t q = r.begin(); q != r.end(); ++q) count_row(q % ny_, q / ny_, local, scratch);
            tunnels += local.tubes;
            unresolved += local.unresolved;
        });
        std::uint64_t nv = 0, nt = 0;
        for (EdgeRow& row : rows_) {
            row.first_vertex = nv;
            row.first_triangle = nt;
            nv += std::uint64_t(row.cx) + row.cy + row.cz + row.centres;
            nt += row.triangles;
        }
        if (nv > std::numeric_limits<std::uint32_t>::max())
            throw Error("marching cubes: the surface has " + std::to_string(nv) +
                        " vertices, more than 32-bit indices can address");
        st.classify_seconds = timer.seconds();
        st.tunnels = tunnels;
        st.unresolved_tunnels = unresolved;
        // Rows up to own_.hi are placed (their vertices close the cells below), cell rows below it
        // triangulated.
        const std::size_t placed = std::min(nz_, own_.hi + 1);
        const std::uint64_t nv_placed = placed < nz_ ? row(0, placed).first_vertex : nv;
        const std::uint64_t nt_placed = own_.hi < nz_ ? row(0, own_.hi).first_triangle : nt;
        st.vertices = std::size_t((own_.hi < nz_ ? row(0, own_.hi).first_vertex : nv) - row(0, own_.lo).first_vertex);
        st.triangles = std::size_t(nt_placed - row(0, own_.lo).first_triangle);
        if (count_only) return mesh;

        timer.reset();
        allocate(mesh.positions, nv_placed);
        mesh.normals.resize(fields_.size());
        for (auto& normals : mesh.normals) allocate(normals, nv_placed);
        allocate(mesh.indices, 3 * nt_placed);
        st.allocate_seconds = timer.seconds();

        // (C) vertices, in z-slabs; each slab sweeps along y holding the gradients of two columns.
        // Slabs are a work split only: the output does not depend on them.
        timer.reset();
        const std::size_t slab = std::max<std::size_t>(8, (nz_ + 4 * threads - 1) / (4 * std::size_t(threads)));
        const std::size_t nslabs = (placed + slab - 1) / slab;
        std::atomic<std::size_t> grad_points{0}, flagged{0}, cache_bytes{0};
        tbb::enumerable_thread_specific<std::pair<ColumnGradients, ColumnGradients>> columns(
            [&] { return std::pair(ColumnGradients(fields_.size()), ColumnGradients(fields_.size())); });
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nslabs, 1), [&](const auto& r) {
            auto& [cur, next] = columns.local();
            for (std::size_t s = r.begin(); s != r.end(); ++s) {
                const std::size_t k0 = s * slab, k1 = std::min(placed, (s + 1) * slab);
                std::size_t bad = 0, points = 0;
                prepare_column(cur, 0, k0, k1);
                for (std::size_t j = 0; j < ny_; ++j) {
                    if (j + 1 < ny_) prepare_column(next, j + 1, k0, k1);
                    for (std::size_t k = k0; k < k1; ++k)
                        bad += emit_vertices(j, k, cur, next, mesh, k >= own_.lo && k < own_.hi);
                    points += cur.g[0].size() * fields_.size();
                    std::swap(cur, next);
                }
                grad_points += points;
                flagged += bad;
            }
        });
        for (const auto& [a, b] : columns) cache_bytes += a.bytes() + b.bytes();
        st.normals_seconds = timer.seconds();
        st.gradient_points = grad_points;
        st.gradient_cache_bytes = cache_bytes;

        // (D) triangles (and the few interior vertices).
        timer.reset();
        std::atomic<std::size_t> centre_flagged{0};
        const std::size_t cell_rows = std::min(nz_ - 1, own_.hi);
        if (ny_ > 1 && nz_ > 1) {
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, (ny_ - 1) * cell_rows, 16), [&](const auto& r) {
                std::size_t bad = 0;
                std::vector<std::uint8_t> scratch(nx_);
                for (std::size_t q = r.begin(); q != r.end(); ++q)
                    bad += emit_triangles(q % (ny_ - 1), q / (ny_ - 1), mesh, scratch);
                centre_flagged += bad;
            });
        }
        st.interior_vertices = 0;
        for (std::size_t q = ny_ * own_.lo; q < ny_ * cell_rows; ++q) st.interior_vertices += rows_[q].centres;
        st.fallback_normals = flagged + centre_flagged;
        if (st.fallback_normals > 0)
            for (auto& normals : mesh.normals) area_weighted_fallback(mesh.positions, mesh.indices, normals);
        st.triangles_seconds = timer.seconds();
        return mesh;
    }

private:
    const T* row_ptr(std::size_t j, std::size_t k) const { return view_.data + j * view_.sy + k * view_.sz; }
    EdgeRow& row(std::size_t j, std::size_t k) { return rows_[j + ny_ * k]; }

    // (A) Where the row's x-edges cross, and its end values.
    void scan_row(std::size_t j, std::size_t k) {
        const T* p = row_ptr(j, k);
        EdgeRow& r = row(j, k);
        r.first_inside = cls_.inside(p[0]);
        r.last_inside = cls_.inside(p[nx_ - 1]);
        std::uint32_t n = 0;
        if (cls_.identity) {
            if (!cls_.none_inside) {
                const T thr = cls_.threshold;
                // Branch-free so that it vectorises: this loop reads the whole volume.
                for (std::size_t i = 0; i + 1 < nx_; ++i) n += std::uint32_t((p[i] >= thr) != (p[i + 1] >= thr));
            }
        } else {
            for (std::size_t i = 0; i + 1 < nx_; ++i) n += std::uint32_t(cls_.inside(p[i]) != cls_.inside(p[i + 1]));
        }
        r.cx = n;
        r.lo = 0;
        r.hi = -1;
        if (n == 0) return;
        std::size_t lo = 0, hi = nx_ - 2;
        while (cls_.inside(p[lo]) == cls_.inside(p[lo + 1])) ++lo;
        while (cls_.inside(p[hi]) == cls_.inside(p[hi + 1])) --hi;
        r.lo = std::int32_t(lo);
        r.hi = std::int32_t(hi);
    }

    std::uint32_t count_crossings(const T* a, const T* b, Span s) const {
        std::uint32_t n = 0;
        for (std::int64_t i = s.lo; i <= s.hi; ++i) n += std::uint32_t(cls_.inside(a[i]) != cls_.inside(b[i]));
        return n;
    }

    // Calls fn(i, case, f) for every cell (i, j, k) the surface crosses. f holds the corner values
    // minus iso, or is null when the case needs no values (no ambiguous face, no possible tunnel).
    // `scratch` (nx bytes, owned by the calling task) receives the inside bits of the four rows.
    template <class Fn>
    void for_cells(std::size_t j, std::size_t k, std::vector<std::uint8_t>& scratch, Fn&& fn) {
        const Span s = span_of({&row(j, k), &row(j + 1, k), &row(j, k + 1), &row(j + 1, k + 1)}, std::int64_t(nx_));
        if (s.lo >= s.hi) return;  // cells s.lo .. s.hi - 1
        const T* p[4] = {row_ptr(j, k), row_ptr(j + 1, k), row_ptr(j, k + 1), row_ptr(j + 1, k + 1)};
        // Bits 0, 2, 4, 6 of e[i]: the four rows at point i; a cell's case is e[i] | e[i + 1] << 1.
        std::uint8_t* e = scratch.data();
        if (cls_.identity) {
            const T thr = cls_.threshold;
            const bool none = cls_.none_inside;
            for (std::int64_t i = s.lo; i <= s.hi; ++i)
                e[i] = none ? 0
                            : std::uint8_t((p[0][i] >= thr) | ((p[1][i] >= thr) << 2) | ((p[2][i] >= thr) << 4) |
                                           ((p[3][i] >= thr) << 6));
        } else {
            for (std::int64_t i = s.lo; i <= s.hi; ++i)
                e[i] = std::uint8_t(cls_.inside(p[0][i]) | (cls_.inside(p[1][i]) << 2) | (cls_.inside(p[2][i]) << 4) |
                                    (cls_.inside(p[3][i]) << 6));
        }
        for (std::int64_t i = s.lo; i < s.hi; ++i) {
            const int cs = e[i] | (e[i + 1] << 1);
            if (cs == 0 || cs == 255) continue;
            if (!needs_values_[cs]) {
                fn(std::size_t(i), cs, static_cast<const double*>(nullptr));
                continue;
            }
            double f[8];
            for (int q = 0; q < 4; ++q) {
                f[2 * q] = cls_.f(p[q][i]);
                f[2 * q + 1] = cls_.f(p[q][i + 1]);
            }
            fn(std::size_t(i), cs, static_cast<const double*>(f));
        }
    }

    const CellTriangles& triangles_of(int cs, const double* f, int& tunnel) const {
        if (!f) {
            tunnel = 0;
            return table_.entries[table_.first_entry[cs]].disks;
        }
        return cell_triangles(table_, cs, f, tunnel);
    }

    struct TunnelCount {
        std::size_t tubes = 0, unresolved = 0;
    };

    // (B) Counts of row (j, k) and its cell row.
    void count_row(std::size_t j, std::size_t k, TunnelCount& tc, std::vector<std::uint8_t>& scratch) {
        EdgeRow& r = row(j, k);
        r.cy = j + 1 < ny_ ? count_crossings(row_ptr(j, k), row_ptr(j + 1, k), span_of({&r, &row(j + 1, k)}, nx_)) : 0;
        r.cz = k + 1 < nz_ ? count_crossings(row_ptr(j, k), row_ptr(j, k + 1), span_of({&r, &row(j, k + 1)}, nx_)) : 0;
        r.triangles = 0;
        r.centres = 0;
        if (j + 1 < ny_ && k + 1 < nz_) {
            for_cells(j, k, scratch, [&](std::size_t, int cs, const double* f) {
                int tunnel = 0;
                const CellTriangles& ct = triangles_of(cs, f, tunnel);
                r.triangles += ct.count;
                r.centres += ct.centres;
                tc.tubes += tunnel == 1;
                tc.unresolved += tunnel == 2;
            });
        }
    }

    // Gradients of one column of rows (j, k), k = k0 .. k1 of a slab, at the grid points that the
    // slab's vertices need (the ends of its crossed edges), computed on first use and kept in that
    // order; each row has a dense run of slots over the stretch where such points can lie, naming
    // the point's place. A look-up is an index, each point is computed once per slab, and the
    // arrays are reused from column to column (and slab to slab on a worker), so they stay in cache
    // and fault no fresh pages. Sweeping a slab column by column keeps the voxel rows the filter
    // reads (j +- M/2, k0 - M/2 .. k1 + M/2) in cache while they are used.
    struct ColumnGradients {
        static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
        explicit ColumnGradients(std::size_t fields) : g(fields) {}
        std::size_t j = 0, k0 = 0;         // the column and its first row
        std::vector<std::int64_t> lo;      // per row k - k0: first point of its run
        std::vector<std::size_t> first;    // per row: offset of point lo in `place`
        std::vector<std::uint32_t> place;  // per slot: index in g[f], kNone until computed
        std::vector<std::vector<Vec3>> g;  // per field, in the order computed
        std::size_t slot(std::size_t k, std::size_t i) const {
            return first[k - k0] + std::size_t(std::int64_t(i) - lo[k - k0]);
        }
        std::size_t bytes() const {
            return place.capacity() * sizeof(std::uint32_t) + g.size() * g[0].capacity() * sizeof(Vec3);
        }
    };

    // Sets `cg` up for column j of the slab of rows k0 .. k1 - 1: the ends of the x- and y-edges and
    // the upward z-edges of its rows, the tops of the y-edges of column j - 1, and row k1 (when
    // inside the volume) for the tops of the last z-edges.
    void prepare_column(ColumnGradients& cg, std::size_t j, std::size_t k0, std::size_t k1) {
        const std::size_t last = std::min(k1, nz_ - 1);
        cg.j = j;
        cg.k0 = k0;
        cg.lo.resize(last - k0 + 1);
        cg.first.resize(last - k0 + 1);
        std::size_t total = 0;
        std::int64_t col_lo = std::int64_t(nx_), col_hi = -1;
        for (std::size_t k = k0; k <= last; ++k) {
            const EdgeRow& r = row(j, k);
            std::int64_t lo = std::int64_t(nx_), hi = -1;
            auto add = [&](Span sp) {
                lo = std::min(lo, sp.lo);
                hi = std::max(hi, sp.hi);
            };
            if (k < k1) {
                if (r.cx) add({r.lo, std::int64_t(r.hi) + 1});
                if (r.cy) add(span_of({&r, &row(j + 1, k)}, nx_));
                if (j > 0 && row(j - 1, k).cy) add(span_of({&row(j - 1, k), &r}, nx_));
                if (r.cz) add(span_of({&r, &row(j, k + 1)}, nx_));
            }
            if (k > k0 && row(j, k - 1).cz) add(span_of({&row(j, k - 1), &r}, nx_));
            if (lo > hi) lo = 0, hi = -1;
            col_lo = std::min(col_lo, lo);
            col_hi = std::max(col_hi, hi);
            cg.lo[k - k0] = lo;
            cg.first[k - k0] = total;
            total += std::size_t(hi - lo + 1);
        }
        cg.place.assign(total, ColumnGradients::kNone);
        for (auto& g : cg.g) g.clear();
        // The column's points read voxel rows up to j + M/2, touched here for the first time in the
        // sweep: ask for them all at once (7 taps: M/2 = 3) rather than miss on each in turn.
        constexpr std::size_t kAhead = 3, kLine = 64 / sizeof(T);
        if (j + kAhead < ny_ && col_lo <= col_hi) {
            const std::size_t x0 = std::size_t(std::max<std::int64_t>(0, col_lo - std::int64_t(kAhead)));
            const std::size_t x1 = std::min(nx_ - 1, std::size_t(col_hi) + kAhead);
            for (std::size_t k = k0 >= kAhead ? k0 - kAhead : 0; k <= std::min(nz_ - 1, last + kAhead); ++k) {
                const T* p = row_ptr(j + kAhead, k);
                for (std::size_t x = x0; x <= x1; x += kLine) __builtin_prefetch(p + x);
                __builtin_prefetch(p + x1);
            }
        }
    }

    // Index in cg.g[f] of the gradients of grid point (i, cg.j, k), computed on first use.
    std::size_t gradient_slot(ColumnGradients& cg, std::size_t i, std::size_t k) {
        std::uint32_t& q = cg.place[cg.slot(k, i)];
        if (q == ColumnGradients::kNone) {
            q = std::uint32_t(cg.g[0].size());
            const std::uint32_t gi = std::uint32_t(at_[0] + i);
            for (std::size_t f = 0; f < fields_.size(); ++f) {
                Vec3 g;
                fields_[f]->at_points(&gi, 1, at_[1] + cg.j, at_[2] + k, &g);
                cg.g[f].push_back(g);
            }
        }
        return q;
    }

    // One vertex on the edge from grid point (i, j, k) along `axis`, whose ends have the gradients
    // of slot qa of plane pa and slot qb of plane pb; returns the number of fields whose gradient
    // vanished there.
    std::size_t vertex(MultiNormalMesh& mesh, std::uint64_t id, int axis, std::size_t i, std::size_t j, std::size_t k,
                       double fa, double fb, const ColumnGradients* pa, std::size_t qa, const ColumnGradients* pb,
                       std::size_t qb) {
        double t = fa / (fa - fb);
        t = std::isnan(t) ? 0.5 : std::clamp(t, kMinT, 1.0 - kMinT);
        const std::size_t idx[3] = {i + at_[0], j + at_[1], k + at_[2]};
        Vec3 pos;
        for (int a = 0; a < 3; ++a)
            pos[a] = volume_.origin[a] + (double(idx[a]) + (a == axis ? t : 0.0)) * volume_.spacing[a];
        mesh.positions[id] = to_float(pos);
        std::size_t bad = 0;
        if (!pa) return 0;  // a row another slab owns: its position only
        for (std::size_t f = 0; f < fields_.size(); ++f) {
            // The trilinear interpolant of the grid gradients, restricted to the edge, is linear.
            const Vec3 g = (1.0 - t) * pa->g[f][qa] + t * pb->g[f][qb];
            const Vec3f n = unit_or_zero(g);
            mesh.normals[f][id] = n;
            bad += n == Vec3f{0.f, 0.f, 0.f};
        }
        return bad;
    }

    // (C) The vertices row (j, k) owns, in the order of edge_rows.hpp; `cur` holds column j, `next`
    // column j + 1. Without `normals` (a row another slab owns) only the positions.
    std::size_t emit_vertices(std::size_t j, std::size_t k, ColumnGradients& cur, ColumnGradients& next,
                              MultiNormalMesh& mesh, bool normals) {
        EdgeRow& r = row(j, k);
        std::uint64_t id = r.first_vertex;
        std::size_t bad = 0;
        const T* p = row_ptr(j, k);
        // The vertex on the edge from (u, j, k) to grid point (ub, to.j, kb), with its ends' gradients.
        auto edge = [&](int axis, std::size_t u, double fa, double fb, ColumnGradients& to, std::size_t ub,
                        std::size_t kb) {
            if (!normals) return vertex(mesh, id++, axis, u, j, k, fa, fb, nullptr, 0, nullptr, 0);
            const std::size_t qa = gradient_slot(cur, u, k), qb = gradient_slot(to, ub, kb);
            return vertex(mesh, id++, axis, u, j, k, fa, fb, &cur, qa, &to, qb);
        };
        if (r.cx)
            for (std::int64_t i = r.lo; i <= r.hi; ++i)
                if (cls_.inside(p[i]) != cls_.inside(p[i + 1]))
                    bad += edge(0, std::size_t(i), cls_.f(p[i]), cls_.f(p[i + 1]), cur, std::size_t(i) + 1, k);
        auto across = [&](const T* q, Span s, int axis, ColumnGradients& to, std::size_t kb) {
            for (std::int64_t i = s.lo; i <= s.hi; ++i)
                if (cls_.inside(p[i]) != cls_.inside(q[i]))
                    bad += edge(axis, std::size_t(i), cls_.f(p[i]), cls_.f(q[i]), to, std::size_t(i), kb);
        };
        if (r.cy) across(row_ptr(j + 1, k), span_of({&r, &row(j + 1, k)}, nx_), 1, next, k);
        if (r.cz) across(row_ptr(j, k + 1), span_of({&r, &row(j, k + 1)}, nx_), 2, cur, k + 1);
        return bad;
    }

    // (D) Triangles of cell row (j, k), with the vertex numbers of its edges followed along x by
    // running counters (Flying Edges' trick: no per-edge index storage).
    std::size_t emit_triangles(std::size_t j, std::size_t k, MultiNormalMesh& mesh,
                               std::vector<std::uint8_t>& scratch) {
        const EdgeRow &r00 = row(j, k), &r10 = row(j + 1, k), &r01 = row(j, k + 1), &r11 = row(j + 1, k + 1);
        std::uint64_t x00 = r00.first_vertex, x10 = r10.first_vertex, x01 = r01.first_vertex, x11 = r11.first_vertex;
        std::uint64_t y0 = r00.y_base(), y1 = r01.y_base(), z0 = r00.z_base(), z1 = r10.z_base();
        std::uint64_t centre = r00.centre_base(), tri = r00.first_triangle;
        std::uint32_t* out = mesh.indices.data();
        std::size_t bad = 0;
        const bool normals = k >= own_.lo;
        for_cells(j, k, scratch, [&](std::size_t i, int cs, const double* f) {
            unsigned cr = 0;  // bit e: edge e crosses
            for (int e = 0; e < 12; ++e)
                cr |= unsigned(((cs >> kEdgeCorners.a[e]) ^ (cs >> kEdgeCorners.b[e])) & 1) << e;
            auto bit = [&](int e) { return std::uint64_t((cr >> e) & 1); };
            std::uint64_t id[16];
            id[0] = x00;
            id[1] = x10;
            id[2] = x01;
            id[3] = x11;
            id[4] = y0;
            id[5] = y0 + bit(4);
            id[6] = y1;
            id[7] = y1 + bit(6);
            id[8] = z0;
            id[9] = z0 + bit(8);
            id[10] = z1;
            id[11] = z1 + bit(10);
            int tunnel = 0;
            const CellTriangles& ct = triangles_of(cs, f, tunnel);
            for (int q = 0; q < ct.centres; ++q) {
                id[CellTriangles::kCentre + q] = centre;
                bad += centre_vertex(mesh, centre++, ct.centre_edges[q], id, normals);
            }
            for (int t = 0; t < ct.count; ++t) {
                std::uint32_t* o = out + 3 * tri++;
                o[0] = std::uint32_t(id[ct.tri[t][0]]);
                o[1] = std::uint32_t(id[ct.tri[t][1]]);
                o[2] = std::uint32_t(id[ct.tri[t][2]]);
            }
            (void)i;
            x00 += bit(0);
            x10 += bit(1);
            x01 += bit(2);
            x11 += bit(3);
            y0 += bit(4);
            y1 += bit(6);
            z0 += bit(8);
            z1 += bit(10);
        });
        return bad;
    }

    // An interior vertex (case_table.hpp) at the mean of its cycle's vertices; its normal from the
    // interpolated gradient there. Returns the number of fields whose gradient vanished.
    std::size_t centre_vertex(MultiNormalMesh& mesh, std::uint64_t id, std::uint16_t edges, const std::uint64_t* ids,
                              bool normals) {
        Vec3 sum{0, 0, 0};
        int count = 0;
        for (int e = 0; e < 12; ++e)
            if ((edges >> e) & 1) sum = sum + to_double(mesh.positions[ids[e]]), ++count;
        const Vec3 pos = (1.0 / count) * sum;
        mesh.positions[id] = to_float(pos);
        std::size_t bad = 0;
        if (!normals) return 0;
        for (std::size_t f = 0; f < fields_.size(); ++f) {
            const Vec3f n = unit_or_zero(fields_[f]->interpolate(pos));
            mesh.normals[f][id] = n;
            bad += n == Vec3f{0.f, 0.f, 0.f};
        }
        return bad;
    }

    // Where the gradient vanished, the area-weighted normal of the vertex's triangles (serial, in
    // triangle order: rare, and deterministic).
    static void area_weighted_fallback(const std::vector<Vec3f>& positions, const std::vector<std::uint32_t>& indices,
                                       std::vector<Vec3f>& normals) {
        std::vector<std::uint32_t> ids;
        for (std::size_t v = 0; v < normals.size(); ++v)
            if (normals[v] == Vec3f{0.f, 0.f, 0.f}) ids.push_back(std::uint32_t(v));
        if (ids.empty()) return;
        const std::vector<Vec3> acc = face_normal_sums(positions, indices, ids);
        for (std::size_t q = 0; q < ids.size(); ++q) {
            // unit_or_zero flips the sign (it expects a gradient); the face normal already points
            // toward lower values, so flip it first. A vertex with no usable face keeps +z.
            Vec3f n = unit_or_zero(-1.0 * acc[q]);
            if (n == Vec3f{0.f, 0.f, 0.f}) n = {0.f, 0.f, 1.f};
            normals[ids[q]] = n;
        }
    }

    const Volume& volume_;
    VolumeView<T> view_;
    IsoClassifier<T> cls_;
    std::span<const GradientField* const> fields_;
    const CaseTable& table_;
    Dims at_;
    std::size_t nx_, ny_, nz_;
    std::vector<EdgeRow> rows_;
    OwnedRows own_;
    std::array<bool, 256> needs_values_{};

public:
    // Where the owned rows' vertices and triangles start in the run's arrays.
    std::uint64_t owned_first_vertex() { return row(0, own_.lo).first_vertex; }
    std::uint64_t owned_first_triangle() { return row(0, own_.lo).first_triangle; }
};

}  // namespace

TriangleMesh MultiNormalMesh::mesh(std::size_t f) const {
    if (f >= normals.size())
        throw Error("marching cubes: normal field " + std::to_string(f) + " of " + std::to_string(normals.size()));
    return TriangleMesh{positions, normals[f], indices};
}

MultiNormalMesh marching_cubes_multi(const Volume& volume, double iso, std::span<const GradientField* const> fields,
                                     const MarchingCubesOptions& options, MarchingCubesStats* stats) {
    Timer total;
    if (!std::isfinite(iso)) throw Error("marching cubes: iso value " + std::to_string(iso) + " is not finite");
    if (options.threads < 0)
        throw Error("marching cubes: option 'threads' must be >= 0 (0: all cores), got " +
                    std::to_string(options.threads));
    if (fields.empty()) throw Error("marching cubes: no gradient field given");
    for (const GradientField* field : fields) {
        if (!field) throw Error("marching cubes: a gradient field is missing (null)");
        if (field->volume().dims != volume.dims)
            throw Error("marching cubes: the gradient field belongs to a volume of other dimensions");
    }
    if (volume.voxel_count() == 0) throw Error("marching cubes: " + volume.source + ": empty volume");
    Dims at{}, size{};
    for (int a = 0; a < 3; ++a) {
        const std::size_t end = std::min(options.region.end[a], volume.dims[a]);
        at[a] = options.region.begin[a];
        if (at[a] >= end || (end - at[a] < 2 && volume.dims[a] >= 2))
            throw Error("marching cubes: " + volume.source + ": the region's " + "xyz"[a] + " range " +
                        std::to_string(at[a]) + ":" + std::to_string(end) + " holds fewer than 2 of the " +
                        std::to_string(volume.dims[a]) + " grid points");
        size[a] = end - at[a];
    }
    MarchingCubesStats st;
    MultiNormalMesh mesh;
    mesh.normals.resize(fields.size());
    if (size[0] < 2 || size[1] < 2 || size[2] < 2) {
        // No cells, so no surface (and no vertices that no triangle would use).
        st.total_seconds = total.seconds();
        if (stats) *stats = st;
        return mesh;
    }
    const int cores = std::max(1, tbb::info::default_concurrency());
    const int threads = options.threads > 0 ? options.threads : cores;
    // More workers than cores would only oversubscribe (and make TBB print a warning); the work
    // split still follows `threads`, which the output does not depend on.
    tbb::task_arena arena(std::min(threads, cores));
    arena.execute([&] {
        visit(volume, [&](auto view) {
            using T = std::remove_cv_t<std::remove_pointer_t<decltype(view.data)>>;
            view.data += at[0] + view.sy * at[1] + view.sz * at[2];
            view.dims = size;
            Extractor<T> ex(volume, view, at, iso, fields);
            mesh = ex.run(threads, st);
        });
    });
    if (options.frame == Frame::world) to_world(volume, mesh.positions, mesh.normals, mesh.indices);
    st.vertices = mesh.vertex_count();
    st.triangles = mesh.triangle_count();
    st.total_seconds = total.seconds();
    if (stats) *stats = st;
    return mesh;
}

ZRange slab_planes(ZRange cells, std::size_t nz, int radius) {
    const std::size_t h = std::size_t(std::max(radius, 1));
    return {cells.begin > h ? cells.begin - h : 0, std::min(nz, cells.end + h + 1)};
}

namespace {

// The region of slab `cells` (one row below, two above its own; see OwnedRows) and its owned rows.
struct SlabRegion {
    ZRange planes;
    OwnedRows own;
};

SlabRegion slab_region(ZRange cells, std::size_t nz, const Volume& planes, std::size_t first_plane) {
    if (nz < 2 || cells.begin >= cells.end || cells.end > nz - 1)
        throw Error("marching cubes: slab of cell rows " + std::to_string(cells.begin) + ".." +
                    std::to_string(cells.end) + " does not fit a volume of " + std::to_string(nz) + " planes");
    SlabRegion r;
    r.planes = {cells.begin > 0 ? cells.begin - 1 : 0, std::min(nz, cells.end + 2)};
    if (r.planes.begin < first_plane || r.planes.end > first_plane + planes.dims[2])
        throw Error("marching cubes: the slab of cell rows " + std::to_string(cells.begin) + ".." +
                    std::to_string(cells.end) + " needs planes " + std::to_string(r.planes.begin) + ".." +
                    std::to_string(r.planes.end - 1) + ", the buffer holds " + std::to_string(first_plane) + ".." +
                    std::to_string(first_plane + planes.dims[2] - 1));
    r.own.lo = cells.begin - r.planes.begin;
    r.own.hi = cells.end == nz - 1 ? SIZE_MAX : cells.end - r.planes.begin;
    return r;
}

template <class F>
void run_slab(const Volume& planes, std::size_t first_plane, double iso, const SlabRegion& region,
              std::span<const GradientField* const> fields, int threads, F&& done) {
    const int cores = std::max(1, tbb::info::default_concurrency());
    const int workers = threads > 0 ? threads : cores;
    tbb::task_arena arena(std::min(workers, cores));
    arena.execute([&] {
        visit(planes, [&](auto view) {
            using T = std::remove_cv_t<std::remove_pointer_t<decltype(view.data)>>;
            view.data += view.sz * (region.planes.begin - first_plane);
            view.dims[2] = region.planes.size();
            Extractor<T> ex(planes, view, Dims{0, 0, region.planes.begin}, iso, fields, region.own);
            done(ex, workers);
        });
    });
}

}  // namespace

SlabCounts marching_cubes_slab_count(const Volume& planes, std::size_t first_plane, std::size_t nz, double iso,
                                     ZRange cells, int threads) {
    if (!std::isfinite(iso)) throw Error("marching cubes: iso value " + std::to_string(iso) + " is not finite");
    const SlabRegion region = slab_region(cells, nz, planes, first_plane);
    SlabCounts counts;
    if (planes.dims[0] < 2 || planes.dims[1] < 2) return counts;
    run_slab(planes, first_plane, iso, region, {}, threads, [&](auto& ex, int workers) {
        MarchingCubesStats st;
        ex.run(workers, st, true);
        counts = {st.vertices, st.triangles};
    });
    return counts;
}

TriangleMesh marching_cubes_slab(const GradientField& field, double iso, ZRange cells,
                                 const MarchingCubesOptions& options, MarchingCubesStats* stats) {
    Timer total;
    if (!std::isfinite(iso)) throw Error("marching cubes: iso value " + std::to_string(iso) + " is not finite");
    if (options.threads < 0)
        throw Error("marching cubes: option 'threads' must be >= 0 (0: all cores), got " +
                    std::to_string(options.threads));
    if (options.region.begin != Dims{0, 0, 0} || options.region.end != IndexRegion{}.end)
        throw Error("marching cubes: a slab extraction covers whole planes (no region)");
    const Volume& planes = field.volume();
    const SlabRegion region = slab_region(cells, field.total_planes(), planes, field.first_plane());
    MarchingCubesStats st;
    TriangleMesh mesh;
    if (planes.dims[0] >= 2 && planes.dims[1] >= 2) {
        const GradientField* fields[1] = {&field};
        run_slab(planes, field.first_plane(), iso, region, fields, options.threads, [&](auto& ex, int workers) {
            MultiNormalMesh m = ex.run(workers, st);
            // Keep the owned vertices and triangles; rows around them were placed for the seams only.
            // They are moved to the front of the arrays in place: a copy into new arrays would fault
            // fresh pages and hold the mesh twice.
            const std::uint64_t v0 = ex.owned_first_vertex(), t0 = ex.owned_first_triangle();
            auto keep = [](auto& v, std::uint64_t first, std::uint64_t count) {
                if (first > 0) std::copy(v.begin() + std::ptrdiff_t(first), v.begin() + std::ptrdiff_t(first + count), v.begin());
                v.resize(count);
            };
            keep(m.positions, v0, st.vertices);
            keep(m.normals[0], v0, st.vertices);
            keep(m.indices, 3 * t0, m.indices.size() - 3 * t0);
            if (v0 > 0)
                for (std::uint32_t& i : m.indices) i -= std::uint32_t(v0);
            mesh = TriangleMesh{std::move(m.positions), std::move(m.normals[0]), std::move(m.indices)};
        });
    }
    if (options.frame == Frame::world) to_world(planes, mesh.positions, std::span(&mesh.normals, 1), mesh.indices);
    st.vertices = mesh.vertex_count();
    st.triangles = mesh.triangle_count();
    st.total_seconds = total.seconds();
    if (stats) *stats = st;
    return mesh;
}

TriangleMesh marching_cubes(const Volume& volume, double iso, const GradientField& field,
                            const MarchingCubesOptions& options, MarchingCubesStats* stats) {
    const GradientField* fields[1] = {&field};
    MultiNormalMesh multi = marching_cubes_multi(volume, iso, fields, options, stats);
    return TriangleMesh{std::move(multi.positions), std::move(multi.normals[0]), std::move(multi.indices)};
}

}  // namespace isokit
