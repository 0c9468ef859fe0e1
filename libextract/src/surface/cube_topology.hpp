#pragma once
// Numbering of the corners, edges and faces of one cell, shared by the case table and the sweep.
//
// Corner c sits at (c & 1, (c >> 1) & 1, (c >> 2) & 1): x is bit 0, y bit 1, z bit 2.
// Edges 0-3 run along x at (y, z) = (e & 1, e >> 1); edges 4-7 along y at (x, z); edges 8-11 along
// z at (x, y). Face f lies on axis f / 2 at coordinate f % 2. Its corners are listed in the cyclic
// order (u, v) = (0,0), (1,0), (1,1), (0,1) of its two other axes u < v, which is the same order
// whichever of the two cells sharing the face looks at it: that is what keeps the face decisions of
// neighbouring cells identical.
#include <array>
#include <cstdint>

namespace isokit::surface_detail {

constexpr int corner_coord(int c, int axis) { return (c >> axis) & 1; }

struct EdgeEnds {
    int a, b;  // a: lower corner, b = a + (1 << axis)
    int axis;
};

constexpr EdgeEnds edge_ends(int e) {
    const int axis = e / 4, k = e % 4;
    // The two coordinates that are fixed, in increasing axis order.
    const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
    const int a = ((k & 1) << u) | ((k >> 1) << v);
    return {a, a | (1 << axis), axis};
}

// Edge joining corners a and b (which differ in one bit), or -1.
constexpr int edge_between(int a, int b) {
    for (int e = 0; e < 12; ++e) {
        const EdgeEnds ee = edge_ends(e);
        if ((ee.a == a && ee.b == b) || (ee.a == b && ee.b == a)) return e;
    }
    return -1;
}

constexpr std::array<int, 2> face_other_axes(int f) {
    const int axis = f / 2;
    return axis == 0 ? std::array<int, 2>{1, 2} : axis == 1 ? std::array<int, 2>{0, 2} : std::array<int, 2>{0, 1};
}

// Corners of face f in its cyclic (u, v) order.
constexpr std::array<int, 4> face_corners(int f) {
    const int axis = f / 2, side = f % 2;
    const auto uv = face_other_axes(f);
    const int base = side << axis;
    const int du = 1 << uv[0], dv = 1 << uv[1];
    return {base, base | du, base | du | dv, base | dv};
}

// The two faces an edge lies on.
constexpr std::array<int, 2> edge_faces(int e) {
    const EdgeEnds ee = edge_ends(e);
    std::array<int, 2> out{-1, -1};
    int n = 0;
    for (int axis = 0; axis < 3; ++axis) {
        if (axis == ee.axis) continue;
        out[n++] = 2 * axis + corner_coord(ee.a, axis);
    }
    return out;
}

constexpr bool edges_share_face(int e1, int e2) {
    const auto f1 = edge_faces(e1), f2 = edge_faces(e2);
    return f1[0] == f2[0] || f1[0] == f2[1] || f1[1] == f2[0] || f1[1] == f2[1];
}

}  // namespace isokit::surface_detail
