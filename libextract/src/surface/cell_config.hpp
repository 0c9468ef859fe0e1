#pragma once
// The triangulation of one cell from its eight values: case index, face decisions, interior test.
#include <array>

#include "ambiguity.hpp"
#include "case_table.hpp"
#include "cube_topology.hpp"

namespace isokit::surface_detail {

struct FaceCorners {
    std::array<std::array<std::uint8_t, 4>, 6> c{};
    constexpr FaceCorners() {
        for (int f = 0; f < 6; ++f) {
            const auto p = face_corners(f);
            for (int i = 0; i < 4; ++i) c[f][i] = std::uint8_t(p[i]);
        }
    }
};
inline constexpr FaceCorners kFaceCorners{};

// f: corner values minus iso; cs: the case index (bit c set when corner c is inside).
// `tunnel` is set to 1 when a tube was chosen, to 2 when the interior test found a tunnel that the
// table has no tube for (the cycles then stay disks), else 0 (for statistics).
inline const CellTriangles& cell_triangles(const CaseTable& table, int cs, const double f[8], int& tunnel) {
    unsigned d = 0;
    const int n = table.ambiguous_face_count[cs];
    for (int q = 0; q < n; ++q) {
        const auto& p = kFaceCorners.c[table.ambiguous_faces[cs][q]];
        if (face_inside_joined(f[p[0]], f[p[1]], f[p[2]], f[p[3]])) d |= 1u << q;
    }
    const CaseEntry& e = table.entries[table.first_entry[cs] + d];
    tunnel = 0;
    // Cells with one cycle cannot change topology inside; with several, the test also runs where
    // the table has no tube (to count those cases).
    if (e.cycle_count >= 2) {
        Tunnel found[4];
        const int n_found = interior_tunnels(f, found);
        for (int q = 0; q < n_found; ++q) {
            const Tunnel& t = found[q];
            const int ca = e.corner_component[t.corner_a], cb = e.corner_component[t.corner_b];
            if (ca == cb) continue;  // joined on the surface already: no change of topology
            tunnel = 2;
            const auto& cyc = t.inside ? e.inside_cycle : e.outside_cycle;
            int ci = cyc[ca], cj = cyc[cb];
            if (ci < 0 || cj < 0) continue;
            if (ci > cj) std::swap(ci, cj);
            const int idx = e.tube[ci * 4 + cj];
            if (idx < 0) continue;
            tunnel = 1;
            return table.tubes[idx];
        }
    }
    return e.disks;
}

}  // namespace isokit::surface_detail
