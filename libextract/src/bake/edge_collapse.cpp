#include "edge_collapse.hpp"

#include <algorithm>
#include <array>

namespace isokit::detail {

namespace {

// The symmetric 4x4 matrix of a sum of squared plane distances (Garland-Heckbert), upper triangle:
// xx xy xz xw yy yz yw zz zw ww.
struct Quadric {
    std::array<double, 10> q{};
    void add_plane(const Vec3& n, double d, double weight) {
        const double p[4] = {n[0], n[1], n[2], d};
        int k = 0;
        for (int i = 0; i < 4; ++i)
            for (int j = i; j < 4; ++j) q[std::size_t(k++)] += weight * p[i] * p[j];
    }
    void add(const Quadric& o) {
        for (std::size_t k = 0; k < q.size(); ++k) q[k] += o.q[k];
    }
    double at(const Vec3& p) const {
        const double x = p[0], y = p[1], z = p[2];
        return q[0] * x * x + 2 * q[1] * x * y + 2 * q[2] * x * z + 2 * q[3] * x + q[4] * y * y + 2 * q[5] * y * z +
               2 * q[6] * y + q[7] * z * z + 2 * q[8] * z + q[9];
    }
};

// A min-heap of vertices keyed by the cost of their best collapse, with each vertex's place kept so
// that a changed cost moves it instead of queueing it again: the heap stays as small as the mesh.
// Equal costs go by vertex id, so the order depends on the mesh alone.
class VertexHeap {
public:
    explicit VertexHeap(std::size_t vertices) : cost_(vertices), place_(vertices, kNone) {}
    bool empty() const { return heap_.empty(); }
    std::uint32_t top() const { return heap_[0]; }
    void set(std::uint32_t v, double cost) {
        cost_[v] = cost;
        if (place_[v] == kNone) {
            place_[v] = std::uint32_t(heap_.size());
            heap_.push_back(v);
        }
        up(place_[v]);
        down(place_[v]);
    }
    void erase(std::uint32_t v) {
        const std::uint32_t at = place_[v];
        if (at == kNone) return;
        place_[v] = kNone;
        const std::uint32_t last = heap_.back();
        heap_.pop_back();
        if (last == v) return;
        heap_[at] = last, place_[last] = at;
        up(at);
        down(place_[last]);
    }

private:
    static constexpr std::uint32_t kNone = ~0u;
    bool before(std::uint32_t a, std::uint32_t b) const { return cost_[a] != cost_[b] ? cost_[a] < cost_[b] : a < b; }
    void put(std::uint32_t at, std::uint32_t v) { heap_[at] = v, place_[v] = at; }
    void up(std::uint32_t at) {
        const std::uint32_t v = heap_[at];
        while (at > 0) {
            const std::uint32_t parent = (at - 1) / 2;
            if (!before(v, heap_[parent])) break;
            put(at, heap_[parent]);
            at = parent;
        }
        put(at, v);
    }
    void down(std::uint32_t at) {
        const std::uint32_t v = heap_[at], n = std::uint32_t(heap_.size());
        for (;;) {
            std::uint32_t child = 2 * at + 1;
            if (child >= n) break;
            if (child + 1 < n && before(heap_[child + 1], heap_[child])) ++child;
            if (!before(heap_[child], v)) break;
            put(at, heap_[child]);
            at = child;
        }
        put(at, v);
    }
    std::vector<double> cost_;
    std::vector<std::uint32_t> place_, heap_;
};

class Collapser {
public:
    static constexpr std::size_t kMaxValence = 16;
    Collapser(const TriangleMesh& mesh, const std::vector<Vec3>& side)
        : side_(side),
          tris_(mesh.triangle_count()),
          alive_(tris_.size(), 1),
          faces_of_(mesh.vertex_count()),
          quadric_(mesh.vertex_count()),
          target_(mesh.vertex_count()),
          locked_(mesh.vertex_count(), 0),
          heap_(mesh.vertex_count()) {
        pos_.reserve(mesh.vertex_count());
        for (const Vec3f& p : mesh.positions) pos_.push_back(to_double(p));
        for (std::uint32_t t = 0; t < tris_.size(); ++t) {
            for (int c = 0; c < 3; ++c) tris_[t][std::size_t(c)] = mesh.indices[3 * t + std::size_t(c)];
            const auto& v = tris_[t];
            const Vec3 n = cross(pos_[v[1]] - pos_[v[0]], pos_[v[2]] - pos_[v[0]]);
            const double area2 = length(n);
            for (const std::uint32_t c : v) faces_of_[c].push_back(t);
            if (area2 <= 0) continue;
            const Vec3 u = (1 / area2) * n;
            for (const std::uint32_t c : v) quadric_[c].add_plane(u, -dot(u, pos_[v[0]]), 0.5 * area2);
        }
        // A border vertex has a neighbour it shares one triangle with.
        for (std::uint32_t v = 0; v < faces_of_.size(); ++v) {
            neighbours(v, ring_);
            for (const std::uint32_t w : ring_)
                if (shared_faces(v, w) == 1) locked_[v] = 1;
        }
        faces_ = tris_.size();
    }

    std::vector<std::uint32_t> run(std::size_t target) {
        for (std::uint32_t v = 0; v < faces_of_.size(); ++v) update(v, false);
        while (faces_ > target && !heap_.empty()) {
            const std::uint32_t v = heap_.top();
            // Queued by cost alone, or legal when queued and changed nearby since: tested now, and
            // when illegal queued again with its cheapest legal collapse.
            neighbours(v, ring_);
            if (legal(v, target_[v], ring_)) collapse(v, target_[v]);
            else update(v, true);
        }
        std::vector<std::uint32_t> out;
        out.reserve(3 * faces_);
        for (std::size_t t = 0; t < tris_.size(); ++t)
            if (alive_[t]) out.insert(out.end(), tris_[t].begin(), tris_[t].end());
        return out;
    }

private:
    // The vertices sharing a live triangle with v, sorted, without repeats.
    void neighbours(std::uint32_t v, std::vector<std::uint32_t>& out) const {
        out.clear();
        for (const std::uint32_t t : faces_of_[v])
            for (const std::uint32_t c : tris_[t])
                if (c != v) out.push_back(c);
        std::sort(out.begin(), out.end());
        out.erase(std::unique(out.begin(), out.end()), out.end());
    }

    int shared_faces(std::uint32_t a, std::uint32_t b) const {
        int n = 0;
        for (const std::uint32_t t : faces_of_[a]) n += tris_[t][0] == b || tris_[t][1] == b || tris_[t][2] == b;
        return n;
    }

    static bool has(const std::array<std::uint32_t, 3>& t, std::uint32_t v) {
        return t[0] == v || t[1] == v || t[2] == v;
    }

    // Whether moving `from` onto `to` keeps the topology and every face's side (see the header).
    // `ring`: from's neighbours (as neighbours() lists them).
    bool legal(std::uint32_t from, std::uint32_t to, const std::vector<std::uint32_t>& ring) {
        if (locked_[from]) return false;
        std::array<std::uint32_t, 2> opposite{};
        int shared = 0;
        for (const std::uint32_t t : faces_of_[from]) {
            const auto& v = tris_[t];
            if (!has(v, to)) continue;
            if (shared == 2) return false;  // the edge is not manifold
            for (const std::uint32_t c : v)
                if (c != from && c != to) opposite[std::size_t(shared)] = c;
            ++shared;
        }
        if (shared != 2) return false;  // `from` is inside the surface, so its edges have two faces
        neighbours(to, other_);
        std::size_t common = 0, merged = ring.size() + other_.size();
        for (std::size_t i = 0, j = 0; i < ring.size() && j < other_.size();) {
            if (ring[i] < other_[j]) ++i;
            else if (other_[j] < ring[i]) ++j;
            else {
                if (ring[i] != opposite[0] && ring[i] != opposite[1]) return false;  // the link condition
                ++common, ++i, ++j;
            }
        }
        // `to`'s neighbours afterwards: the union less the two end points. Few are a degenerate
        // fan; many are slivers, and the cost of every later test around `to`.
        const std::size_t valence = merged - common - 2;
        if (valence < 3 || valence > kMaxValence) return false;
        for (const std::uint32_t t : faces_of_[from]) {
            const auto& v = tris_[t];
            if (has(v, to)) continue;
            auto moved = [&](std::uint32_t c) { return c == from ? to : c; };
            const Vec3 before = cross(pos_[v[1]] - pos_[v[0]], pos_[v[2]] - pos_[v[0]]);
            const Vec3 a = pos_[moved(v[0])], b = pos_[moved(v[1])], c = pos_[moved(v[2])];
            const Vec3 after = cross(b - a, c - a);
            if (dot(after, before) <= 0) return false;
            if (dot(after, side_[moved(v[0])] + side_[moved(v[1])] + side_[moved(v[2])]) <= 0) return false;
        }
        return true;
    }

    // Queues v's cheapest collapse (`legal_only`: its cheapest legal one), or takes v out of the
    // queue when it has none.
    void update(std::uint32_t v, bool legal_only) {
        heap_.erase(v);
        if (locked_[v] || faces_of_[v].empty()) return;
        neighbours(v, candidates_);
        std::vector<std::pair<double, std::uint32_t>>& costs = costs_;
        costs.clear();
        for (const std::uint32_t w : candidates_) {
            Quadric q = quadric_[v];
            q.add(quadric_[w]);
            costs.emplace_back(std::max(0.0, q.at(pos_[w])), w);
        }
        std::sort(costs.begin(), costs.end());
        for (const auto& c : costs)
            if (!legal_only || legal(v, c.second, candidates_)) {
                target_[v] = c.second;
                heap_.set(v, c.first);
                return;
            }
    }

    void collapse(std::uint32_t from, std::uint32_t to) {
        for (const std::uint32_t t : faces_of_[from]) {
            auto& v = tris_[t];
            if (has(v, to)) {
                alive_[t] = 0;
                --faces_;
                for (const std::uint32_t c : v)
                    if (c != from) std::erase(faces_of_[c], t);
            } else {
                for (std::uint32_t& c : v)
                    if (c == from) c = to;
                faces_of_[to].push_back(t);
            }
        }
        faces_of_[from].clear();
        heap_.erase(from);
        quadric_[to].add(quadric_[from]);
        neighbours(to, touched_);
        touched_.push_back(to);
        for (const std::uint32_t w : touched_) update(w, false);
    }

    const std::vector<Vec3>& side_;
    std::vector<Vec3> pos_;
    std::vector<std::array<std::uint32_t, 3>> tris_;
    std::vector<char> alive_;
    std::vector<std::vector<std::uint32_t>> faces_of_;
    std::vector<Quadric> quadric_;
    std::vector<std::uint32_t> target_;  // each queued vertex's best collapse: onto this neighbour
    std::vector<char> locked_;
    VertexHeap heap_;
    std::size_t faces_ = 0;
    // Scratch lists, kept to spare allocations.
    std::vector<std::uint32_t> ring_, other_, candidates_, touched_;
    std::vector<std::pair<double, std::uint32_t>> costs_;
};

}  // namespace

std::vector<std::uint32_t> collapse_edges(const TriangleMesh& mesh, const std::vector<Vec3>& side, std::size_t target) {
    Collapser c(mesh, side);
    return c.run(target);
}

}  // namespace isokit::detail
