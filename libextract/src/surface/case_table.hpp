#pragma once
// The marching-cubes case table, derived rather than typed in.
//
// For every corner configuration (256) and every outcome of the asymptotic decider on its ambiguous
// faces, the table traces the iso-contour on the six faces of the cell: each face contributes one
// oriented segment, or two on an ambiguous face (which pair of crossings is joined follows the face
// decision). The segments link into closed cycles on the cube surface; each cycle is closed by a disk
// (the default), or two cycles are joined by a tube when the trilinear interpolant connects their
// regions through the cell interior (see interior_tunnel in ambiguity.hpp). Because the segments on
// a face depend only on that face's four values, neighbouring cells agree on them and the surface is
// crack-free; because every crossed edge lies on exactly two faces, every edge vertex has exactly one
// incoming and one outgoing segment, so the pieces are disks and annuli: a 2-manifold.
//
// Triangulations are chosen once, here, by minimum-weight dynamic programming over the polygon (or
// the annulus for a tube) on the edge midpoints, never using a diagonal between two vertices on the
// same cube face: such a diagonal would lie in the face, where the neighbour cell may use it too and
// make a non-manifold edge. A cycle that cannot be triangulated otherwise (the configurations for
// which Chernyaev's MC33 adds its "13th vertex", e.g. 6.2, 7.2, 10.2, 12.2) gets one vertex inside the
// cell, at the mean of the cycle's vertices, and is fanned around it; a tube whose band would need a
// face diagonal runs through such a vertex too (tube_with_centre in case_table.cpp).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace isokit::surface_detail {

// Triangles of one cell as triples of cell edge numbers (cube_topology.hpp), counter-clockwise seen
// from the side of lower values. Numbers 12 + q name the q-th interior vertex of the cell, placed at
// the mean of the edge vertices in centre_edges[q] (a bit mask of cell edges).
struct CellTriangles {
    static constexpr int kCentre = 12;
    std::uint8_t count = 0;
    std::uint8_t centres = 0;
    std::array<std::array<std::uint8_t, 3>, 16> tri{};
    std::array<std::uint16_t, 4> centre_edges{};
    bool operator==(const CellTriangles&) const = default;
};

struct CaseEntry {
    CellTriangles disks;  // every cycle closed by its own disk
    std::uint8_t cycle_count = 0;
    bool may_tunnel = false;                        // two cycles could be joined by a tube
    std::array<std::int8_t, 8> corner_component{};  // component of the corner among the corners of its sign
    // Per component (of each sign): the one cycle bounding it, or -1 if none or several.
    std::array<std::int8_t, 8> inside_cycle{}, outside_cycle{};
    std::array<std::int16_t, 16> tube{};  // [ci * 4 + cj], ci < cj: index into CaseTable::tubes, or -1
    bool operator==(const CaseEntry&) const = default;
};

struct CaseTable {
    std::array<std::uint8_t, 256> ambiguous_face_count{};
    std::array<std::array<std::uint8_t, 6>, 256> ambiguous_faces{};  // in increasing face order
    std::array<std::uint32_t, 256> first_entry{};
    std::span<const CaseEntry> entries;  // entries[first_entry[c] + decisions], bit n = n-th ambiguous face
    std::span<const CellTriangles> tubes;
    int forced_face_diagonals = 0;  // face diagonals left in a triangulation (0: checked by tests)
    int centre_cycles = 0;          // entries' cycles fanned around an interior vertex
    int dropped_tubes = 0;          // tubes that could not be triangulated at all (0: checked by tests)
};

// The derivation's result: the table and the arrays its spans view (so it moves, never copies).
struct DerivedCaseTable {
    CaseTable table;
    std::vector<CaseEntry> entries;
    std::vector<CellTriangles> tubes;

    DerivedCaseTable() = default;
    DerivedCaseTable(DerivedCaseTable&&) = default;
    DerivedCaseTable(const DerivedCaseTable&) = delete;
    DerivedCaseTable& operator=(const DerivedCaseTable&) = delete;
};

// Derives the table (15-20 ms). Run at build time by case_table_generator, which writes the result
// as constant data (case_table_data.cpp); tests compare the two.
DerivedCaseTable build_case_table();
// The table of this program: constant data generated at build time, so no process derives it.
const CaseTable& case_table();

}  // namespace isokit::surface_detail
