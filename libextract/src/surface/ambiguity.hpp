#pragma once
// Resolution of the ambiguous configurations from the trilinear interpolant of the cell.
//
// Values are given relative to the iso value, f = value - iso, and a corner is inside when f >= 0
// (values equal to the iso value count as inside: a consistent symbolic perturbation, so no vertex
// is ever placed on an edge whose ends are both at the iso value).
#include <algorithm>

namespace isokit::surface_detail {

// Asymptotic decider (Nielson & Hamann 1991) on a face whose corners f0..f3 are in the cyclic face
// order of cube_topology.hpp and whose diagonals carry opposite signs. The bilinear saddle has value
// (f0 f2 - f1 f3) / (f0 + f2 - f1 - f3); the inside corners are joined when it is inside (>= 0).
// Both cells sharing the face call this with the same four numbers in the same order, so they
// always agree.
inline bool face_inside_joined(double f0, double f1, double f2, double f3) {
    const double det = f0 * f2 - f1 * f3;
    return f0 >= 0 ? det >= 0 : det <= 0;
}

// Interval of t in [0, 1] where the linear function g0 + t (g1 - g0) has the wanted sign (inside:
// >= 0, else < 0), intersected into [lo, hi].
inline void clip_sign(double g0, double g1, bool want_inside, double& lo, double& hi) {
    const bool s0 = (g0 >= 0) == want_inside, s1 = (g1 >= 0) == want_inside;
    if (s0 && s1) return;
    if (!s0 && !s1) {
        hi = -1;
        return;
    }
    const double t = g0 / (g0 - g1);
    if (s0) hi = std::min(hi, t);
    else lo = std::max(lo, t);
}

// Interior test: do the regions of one sign that touch two different corners connect through the
// inside of the cell although they are apart on its surface? Sweep planes z = t through the cell:
// each section is bilinear with corners on the four z-edges. Because a bilinear (harmonic) function
// has no interior extremum, every region of a section reaches the cube's sides, so two surface
// regions connect through the interior exactly when some section is ambiguous with its two corners
// of that sign joined across its centre: A(t) C(t) - B(t) D(t) > 0 with A, C of that sign and B, D
// of the other (the same saddle criterion as on a face). That is a quadratic in t, maximised on the
// interval where the signs hold. f: the 8 corner values (corner numbering of cube_topology.hpp).
// Writes every joined section diagonal found (at most four: two diagonals, two signs) as the two
// corners at the ends of its z-edges that carry the joined sign, and returns how many. Whether they
// join different surface regions is the caller's question (the regions depend on the face
// decisions).
struct Tunnel {
    bool inside = false;
    int corner_a = 0, corner_b = 0;
};

inline int interior_tunnels(const double f[8], Tunnel out[4]) {
    int found = 0;
    // z-edges in the cyclic order of a section: (x, y) = (0,0), (1,0), (1,1), (0,1).
    static constexpr int bottom[4] = {0, 1, 3, 2};
    for (int diag = 0; diag < 2; ++diag) {
        const int p = bottom[diag], q = bottom[diag + 1], r = bottom[diag + 2], s = bottom[(diag + 3) % 4];
        for (int sign = 0; sign < 2; ++sign) {
            const bool inside = sign == 0;
            double lo = 0, hi = 1;
            clip_sign(f[p], f[p + 4], inside, lo, hi);
            clip_sign(f[r], f[r + 4], inside, lo, hi);
            clip_sign(f[q], f[q + 4], !inside, lo, hi);
            clip_sign(f[s], f[s + 4], !inside, lo, hi);
            if (!(lo < hi)) continue;
            const double a0 = f[p], a = f[p + 4] - f[p], c0 = f[r], c = f[r + 4] - f[r];
            const double b0 = f[q], b = f[q + 4] - f[q], d0 = f[s], d = f[s + 4] - f[s];
            auto quad = [&](double t) { return (a0 + a * t) * (c0 + c * t) - (b0 + b * t) * (d0 + d * t); };
            double best = std::max(quad(lo), quad(hi));
            const double q2 = a * c - b * d, q1 = a0 * c + c0 * a - b0 * d - d0 * b;
            if (q2 < 0) {
                const double tv = -q1 / (2 * q2);
                if (tv > lo && tv < hi) best = std::max(best, quad(tv));
            }
            if (best > 0) {
                auto end_of_sign = [&](int c0i) { return ((f[c0i] >= 0) == inside) ? c0i : c0i + 4; };
                out[found++] = {inside, end_of_sign(p), end_of_sign(r)};
            }
        }
    }
    return found;
}

}  // namespace isokit::surface_detail
