// MikkTSpace tangents: a clean-room implementation of the published algorithm (M. Mikkelsen,
// "Simulation of Wrinkled Surfaces Revisited", MSc thesis, 2008) following the behaviour that glTF
// clients (three.js, Blender) get from the reference implementation with its default settings
// (angular threshold 180 degrees, triangles only). Stages:
//  1. weld corners by value (position, normal, uv), since clients feed non-indexed data;
//  2. mark triangles with two equal corner positions as degenerate; they take part only at the end;
//  3. per triangle, the first-order derivatives dP/ds and dP/dt of the thesis's eq. 18/19, their
//     magnitudes, and the orientation of the triangle in UV (sign of the signed UV area);
//  4. triangles sharing an edge (with opposite winding) are neighbours; at each welded vertex the
//     corners are grouped over neighbour fans of one UV orientation;
//  5. each group's frame: the triangles' dP/ds projected onto the vertex normal, normalised,
//     weighted by the corner angle (in the tangent plane), summed and normalised;
//  6. degenerate triangles copy the frame of the first good corner of the same welded vertex.
// Float arithmetic throughout, in the reference's order of operations, so that the results agree
// with the clients' to float rounding.
#include "isokit/bake/tangents.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <unordered_map>

#include "isokit/error.hpp"

namespace isokit {
namespace {

bool nonzero(float x) { return std::fabs(x) > FLT_MIN; }
bool nonzero(const Vec3f& v) { return nonzero(v[0]) || nonzero(v[1]) || nonzero(v[2]); }
Vec3f sub(const Vec3f& a, const Vec3f& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3f add(const Vec3f& a, const Vec3f& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3f scale(float s, const Vec3f& a) { return {s * a[0], s * a[1], s * a[2]}; }
float dotf(const Vec3f& a, const Vec3f& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
float lengthf(const Vec3f& a) { return std::sqrt(dotf(a, a)); }
Vec3f normalized(const Vec3f& a) { return scale(1.0f / lengthf(a), a); }
// a minus its component along the unit n, normalised where it does not vanish.
Vec3f tangent_part(const Vec3f& a, const Vec3f& n) {
    const Vec3f p = sub(a, scale(dotf(n, a), n));
    return nonzero(p) ? normalized(p) : p;
}

// Corner data as the client sees it; equality is float equality (so -0 == 0).
struct CornerData {
    std::array<float, 8> v;
    bool operator==(const CornerData& o) const {
        for (int i = 0; i < 8; ++i)
            if (!(v[i] == o.v[i])) return false;
        return true;
    }
};
struct CornerHash {
    std::size_t operator()(const CornerData& c) const {
        std::uint64_t h = 1469598103934665603ull;
        for (float f : c.v) {
            if (f == 0.0f) f = 0.0f;  // one hash for -0 and +0
            std::uint32_t bits;
            std::memcpy(&bits, &f, 4);
            h = (h ^ bits) * 1099511628211ull;
        }
        return std::size_t(h ^ (h >> 29));
    }
};

struct TriangleInfo {
    std::array<int, 3> neighbour{-1, -1, -1};  // across edge i (corner i to corner i+1)
    std::array<int, 3> group{-1, -1, -1};      // group of corner i
    Vec3f os{0, 0, 0}, ot{0, 0, 0};            // unit dP/ds, dP/dt (sign-corrected), or 0
    float mag_s = 0, mag_t = 0;
    bool orient_preserving = false;
    bool group_with_any = true;  // no usable derivatives: joins whatever group reaches it first
};

struct Group {
    int vertex;  // welded corner index all its corners share
    bool orient_preserving;
    std::vector<int> triangles;
};

struct Frame {
    Vec3f os{1, 0, 0};
    bool orient_preserving = false;
};

class MikkTSpace {
public:
    MikkTSpace(const TriangleMesh& mesh, const std::vector<Vec2f>& uvs) : mesh_(mesh), uvs_(uvs) {}

    std::vector<Vec4f> run() {
        const std::size_t triangles = mesh_.triangle_count();
        weld(triangles);
        for (std::size_t t = 0; t < triangles; ++t) {
            const Vec3f &p0 = position(int(3 * t)), &p1 = position(int(3 * t + 1)), &p2 = position(int(3 * t + 2));
            if (p0 == p1 || p0 == p2 || p1 == p2) degenerate_.push_back(int(t));
            else good_.push_back(int(t));
        }
        info_.resize(good_.size());
        for (std::size_t f = 0; f < good_.size(); ++f) init_triangle(int(f));
        build_neighbours();
        build_groups();
        std::vector<Frame> frames(3 * triangles);
        frame_groups(frames);
        copy_to_degenerate(frames);
        std::vector<Vec4f> out(frames.size());
        for (std::size_t c = 0; c < frames.size(); ++c) {
            const Frame& f = frames[c];
            // The reference's sign is for +t up in UV; glTF's v points down the image.
            out[c] = {f.os[0], f.os[1], f.os[2], f.orient_preserving ? -1.0f : 1.0f};
        }
        return out;
    }

private:
    const Vec3f& position(int corner) const { return mesh_.positions[mesh_.indices[corner]]; }
    const Vec3f& normal(int corner) const { return mesh_.normals[mesh_.indices[corner]]; }
    const Vec2f& uv(int corner) const { return uvs_[mesh_.indices[corner]]; }
    int welded(int f, int i) const { return weld_[3 * good_[f] + i]; }

    void weld(std::size_t triangles) {
        weld_.resize(3 * triangles);
        std::unordered_map<CornerData, int, CornerHash> first;
        first.reserve(mesh_.vertex_count());
        for (int c = 0; c < int(3 * triangles); ++c) {
            const Vec3f &p = position(c), &n = normal(c);
            const Vec2f& t = uv(c);
            weld_[c] = first.try_emplace(CornerData{{p[0], p[1], p[2], n[0], n[1], n[2], t[0], t[1]}}, c).first->second;
        }
    }

    void init_triangle(int f) {
        TriangleInfo& ti = info_[f];
        const int c = 3 * good_[f];
        const Vec3f &v1 = position(c), &v2 = position(c + 1), &v3 = position(c + 2);
        const Vec2f &t1 = uv(c), &t2 = uv(c + 1), &t3 = uv(c + 2);
        const float t21x = t2[0] - t1[0], t21y = t2[1] - t1[1];
        const float t31x = t3[0] - t1[0], t31y = t3[1] - t1[1];
        const Vec3f d1 = sub(v2, v1), d2 = sub(v3, v1);
        const float signed_area_x2 = t21x * t31y - t21y * t31x;
        const Vec3f os = sub(scale(t31y, d1), scale(t21y, d2));   // eq. 18
        const Vec3f ot = add(scale(-t31x, d1), scale(t21x, d2));  // eq. 19
        ti.orient_preserving = signed_area_x2 > 0;
        if (!nonzero(signed_area_x2)) return;
        const float abs_area = std::fabs(signed_area_x2);
        const float len_os = lengthf(os), len_ot = lengthf(ot);
        const float sign = ti.orient_preserving ? 1.0f : -1.0f;
        if (nonzero(len_os)) ti.os = scale(sign / len_os, os);
        if (nonzero(len_ot)) ti.ot = scale(sign / len_ot, ot);
        ti.mag_s = len_os / abs_area;
        ti.mag_t = len_ot / abs_area;
        if (nonzero(ti.mag_s) && nonzero(ti.mag_t)) ti.group_with_any = false;
    }

    // Edges sorted by (lower vertex, upper vertex, triangle); each edge pairs with the first later
    // unpaired edge of the same vertices that runs the other way.
    void build_neighbours() {
        struct Edge {
            int i0, i1, f;
        };
        std::vector<Edge> edges;
        edges.reserve(3 * good_.size());
        for (int f = 0; f < int(good_.size()); ++f)
            for (int i = 0; i < 3; ++i) {
                const int a = welded(f, i), b = welded(f, (i + 1) % 3);
                edges.push_back({std::min(a, b), std::max(a, b), f});
            }
        std::sort(edges.begin(), edges.end(),
                  [](const Edge& x, const Edge& y) { return std::tie(x.i0, x.i1, x.f) < std::tie(y.i0, y.i1, y.f); });
        // The edge of triangle f between vertices a and b: its number and its direction.
        auto locate = [&](int f, int a, int b, int& from, int& to) {
            for (int i = 0; i < 3; ++i) {
                const int p = welded(f, i), q = welded(f, (i + 1) % 3);
                if ((p == a && q == b) || (p == b && q == a)) {
                    from = p;
                    to = q;
                    return i;
                }
            }
            return -1;
        };
        for (std::size_t e = 0; e < edges.size(); ++e) {
            const Edge& A = edges[e];
            int a_from = -1, a_to = -1;
            const int a_edge = locate(A.f, A.i0, A.i1, a_from, a_to);
            if (info_[A.f].neighbour[a_edge] != -1) continue;
            for (std::size_t j = e + 1; j < edges.size() && edges[j].i0 == A.i0 && edges[j].i1 == A.i1; ++j) {
                int b_from = -1, b_to = -1;
                const int b_edge = locate(edges[j].f, A.i0, A.i1, b_from, b_to);
                if (b_from == a_to && b_to == a_from && info_[edges[j].f].neighbour[b_edge] == -1) {
                    info_[A.f].neighbour[a_edge] = edges[j].f;
                    info_[edges[j].f].neighbour[b_edge] = A.f;
                    break;
                }
            }
        }
    }

    // Adds triangle f to group g through the fan around the group's vertex; false where f is in
    // another group there or has the other orientation.
    bool assign(int f, int g) {
        TriangleInfo& ti = info_[f];
        int i = 0;
        while (welded(f, i) != groups_[g].vertex) ++i;
        if (ti.group[i] == g) return true;
        if (ti.group[i] != -1) return false;
        // A triangle without derivatives takes the orientation of the first group that reaches it.
        if (ti.group_with_any && ti.group[0] == -1 && ti.group[1] == -1 && ti.group[2] == -1)
            ti.orient_preserving = groups_[g].orient_preserving;
        if (ti.orient_preserving != groups_[g].orient_preserving) return false;
        groups_[g].triangles.push_back(f);
        ti.group[i] = g;
        const int left = ti.neighbour[i], right = ti.neighbour[i > 0 ? i - 1 : 2];
        if (left >= 0) assign(left, g);
        if (right >= 0) assign(right, g);
        return true;
    }

    void build_groups() {
        for (int f = 0; f < int(good_.size()); ++f)
            for (int i = 0; i < 3; ++i) {
                TriangleInfo& ti = info_[f];
                if (ti.group_with_any || ti.group[i] != -1) continue;
                const int g = int(groups_.size());
                groups_.push_back({welded(f, i), ti.orient_preserving, {f}});
                ti.group[i] = g;
                const int left = ti.neighbour[i], right = ti.neighbour[i > 0 ? i - 1 : 2];
                if (left >= 0) assign(left, g);
                if (right >= 0) assign(right, g);
            }
    }

    int corner_of(int f, int vertex) const {
        int i = 0;
        while (welded(f, i) != vertex) ++i;
        return i;
    }

    // The angle-weighted mean of the members' dP/ds in the tangent plane of the vertex.
    Vec3f evaluate(const std::vector<int>& members, int vertex) const {
        Vec3f os{0, 0, 0};
        for (int f : members) {
            const TriangleInfo& ti = info_[f];
            if (ti.group_with_any) continue;
            const int i = corner_of(f, vertex);
            const int c = 3 * good_[f];
            const Vec3f& n = normal(c + i);
            const Vec3f t = tangent_part(ti.os, n);
            const Vec3f& prev = position(c + (i > 0 ? i - 1 : 2));
            const Vec3f& at = position(c + i);
            const Vec3f& next = position(c + (i < 2 ? i + 1 : 0));
            const Vec3f e1 = tangent_part(sub(prev, at), n), e2 = tangent_part(sub(next, at), n);
            const float cosine = std::clamp(dotf(e1, e2), -1.0f, 1.0f);
            const float angle = float(std::acos(cosine));
            os = add(os, scale(angle, t));
        }
        return nonzero(os) ? normalized(os) : os;
    }

    void frame_groups(std::vector<Frame>& frames) const {
        const float threshold = float(std::cos(M_PI));  // the default 180 degrees
        std::vector<int> members;
        std::vector<std::vector<int>> subgroups;
        std::vector<Vec3f> subgroup_os;
        for (const Group& group : groups_) {
            subgroups.clear();
            subgroup_os.clear();
            for (int f : group.triangles) {
                const int i = corner_of(f, group.vertex);
                const Vec3f& n = normal(3 * good_[f] + i);
                const Vec3f os = tangent_part(info_[f].os, n), ot = tangent_part(info_[f].ot, n);
                members.clear();
                for (int t : group.triangles) {
                    const Vec3f os2 = tangent_part(info_[t].os, n), ot2 = tangent_part(info_[t].ot, n);
                    const bool any = info_[f].group_with_any || info_[t].group_with_any;
                    if (any || f == t || (dotf(os, os2) > threshold && dotf(ot, ot2) > threshold)) members.push_back(t);
                }
                std::sort(members.begin(), members.end());
                std::size_t s = 0;
                while (s < subgroups.size() && subgroups[s] != members) ++s;
                if (s == subgroups.size()) {
                    subgroups.push_back(members);
                    subgroup_os.push_back(evaluate(members, group.vertex));
                }
                frames[3 * good_[f] + i] = {subgroup_os[s], group.orient_preserving};
            }
        }
    }

    void copy_to_degenerate(std::vector<Frame>& frames) const {
        if (degenerate_.empty()) return;
        // The first corner of a good triangle (in triangle order) at each welded vertex.
        std::unordered_map<int, int> first_good;
        for (int f = 0; f < int(good_.size()); ++f)
            for (int i = 0; i < 3; ++i) first_good.try_emplace(welded(f, i), 3 * good_[f] + i);
        for (int t : degenerate_)
            for (int i = 0; i < 3; ++i) {
                const auto it = first_good.find(weld_[3 * t + i]);
                if (it != first_good.end()) frames[3 * t + i] = frames[it->second];
            }
    }

    const TriangleMesh& mesh_;
    const std::vector<Vec2f>& uvs_;
    std::vector<int> weld_;           // per corner: the first corner with the same data
    std::vector<int> good_;           // triangles with three distinct positions, in order
    std::vector<int> degenerate_;     // the others
    std::vector<TriangleInfo> info_;  // per good triangle
    std::vector<Group> groups_;
};

void check_inputs(const TriangleMesh& mesh, const std::vector<Vec2f>& uvs) {
    if (mesh.normals.size() != mesh.positions.size()) throw Error("tangents: the mesh needs one normal per vertex");
    if (uvs.size() != mesh.positions.size()) throw Error("tangents: the mesh needs one uv per vertex");
    if (mesh.indices.size() % 3 != 0) throw Error("tangents: the index count is not a multiple of 3");
    for (std::uint32_t i : mesh.indices)
        if (i >= mesh.positions.size()) throw Error("tangents: a triangle index is out of range");
}

}  // namespace

std::vector<Vec4f> mikktspace_corner_tangents(const TriangleMesh& mesh, const std::vector<Vec2f>& uvs) {
    check_inputs(mesh, uvs);
    return MikkTSpace(mesh, uvs).run();
}

std::vector<Vec4f> mikktspace_tangents(AtlasMesh& atlas) {
    TriangleMesh& mesh = atlas.mesh;
    const std::vector<Vec4f> corners = mikktspace_corner_tangents(mesh, atlas.uvs);
    const std::size_t original = mesh.vertex_count();
    std::vector<Vec4f> tangents(original);
    std::vector<bool> assigned(original, false);
    // The further copies of a split vertex with the tangent each carries.
    std::unordered_map<std::uint32_t, std::vector<std::pair<Vec4f, std::uint32_t>>> copies;
    for (std::size_t c = 0; c < corners.size(); ++c) {
        const std::uint32_t v = mesh.indices[c];
        const Vec4f& t = corners[c];
        if (!assigned[v]) {
            assigned[v] = true;
            tangents[v] = t;
            continue;
        }
        if (tangents[v] == t) continue;
        auto& list = copies[v];
        auto it = std::find_if(list.begin(), list.end(), [&](const auto& e) { return e.first == t; });
        if (it == list.end()) {
            list.emplace_back(t, std::uint32_t(mesh.positions.size()));
            it = list.end() - 1;
            mesh.positions.push_back(mesh.positions[v]);
            mesh.normals.push_back(mesh.normals[v]);
            atlas.uvs.push_back(atlas.uvs[v]);
            if (!atlas.source_vertex.empty()) atlas.source_vertex.push_back(atlas.source_vertex[v]);
            tangents.push_back(t);
        }
        mesh.indices[c] = it->second;
    }
    // glTF requires a unit tangent on every vertex. A vertex no triangle uses, or one whose corners
    // all lie on triangles without a usable UV gradient (MikkTSpace leaves those zero), gets any unit
    // vector orthogonal to its normal; the map is constant across such triangles, so any frame serves.
    for (std::size_t v = 0; v < tangents.size(); ++v) {
        const Vec4f& t = tangents[v];
        const float len2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
        const bool used = v >= original || assigned[v];
        if (used && std::isfinite(len2) && len2 > 0.25f) continue;
        const Vec3f& n = mesh.normals[v];
        const Vec3f axis = std::fabs(n[0]) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
        const Vec3f u = tangent_part(axis, n);
        tangents[v] = {u[0], u[1], u[2], t[3] < 0 ? -1.0f : 1.0f};
    }
    return tangents;
}

}  // namespace isokit
