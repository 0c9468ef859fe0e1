#pragma once
// Bookkeeping per x-row of grid points, in the manner of Flying Edges (Schroeder, Maynard & Geveci
// 2015): a first pass finds where each row's x-edges cross the iso value, which trims every later
// loop to the stretch of cells that can hold surface; a second pass counts, for each row, the
// vertices it owns and the triangles of the cell row above it; prefix sums of those counts give
// every row a fixed place in the output. Vertex numbering therefore depends only on the volume:
// rows in (k, j) order, and inside a row first its crossed x-edges, then its y-edges (to row j+1),
// then its z-edges (to slice k+1), each by increasing x, then the interior vertices of its cell row.
#include <algorithm>
#include <cstdint>

namespace isokit::surface_detail {

struct EdgeRow {
    std::int32_t lo = 0, hi = -1;  // first and last crossed x-edge; lo > hi when none
    bool first_inside = false, last_inside = false;
    std::uint32_t cx = 0, cy = 0, cz = 0;  // crossed x-, y-, z-edges owned by the row
    std::uint32_t centres = 0;             // interior vertices of the cell row (j, k)
    std::uint32_t triangles = 0;           // triangles of the cell row (j, k)
    std::uint64_t first_vertex = 0, first_triangle = 0;

    std::uint64_t y_base() const { return first_vertex + cx; }
    std::uint64_t z_base() const { return first_vertex + cx + cy; }
    std::uint64_t centre_base() const { return first_vertex + cx + cy + cz; }
};

// Points [lo, hi] of x where rows a and b can differ: outside the stretch of their x-crossings
// each row is constant, and equal ends mean nothing happens there. Empty when lo > hi.
struct Span {
    std::int64_t lo, hi;
};

inline Span span_of(std::initializer_list<const EdgeRow*> rows, std::int64_t nx) {
    bool same_first = true, same_last = true;
    std::int64_t lo = nx, hi = -1;
    const EdgeRow* r0 = *rows.begin();
    for (const EdgeRow* r : rows) {
        same_first = same_first && r->first_inside == r0->first_inside;
        same_last = same_last && r->last_inside == r0->last_inside;
        if (r->lo <= r->hi) {
            lo = std::min<std::int64_t>(lo, r->lo);
            hi = std::max<std::int64_t>(hi, r->hi);
        }
    }
    // x-edge e joins points e and e + 1.
    return {same_first ? lo : 0, same_last ? hi + 1 : nx - 1};
}

}  // namespace isokit::surface_detail
