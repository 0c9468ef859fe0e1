// Derivation of the marching-cubes triangulations from the face contours (see case_table.hpp).
#include "case_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "cube_topology.hpp"
#include "isokit/error.hpp"

namespace isokit::surface_detail {
namespace {

using P3 = std::array<double, 3>;

P3 corner_pos(int c) { return {double(corner_coord(c, 0)), double(corner_coord(c, 1)), double(corner_coord(c, 2))}; }

P3 edge_mid(int e) {
    const EdgeEnds ee = edge_ends(e);
    const P3 a = corner_pos(ee.a), b = corner_pos(ee.b);
    return {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
}

double dist(int e1, int e2) {
    const P3 a = edge_mid(e1), b = edge_mid(e2);
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// A diagonal between two vertices on one face is forbidden; its weight makes the optimiser avoid it.
constexpr double kFaceDiagonal = 1000.0;
double diagonal_weight(int e1, int e2) { return edges_share_face(e1, e2) ? kFaceDiagonal : dist(e1, e2); }

bool face_is_ambiguous(int cs, int f) {
    const auto p = face_corners(f);
    const bool b0 = (cs >> p[0]) & 1, b1 = (cs >> p[1]) & 1, b2 = (cs >> p[2]) & 1, b3 = (cs >> p[3]) & 1;
    return b0 == b2 && b1 == b3 && b0 != b1;
}

int common_corner(int e1, int e2) {
    const EdgeEnds a = edge_ends(e1), b = edge_ends(e2);
    if (a.a == b.a || a.a == b.b) return a.a;
    if (a.b == b.a || a.b == b.b) return a.b;
    return -1;
}

struct Builder {
    DerivedCaseTable& derived;
    CaseTable& table = derived.table;

    void add(CellTriangles& out, int a, int b, int c) {
        if (out.count >= out.tri.size()) throw Error("marching cubes case table: too many triangles in a cell");
        out.tri[out.count++] = {std::uint8_t(a), std::uint8_t(b), std::uint8_t(c)};
        if (is_face_diagonal(a, b) || is_face_diagonal(b, c) || is_face_diagonal(c, a)) ++table.forced_face_diagonals;
    }
    bool is_face_diagonal(int a, int b) const { return a < 12 && b < 12 && edges_share_face(a, b) && !adjacent(a, b); }
    // Whether two vertices are consecutive on some cycle (a contour segment, not a diagonal).
    std::array<int, 12> next{}, prev{};
    bool adjacent(int a, int b) const { return next[a] == b || prev[a] == b; }

    // Minimum-weight triangulation of a polygon, by the classical O(n^3) recursion; returns its
    // cost and fills split (the apex of each sub-polygon's triangle).
    static double polygon_dp(const std::vector<int>& v, std::vector<int>& split) {
        const int n = int(v.size());
        std::vector<double> cost(n * n, 0.0);
        split.assign(n * n, -1);
        for (int len = 2; len < n; ++len) {
            for (int i = 0; i + len < n; ++i) {
                const int j = i + len;
                double best = std::numeric_limits<double>::infinity();
                for (int k = i + 1; k < j; ++k) {
                    double c = cost[i * n + k] + cost[k * n + j];
                    if (k != i + 1) c += diagonal_weight(v[i], v[k]);
                    if (j != k + 1) c += diagonal_weight(v[k], v[j]);
                    if (c < best) best = c, split[i * n + j] = k;
                }
                cost[i * n + j] = best;
            }
        }
        return n >= 3 ? cost[n - 1] : 0.0;
    }

    int new_centre(CellTriangles& out, std::uint16_t mask) {
        if (out.centres >= out.centre_edges.size())
            throw Error("marching cubes case table: too many interior vertices");
        out.centre_edges[out.centres] = mask;
        ++table.centre_cycles;
        return CellTriangles::kCentre + out.centres++;
    }

    // One cycle closed by a disk: triangulated on its own vertices if that needs no face diagonal,
    // else fanned around an interior vertex.
    void disk(const std::vector<int>& v, CellTriangles& out) {
        const int n = int(v.size());
        std::vector<int> split;
        if (polygon_dp(v, split) >= kFaceDiagonal) {
            std::uint16_t mask = 0;
            for (int e : v) mask = std::uint16_t(mask | (1u << e));
            const int c = new_centre(out, mask);
            for (int i = 0; i < n; ++i) add(out, c, v[i], v[(i + 1) % n]);
            return;
        }
        emit_disk(v, split, 0, n - 1, out);
    }

    // A tube through an interior vertex c, for tunnels whose band would need a face diagonal (the
    // configurations where MC33 also uses its 13th vertex). c's link runs forward along a from a_p
    // to a_q, across to b_y, forward along b to b_x and back to a_p; what remains of the annulus is
    // one polygon a_q .. a_p, b_x .. b_y, triangulated as a disk. The cheapest choice wins.
    bool tube_with_centre(const std::vector<int>& a, const std::vector<int>& b, CellTriangles& out) {
        const int n = int(a.size()), m = int(b.size());
        P3 cpos{0, 0, 0};
        for (int e : a)
            for (int q = 0; q < 3; ++q) cpos[q] += edge_mid(e)[q] / double(n + m);
        for (int e : b)
            for (int q = 0; q < 3; ++q) cpos[q] += edge_mid(e)[q] / double(n + m);
        auto to_c = [&](int e) {
            const P3 p = edge_mid(e);
            return std::sqrt((p[0] - cpos[0]) * (p[0] - cpos[0]) + (p[1] - cpos[1]) * (p[1] - cpos[1]) +
                             (p[2] - cpos[2]) * (p[2] - cpos[2]));
        };
        double best = std::numeric_limits<double>::infinity();
        int bp = 0, bla = 0, by = 0, blb = 0;
        std::vector<int> poly, split;
        auto build_poly = [&](int p, int la, int y, int lb) {
            poly.clear();
            for (int i = la; i <= n; ++i) poly.push_back(a[(p + i) % n]);  // a_q .. a_p
            for (int j = lb; j <= m; ++j) poly.push_back(b[(y + j) % m]);  // b_x .. b_y
        };
        for (int p = 0; p < n; ++p)
            for (int la = 1; la < n; ++la)  // c's link must be a simple cycle: neither part closes
                for (int y = 0; y < m; ++y)
                    for (int lb = 1; lb < m; ++lb) {
                        const int aq = a[(p + la) % n], ap = a[p], by_ = b[y], bx = b[(y + lb) % m];
                        if (edges_share_face(aq, by_) || edges_share_face(bx, ap)) continue;
                        build_poly(p, la, y, lb);
                        if (poly.size() < 3) continue;
                        // A remainder that needs a face diagonal is fanned around a second
                        // interior vertex instead (costed as a fixed detour).
                        // (Its vertex must not sit where c does: the remainder may not hold all the
                        // vertices c averages.)
                        double rest = polygon_dp(poly, split);
                        if (rest >= kFaceDiagonal) {
                            if (int(poly.size()) == n + m) continue;
                            rest = kFaceDiagonal / 2;
                        }
                        double c = rest + dist(aq, by_) + dist(bx, ap);
                        for (int i = 0; i <= la; ++i) c += to_c(a[(p + i) % n]);
                        for (int j = 0; j <= lb; ++j) c += to_c(b[(y + j) % m]);
                        if (c < best) best = c, bp = p, bla = la, by = y, blb = lb;
                    }
        if (best >= kFaceDiagonal) return false;
        std::uint16_t mask = 0;
        for (int e : a) mask = std::uint16_t(mask | (1u << e));
        for (int e : b) mask = std::uint16_t(mask | (1u << e));
        const int c = new_centre(out, mask);
        for (int i = 0; i < bla; ++i) add(out, c, a[(bp + i) % n], a[(bp + i + 1) % n]);
        add(out, c, a[(bp + bla) % n], b[by]);
        for (int j = 0; j < blb; ++j) add(out, c, b[(by + j) % m], b[(by + j + 1) % m]);
        add(out, c, b[(by + blb) % m], a[bp]);
        build_poly(bp, bla, by, blb);
        disk(poly, out);
        return true;
    }

    void emit_disk(const std::vector<int>& v, const std::vector<int>& split, int i, int j, CellTriangles& out) {
        if (j - i < 2) return;
        const int n = int(v.size());
        const int k = split[i * n + j];
        add(out, v[i], v[k], v[j]);
        emit_disk(v, split, i, k, out);
        emit_disk(v, split, k, j, out);
    }

    // Minimum-weight band between two cycles. Both are oriented as boundaries of their own disks;
    // the band keeps a's direction and walks b backwards, which keeps every triangle's winding.
    // The band is a lattice path from diagonal (a_0, b_s) around to itself; it starts with a step
    // along a and ends with a step along b, which keeps it from meeting any diagonal twice (the
    // states (0, k) and (n, k), (i, 0) and (i, m) name the same diagonals). Both roles of the two
    // cycles are tried. If every band would need a face diagonal, the tube goes through an interior
    // vertex; returns false if even that fails.
    bool tube(const std::vector<int>& a, const std::vector<int>& b, CellTriangles& out) {
        CellTriangles t1, t2;
        const double c1 = band(a, b, t1, false), c2 = band(b, a, t2, false);
        if (std::min(c1, c2) >= kFaceDiagonal) return tube_with_centre(a, b, out);
        band(c1 <= c2 ? a : b, c1 <= c2 ? b : a, out, true);
        return true;
    }

    double band(const std::vector<int>& a, const std::vector<int>& b, CellTriangles& out, bool emit) {
        const int n = int(a.size()), m = int(b.size());
        const double inf = std::numeric_limits<double>::infinity();
        double best = inf;
        std::vector<char> best_steps;
        int best_s = 0;
        std::vector<double> d((n + 1) * (m + 1));
        std::vector<char> from((n + 1) * (m + 1));
        for (int s = 0; s < m; ++s) {
            auto bb = [&](int k) { return b[((s - k) % m + m) % m]; };
            auto aa = [&](int i) { return a[i % n]; };
            auto allowed = [&](int i, int k) {
                if (i == 0) return k == 0;
                if (k == m) return i == n;
                if (i == n) return k > 0;
                return true;
            };
            for (int i = 0; i <= n; ++i) {
                for (int k = 0; k <= m; ++k) {
                    double& cell = d[i * (m + 1) + k];
                    cell = inf;
                    if (!allowed(i, k)) continue;
                    if (i == 0 && k == 0) {
                        cell = diagonal_weight(aa(0), bb(0));
                        continue;
                    }
                    const bool last = i == n && k == m;  // the first diagonal again: no second charge
                    const double w = last ? 0.0 : diagonal_weight(aa(i), bb(k));
                    if (i > 0 && !last) {
                        const double c = d[(i - 1) * (m + 1) + k] + w;
                        if (c < cell) cell = c, from[i * (m + 1) + k] = 'a';
                    }
                    if (k > 0) {
                        const double c = d[i * (m + 1) + k - 1] + w;
                        if (c < cell) cell = c, from[i * (m + 1) + k] = 'b';
                    }
                }
            }
            if (d[n * (m + 1) + m] < best) {
                best = d[n * (m + 1) + m];
                best_s = s;
                best_steps.clear();
                for (int i = n, k = m; i > 0 || k > 0;) {
                    const char st = from[i * (m + 1) + k];
                    best_steps.push_back(st);
                    (st == 'a' ? i : k) -= 1;
                }
                std::reverse(best_steps.begin(), best_steps.end());
            }
        }
        if (!emit || best >= kFaceDiagonal) return best;
        auto bb = [&](int k) { return b[((best_s - k) % m + m) % m]; };
        int i = 0, k = 0;
        for (char st : best_steps) {
            if (st == 'a') {
                add(out, a[i % n], a[(i + 1) % n], bb(k));
                ++i;
            } else {
                add(out, bb(k + 1), bb(k), a[i % n]);
                ++k;
            }
        }
        return best;
    }

    // The contour segments on the six faces, linked edge to edge (next / prev), each oriented so
    // that, seen from outside the cell, the inside lies to its right: the winding that makes the
    // closing disks counter-clockwise seen from lower values.
    void link_face_segments(int cs, const std::array<bool, 6>& inside_joined) {
        auto in = [&](int c) { return ((cs >> c) & 1) != 0; };
        next.fill(-1);
        prev.fill(-1);
        for (int f = 0; f < 6; ++f) {
            const auto p = face_corners(f);
            std::vector<int> crossed;
            for (int i = 0; i < 4; ++i)
                if (in(p[i]) != in(p[(i + 1) % 4])) crossed.push_back(edge_between(p[i], p[(i + 1) % 4]));
            std::vector<std::array<int, 2>> segs;
            if (crossed.size() == 2) {
                segs.push_back({crossed[0], crossed[1]});
            } else if (crossed.size() == 4) {
                // The asymptotic decider joined one diagonal pair; the corners of the other sign are cut off.
                const bool cut_inside = !inside_joined[f];
                for (int i = 0; i < 4; ++i)
                    if (in(p[i]) == cut_inside)
                        segs.push_back({edge_between(p[(i + 3) % 4], p[i]), edge_between(p[i], p[(i + 1) % 4])});
            }
            const int axis = f / 2;
            P3 normal{0, 0, 0};
            normal[axis] = (f % 2) ? 1.0 : -1.0;
            for (auto s : segs) {
                // An inside corner on the inside side of this segment.
                int ref = common_corner(s[0], s[1]);
                if (ref < 0 || !in(ref)) {
                    ref = -1;
                    for (int c : p)
                        if (in(c)) {
                            ref = c;
                            break;
                        }
                }
                const P3 ma = edge_mid(s[0]), mb = edge_mid(s[1]), rc = corner_pos(ref);
                const P3 dv{mb[0] - ma[0], mb[1] - ma[1], mb[2] - ma[2]};
                const P3 side{normal[1] * dv[2] - normal[2] * dv[1], normal[2] * dv[0] - normal[0] * dv[2],
                              normal[0] * dv[1] - normal[1] * dv[0]};
                const double sgn = side[0] * (rc[0] - ma[0]) + side[1] * (rc[1] - ma[1]) + side[2] * (rc[2] - ma[2]);
                if (sgn > 0) std::swap(s[0], s[1]);
                if (next[s[0]] != -1 || prev[s[1]] != -1)
                    throw Error("marching cubes case table: inconsistent contour segments");
                next[s[0]] = s[1];
                prev[s[1]] = s[0];
            }
        }
    }

    // The closed contours, each as its edges in order along next.
    std::vector<std::vector<int>> cycles() const {
        std::vector<std::vector<int>> out;
        std::array<bool, 12> seen{};
        for (int e = 0; e < 12; ++e) {
            if (next[e] < 0 || seen[e]) continue;
            std::vector<int> cyc;
            for (int x = e; !seen[x]; x = next[x]) {
                if (next[x] < 0) throw Error("marching cubes case table: open contour");
                seen[x] = true;
                cyc.push_back(x);
            }
            out.push_back(std::move(cyc));
        }
        return out;
    }

    // Regions of each sign on the cube surface (out.corner_component) and, per region, the one
    // cycle bounding it (out.inside_cycle / outside_cycle); cyc_in / cyc_out: each cycle's regions.
    void bound_regions(int cs, const std::array<bool, 6>& inside_joined, const std::vector<std::vector<int>>& cycles,
                       CaseEntry& out, std::vector<int>& cyc_in, std::vector<int>& cyc_out) const {
        auto in = [&](int c) { return ((cs >> c) & 1) != 0; };
        std::array<int, 8> parent;
        std::iota(parent.begin(), parent.end(), 0);
        auto find = [&](int x) {
            while (parent[x] != x) x = parent[x] = parent[parent[x]];
            return x;
        };
        auto unite = [&](int x, int y) { parent[find(x)] = find(y); };
        for (int e = 0; e < 12; ++e) {
            const EdgeEnds ee = edge_ends(e);
            if (in(ee.a) == in(ee.b)) unite(ee.a, ee.b);
        }
        for (int f = 0; f < 6; ++f) {
            if (!face_is_ambiguous(cs, f)) continue;
            const auto p = face_corners(f);
            const bool diag02_inside = in(p[0]);
            // inside_joined: the inside diagonal is joined, else the outside one.
            if (inside_joined[f] == diag02_inside) unite(p[0], p[2]);
            else unite(p[1], p[3]);
        }
        std::array<int, 8> root_id;
        root_id.fill(-1);
        int ncomp[2] = {0, 0};
        for (int c = 0; c < 8; ++c) {
            const int r = find(c);
            if (root_id[r] < 0) root_id[r] = ncomp[in(c)]++;
            out.corner_component[c] = std::int8_t(root_id[r]);
        }
        cyc_in.assign(cycles.size(), 0);
        cyc_out.assign(cycles.size(), 0);
        std::array<int, 8> count_in{}, count_out{};
        out.inside_cycle.fill(-1);
        out.outside_cycle.fill(-1);
        for (std::size_t ci = 0; ci < cycles.size(); ++ci) {
            const EdgeEnds ee = edge_ends(cycles[ci][0]);
            const int ic = in(ee.a) ? ee.a : ee.b, oc = in(ee.a) ? ee.b : ee.a;
            cyc_in[ci] = out.corner_component[ic];
            cyc_out[ci] = out.corner_component[oc];
            if (count_in[cyc_in[ci]]++ == 0) out.inside_cycle[cyc_in[ci]] = std::int8_t(ci);
            if (count_out[cyc_out[ci]]++ == 0) out.outside_cycle[cyc_out[ci]] = std::int8_t(ci);
        }
        for (int c = 0; c < 8; ++c) {
            if (count_in[c] != 1) out.inside_cycle[c] = -1;
            if (count_out[c] != 1) out.outside_cycle[c] = -1;
        }
    }

    // The alternatives to separate disks: a tube joining two cycles that bound the same region,
    // the other cycles closed by disks.
    void add_tubes(const std::vector<std::vector<int>>& cycles, const std::vector<int>& cyc_in,
                   const std::vector<int>& cyc_out, CaseEntry& out) {
        out.tube.fill(-1);
        for (std::size_t ci = 0; ci < cycles.size(); ++ci) {
            for (std::size_t cj = ci + 1; cj < cycles.size(); ++cj) {
                const bool by_inside = cyc_in[ci] != cyc_in[cj] && out.inside_cycle[cyc_in[ci]] == int(ci) &&
                                       out.inside_cycle[cyc_in[cj]] == int(cj);
                const bool by_outside = cyc_out[ci] != cyc_out[cj] && out.outside_cycle[cyc_out[ci]] == int(ci) &&
                                        out.outside_cycle[cyc_out[cj]] == int(cj);
                if (!by_inside && !by_outside) continue;
                CellTriangles t;
                if (!tube(cycles[ci], cycles[cj], t)) {
                    ++table.dropped_tubes;
                    continue;
                }
                for (std::size_t ck = 0; ck < cycles.size(); ++ck)
                    if (ck != ci && ck != cj) disk(cycles[ck], t);
                out.tube[ci * 4 + cj] = std::int16_t(derived.tubes.size());
                derived.tubes.push_back(t);
                out.may_tunnel = true;
            }
        }
    }

    CaseEntry entry(int cs, const std::array<bool, 6>& inside_joined) {
        CaseEntry out;
        link_face_segments(cs, inside_joined);
        const std::vector<std::vector<int>> cyc = cycles();
        out.cycle_count = std::uint8_t(cyc.size());
        std::vector<int> cyc_in, cyc_out;
        bound_regions(cs, inside_joined, cyc, out, cyc_in, cyc_out);
        for (const auto& c : cyc) disk(c, out.disks);
        add_tubes(cyc, cyc_in, cyc_out, out);
        return out;
    }
};

}  // namespace

DerivedCaseTable build_case_table() {
    DerivedCaseTable derived;
    CaseTable& table = derived.table;
    Builder b{derived};
    for (int cs = 0; cs < 256; ++cs) {
        int n = 0;
        for (int f = 0; f < 6; ++f)
            if (face_is_ambiguous(cs, f)) table.ambiguous_faces[cs][n++] = std::uint8_t(f);
        table.ambiguous_face_count[cs] = std::uint8_t(n);
        table.first_entry[cs] = std::uint32_t(derived.entries.size());
        for (int d = 0; d < (1 << n); ++d) {
            std::array<bool, 6> joined{};
            for (int q = 0; q < n; ++q) joined[table.ambiguous_faces[cs][q]] = ((d >> q) & 1) != 0;
            derived.entries.push_back(b.entry(cs, joined));
        }
    }
    table.entries = derived.entries;
    table.tubes = derived.tubes;
    return derived;
}

}  // namespace isokit::surface_detail
