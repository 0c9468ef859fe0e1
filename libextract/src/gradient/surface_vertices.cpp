#include "isokit/gradient/surface_vertices.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cstdint>

namespace isokit {

namespace {

// Which voxels are at or above iso, one bit each, rows along x padded to whole 64-bit words: the
// crossings of every grid edge are then the bits where a row differs from its neighbour along the
// edge's axis, counted and found a word at a time (1/32 of a float volume's memory, one read of it).
struct InsideMask {
    Dims dims;
    std::size_t words = 0;  // per row
    std::vector<std::uint64_t> bits;
    const std::uint64_t* row(std::size_t j, std::size_t k) const { return &bits[(k * dims[1] + j) * words]; }
};

template <class T>
InsideMask inside_mask(const VolumeView<T>& v, double iso) {
    InsideMask m;
    m.dims = v.dims;
    m.words = (v.dims[0] + 63) / 64;
    m.bits.resize(m.words * v.dims[1] * v.dims[2]);  // every word is written below
    tbb::parallel_for(std::size_t(0), v.dims[2], [&](std::size_t k) {
        for (std::size_t j = 0; j < v.dims[1]; ++j) {
            const T* in = v.data + v.sy * j + v.sz * k;
            std::uint64_t* out = &m.bits[(k * v.dims[1] + j) * m.words];
            for (std::size_t w = 0; w < m.words; ++w) {
                const std::size_t end = std::min(v.dims[0], 64 * w + 64);
                std::uint64_t bits = 0;
                for (std::size_t i = 64 * w; i < end; ++i)
                    bits |= std::uint64_t(v.scale * static_cast<double>(in[i]) + v.offset >= iso) << (i % 64);
                out[w] = bits;
            }
        }
    });
    return m;
}

// The crossing bits of word w of row (j, k) along axis e: bit b is set when the edge from
// (64 w + b, j, k) to its neighbour along e crosses iso.
std::uint64_t crossing_word(const InsideMask& m, int e, std::size_t j, std::size_t k, std::size_t w) {
    const std::uint64_t* r = m.row(j, k);
    std::uint64_t x;
    if (e == 0) {
        const std::uint64_t next = (r[w] >> 1) | (w + 1 < m.words ? r[w + 1] << 63 : 0);
        x = r[w] ^ next;
        const std::size_t last = m.dims[0] - 1;  // edges start at i < dims[0] - 1
        if (w == last / 64) x &= (std::uint64_t(1) << (last % 64)) - 1;
        else if (w > last / 64) x = 0;
    } else {
        x = r[w] ^ (e == 1 ? m.row(j + 1, k) : m.row(j, k + 1))[w];
    }
    return x;
}

// The rows of grid edges along axis e: (j, k) with j < rows_j and k < rows_k (an edge's far end
// must lie in the volume). No rows when the axis has a single voxel.
std::array<std::size_t, 2> edge_rows(const Dims& d, int e) {
    if (d[e] < 2) return {0, 0};
    return {e == 1 ? d[1] - 1 : d[1], e == 2 ? d[2] - 1 : d[2]};
}

// The crossings in every row of edges, axis by axis, rows in memory order (counted in parallel:
// the counts do not depend on who counts them).
std::vector<std::uint32_t> crossings_per_row(const InsideMask& m) {
    const Dims& d = m.dims;
    std::vector<std::uint32_t> counts(3 * d[1] * d[2], 0);
    for (int e = 0; e < 3; ++e) {
        const auto [rows_j, rows_k] = edge_rows(d, e);
        tbb::parallel_for(std::size_t(0), rows_k, [&, e = e, rows_j = rows_j](std::size_t k) {
            for (std::size_t j = 0; j < rows_j; ++j) {
                std::uint32_t n = 0;
                for (std::size_t w = 0; w < m.words; ++w)
                    n += static_cast<std::uint32_t>(std::popcount(crossing_word(m, e, j, k, w)));
                counts[(std::size_t(e) * d[2] + k) * d[1] + j] = n;
            }
        });
    }
    return counts;
}

}  // namespace

std::vector<SurfaceVertex> sample_surface_vertices(const Volume& volume, double iso, std::size_t max_vertices) {
    std::vector<SurfaceVertex> kept;
    if (max_vertices == 0) return kept;
    // Of all the crossings, every n-th: each marching-cubes vertex is equally likely to be kept --
    // those on the volume's faces too, where clamping costs the filters most (a lattice of grid
    // lines offset from the faces never sampled them) -- and the crossings are never all held:
    // counted row by row, they are then walked only in the rows that hold a kept one.
    visit(volume, [&](const auto& view) {
        const InsideMask mask = inside_mask(view, iso);
        const std::vector<std::uint32_t> counts = crossings_per_row(mask);
        std::size_t total = 0;
        for (std::uint32_t c : counts) total += c;
        const std::size_t keep = std::min(total, max_vertices);
        if (keep == 0) return;
        kept.reserve(keep);
        auto target = [&](std::size_t m) { return static_cast<std::size_t>(double(m) * double(total) / double(keep)); };
        std::size_t n = 0, next = target(0);  // crossings passed, and the index of the next one kept
        const std::size_t strides[3] = {1, view.sy, view.sz};
        // The kept crossings of one row, in order.
        auto keep_in_row = [&](int e, std::size_t j, std::size_t k) {
            for (std::size_t w = 0; w < mask.words; ++w) {
                const std::uint64_t x = crossing_word(mask, e, j, k, w);
                const std::size_t c = static_cast<std::size_t>(std::popcount(x));
                while (kept.size() < keep && next < n + c) {
                    std::uint64_t y = x;  // the (next - n)-th set bit of x
                    for (std::size_t skip = next - n; skip > 0; --skip) y &= y - 1;
                    const std::size_t i = 64 * w + static_cast<std::size_t>(std::countr_zero(y));
                    const std::size_t p = i + view.sy * j + view.sz * k;
                    const double a = view.scale * static_cast<double>(view.data[p]) + view.offset;
                    const double b = view.scale * static_cast<double>(view.data[p + strides[e]]) + view.offset;
                    kept.push_back({i, j, k, e, std::clamp((iso - a) / (b - a), 0.0, 1.0)});
                    next = kept.size() < keep ? target(kept.size()) : SIZE_MAX;
                }
                n += c;
            }
        };
        const Dims& d = view.dims;
        for (int e = 0; e < 3 && kept.size() < keep; ++e) {
            const auto [rows_j, rows_k] = edge_rows(d, e);
            for (std::size_t k = 0; k < rows_k; ++k)
                for (std::size_t j = 0; j < rows_j; ++j) {
                    const std::uint32_t in_row = counts[(std::size_t(e) * d[2] + k) * d[1] + j];
                    if (next < n + in_row) keep_in_row(e, j, k);
                    else n += in_row;  // no kept crossing in this row
                }
        }
    });
    return kept;
}

}  // namespace isokit
