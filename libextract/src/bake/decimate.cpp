#include "isokit/bake/decimate.hpp"

#include <meshoptimizer.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <iterator>
#include <unordered_map>

#include "../openmesh/openmesh_plugin.hpp"
#include "edge_collapse.hpp"
#include "fine_side.hpp"
#include "isokit/error.hpp"
#include "isokit/mesh_components.hpp"
#include "isokit/metrics/timer.hpp"

namespace isokit {

namespace {

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
}

std::size_t flipped_faces(const TriangleMesh& m) {
    std::size_t n = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const std::uint32_t* v = &m.indices[3 * t];
        if (!keeps_side(to_double(m.positions[v[0]]), to_double(m.positions[v[1]]), to_double(m.positions[v[2]]),
                        to_double(m.normals[v[0]]), to_double(m.normals[v[1]]), to_double(m.normals[v[2]])))
            ++n;
    }
    return n;
}

// Keeps only the vertices that `indices` uses, in their original order (so the result does not
// depend on how the decimator numbered anything).
TriangleMesh compact(const TriangleMesh& fine, std::vector<std::uint32_t> indices) {
    std::vector<std::uint32_t> remap(fine.vertex_count(), ~0u);
    for (const std::uint32_t v : indices) remap[v] = 0;
    TriangleMesh out;
    for (std::size_t v = 0; v < remap.size(); ++v) {
        if (remap[v]) continue;
        remap[v] = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(fine.positions[v]);
        out.normals.push_back(fine.normals[v]);
    }
    for (std::uint32_t& v : indices) v = remap[v];
    out.indices = std::move(indices);
    return out;
}

// Repairs faces that left the fine surface's side by flipping one of their edges (the diagonal
// of the quad the face forms with a neighbour): an edge flip keeps the vertex, edge and face counts,
// so the topology stays. Accepted only when both new faces keep the side and the new edge is not
// already in the mesh. Returns the faces still flipped.
std::size_t repair_flips(TriangleMesh& m) {
    auto pos = [&](std::uint32_t v) { return to_double(m.positions[v]); };
    auto nrm = [&](std::uint32_t v) { return to_double(m.normals[v]); };
    auto face_ok = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        return keeps_side(pos(a), pos(b), pos(c), nrm(a), nrm(b), nrm(c));
    };
    // One repair per pass, each pass on a fresh edge map; the few faces a pass leaves need few passes.
    for (int repairs = 0; repairs < 256; ++repairs) {
        std::unordered_map<std::uint64_t, std::array<std::uint32_t, 2>> faces_of;  // edge -> its two faces
        for (std::uint32_t f = 0; f < m.triangle_count(); ++f)
            for (int q = 0; q < 3; ++q) {
                auto [it, fresh] = faces_of.try_emplace(edge_key(m.indices[3 * f + q], m.indices[3 * f + (q + 1) % 3]),
                                                        std::array<std::uint32_t, 2>{f, ~0u});
                if (!fresh) it->second[1] = f;
            }
        bool fixed = false;
        for (std::uint32_t f = 0; f < m.triangle_count() && !fixed; ++f) {
            std::uint32_t* v = &m.indices[3 * f];
            if (face_ok(v[0], v[1], v[2])) continue;
            for (int q = 0; q < 3 && !fixed; ++q) {
                const std::uint32_t a = v[q], b = v[(q + 1) % 3], c = v[(q + 2) % 3];
                const auto it = faces_of.find(edge_key(a, b));
                if (it == faces_of.end() || it->second[1] == ~0u) continue;
                const std::uint32_t g = it->second[0] == f ? it->second[1] : it->second[0];
                std::uint32_t* w = &m.indices[3 * g];
                std::uint32_t d = ~0u;  // the neighbour's vertex opposite a-b (the neighbour runs b -> a)
                for (int r = 0; r < 3; ++r)
                    if (w[r] == b && w[(r + 1) % 3] == a) d = w[(r + 2) % 3];
                if (d == ~0u || d == c || faces_of.count(edge_key(c, d))) continue;
                if (!face_ok(c, a, d) || !face_ok(d, b, c)) continue;
                v[0] = c, v[1] = a, v[2] = d;
                w[0] = d, w[1] = b, w[2] = c;
                fixed = true;
            }
        }
        if (!fixed) break;
    }
    return flipped_faces(m);
}

// meshopt_simplify has no topology test of its own (its collapses may pinch a thin part into a
// non-manifold edge, close a handle or drop a small closed piece) and its flip test is against the
// current, not the fine, surface. So its result is checked; faces on the wrong side are repaired by
// edge flips, and a result that still fails is redone at nearby face counts. The passes run in
// rounds of as many as there are threads (the first round beside the fine mesh's own topology);
// the first in factor order that passes is taken, so the result is the same for any thread count.
// Returns an empty mesh when none passes.
TriangleMesh decimate_meshopt(const TriangleMesh& fine, std::size_t target, int threads, int& passes) {
    constexpr double factors[] = {1.0, 0.9, 1.1, 0.8, 1.25, 0.7};
    constexpr std::size_t kPasses = std::size(factors);
    const std::size_t width = std::size_t(std::max(1, threads));
    MeshTopology want;
    auto pass = [&](std::size_t k) {
        const auto goal =
            std::min(fine.triangle_count(), std::max<std::size_t>(4, std::size_t(factors[k] * double(target))));
        std::vector<std::uint32_t> out(fine.indices.size());
        const std::size_t n = meshopt_simplify(out.data(), fine.indices.data(), fine.indices.size(),
                                               fine.positions[0].data(), fine.vertex_count(), sizeof(Vec3f), 3 * goal,
                                               FLT_MAX, meshopt_SimplifyLockBorder, nullptr);
        out.resize(n);
        return compact(fine, std::move(out));
    };
    for (std::size_t first = 0; first < kPasses; first += width) {
        const std::size_t count = std::min(width, kPasses - first);
        std::vector<TriangleMesh> round(count);
        tbb::parallel_for(std::size_t(0), count + (first == 0), [&](std::size_t i) {
            if (i == count) want = mesh_topology(fine);
            else round[i] = pass(first + i);
        });
        std::vector<char> ok(count, 0);
        tbb::parallel_for(std::size_t(0), count, [&](std::size_t i) {
            const MeshTopology got = mesh_topology(round[i]);
            ok[i] = got.euler == want.euler && got.manifold == want.manifold && repair_flips(round[i]) == 0;
        });
        for (std::size_t i = 0; i < count; ++i)
            if (ok[i]) {
                passes = int(first + i + 1);
                return std::move(round[i]);
            }
    }
    passes = int(kPasses);
    return {};
}

// OpenMesh's Decimater (ModQuadric, ModNormalFlipping, ModAspectRatio and the fine-side test), in
// the OpenMesh plug-in (src/openmesh/openmesh_plugin.hpp).
TriangleMesh decimate_openmesh(const TriangleMesh& fine, std::size_t target) {
    std::vector<std::uint32_t> indices;
    std::string error;
    if (!openmesh_plugin("the openmesh decimator").decimate(fine, target, indices, error))
        throw Error("decimate: " + error);
    return compact(fine, std::move(indices));
}

}  // namespace

Decimator parse_decimator(const std::string& name, const std::string& what) {
    if (name == "meshopt") return Decimator::meshopt;
    if (name == "openmesh") return Decimator::openmesh;
    if (name == "collapse") return Decimator::collapse;
    throw Error(what + ": unknown decimator '" + name + "' (meshopt, collapse or openmesh)");
}

std::string decimator_name(Decimator d) {
    return d == Decimator::meshopt ? "meshopt" : d == Decimator::collapse ? "collapse" : "openmesh";
}

FaceTarget parse_face_target(const std::string& text, const std::string& what) {
    const bool percent = !text.empty() && text.back() == '%';
    const std::string number = percent ? text.substr(0, text.size() - 1) : text;
    const char* end = number.data() + number.size();
    FaceTarget t;
    if (percent) {
        double p = 0;
        const auto r = std::from_chars(number.data(), end, p);
        if (number.empty() || r.ec != std::errc() || r.ptr != end || !(p > 0 && p <= 100))
            throw Error(what + ": '" + text + "' is not a percentage in (0, 100]");
        t.percent = p;
        return t;
    }
    std::size_t n = 0;
    const auto r = std::from_chars(number.data(), end, n);
    if (number.empty() || r.ec != std::errc() || r.ptr != end)
        throw Error(what + ": '" + text + "' is neither a face count N nor a percentage P%");
    if (n == 0) throw Error(what + ": a face count must be at least 1");
    t.count = n;
    return t;
}

std::size_t resolve_face_target(const FaceTarget& target, std::size_t fine_faces, const std::string& what) {
    if (target.count) {
        if (target.count > fine_faces)
            throw Error(what + ": " + std::to_string(target.count) + " faces asked for, but the surface has only " +
                        std::to_string(fine_faces));
        return target.count;
    }
    const double n = std::round(double(fine_faces) * target.percent / 100.0);
    return std::min(fine_faces, std::max<std::size_t>(4, static_cast<std::size_t>(n)));
}

MeshTopology mesh_topology(const TriangleMesh& mesh) {
    MeshTopology t;
    std::unordered_map<std::uint64_t, int> edges;  // +1 per a<b traversal, +16 per b<a
    edges.reserve(mesh.indices.size());
    std::vector<char> used(mesh.vertex_count(), 0);
    for (std::size_t f = 0; f < mesh.triangle_count(); ++f)
        for (int q = 0; q < 3; ++q) {
            const std::uint32_t a = mesh.indices[3 * f + q], b = mesh.indices[3 * f + (q + 1) % 3];
            used[a] = 1;
            edges[edge_key(a, b)] += a < b ? 1 : 16;
        }
    long vertices = 0;
    for (const char u : used) vertices += u;
    for (const auto& [key, n] : edges) {
        if (n == 1 || n == 16) ++t.boundary_edges;
        else if (n != 17) t.manifold = false;
    }
    t.euler = vertices - long(edges.size()) + long(mesh.triangle_count());
    return t;
}

FaceFloor topological_face_floor(const TriangleMesh& mesh) {
    const MeshComponents pieces = connected_components(mesh);
    struct Piece {
        long vertices = 0, edges = 0, faces = 0;
        std::size_t border = 0;
    };
    std::vector<Piece> piece(pieces.count());
    std::vector<std::uint32_t> of_vertex(mesh.vertex_count(), ~0u);
    std::unordered_map<std::uint64_t, std::uint32_t> uses;  // edge -> triangles using it
    uses.reserve(mesh.indices.size());
    for (std::size_t f = 0; f < mesh.triangle_count(); ++f) {
        const std::uint32_t c = pieces.of_triangle[f];
        ++piece[c].faces;
        for (int q = 0; q < 3; ++q) {
            const std::uint32_t a = mesh.indices[3 * f + q], b = mesh.indices[3 * f + (q + 1) % 3];
            if (of_vertex[a] == ~0u) of_vertex[a] = c, ++piece[c].vertices;
            if (uses[edge_key(a, b)]++ == 0) ++piece[c].edges;
        }
    }
    for (const auto& [key, n] : uses)
        if (n == 1) ++piece[of_vertex[std::uint32_t(key)]].border;
    FaceFloor floor;
    floor.components = pieces.count();
    for (const Piece& p : piece) {
        const long euler = p.vertices - p.edges + p.faces;
        floor.euler += euler;
        floor.border_edges += p.border;
        if (p.border) {
            // Every border vertex and edge stays; with no vertex inside, F = 2V - 2 euler - B and V = B.
            floor.faces += std::size_t(std::max(1L, long(p.border) - 2 * euler));
            continue;
        }
        // The fewest vertices of a triangulated closed orientable surface (Jungerman-Ringel:
        // ceil((7 + sqrt(49 - 24 euler)) / 2), 10 for genus 2), and F = 2 (V - euler).
        const long e = std::min(euler, 2L);
        long v = long(std::ceil((7 + std::sqrt(49.0 - 24.0 * double(e))) / 2 - 1e-9));
        if (e == -2) v = 10;
        floor.faces += std::size_t(2 * (v - e));
    }
    return floor;
}

TriangleMesh decimate(const TriangleMesh& fine, std::size_t target_faces, const DecimateOptions& options,
                      DecimateStats* stats) {
    if (target_faces == 0) throw Error("decimate: the target face count must be at least 1");
    const Timer timer;
    int passes = 1;
    bool fallback = false;
    TriangleMesh out;
    const bool reduce = fine.triangle_count() > 0 && target_faces < fine.triangle_count();
    const FaceFloor floor = reduce ? topological_face_floor(fine) : FaceFloor{};
    // The fine vertex normals tell each face's side: the collapse keeps them, as meshopt's repair does.
    auto collapse = [&] {
        std::vector<Vec3> side(fine.vertex_count());
        for (std::size_t v = 0; v < side.size(); ++v) side[v] = to_double(fine.normals[v]);
        return compact(fine, detail::collapse_edges(fine, side, target_faces));
    };
    if (!reduce) out = fine;
    else if (options.decimator == Decimator::meshopt) {
        // Below the floor meshopt can only get there by changing the topology, which is refused.
        if (target_faces >= floor.faces) {
            const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
            tbb::task_arena(threads).execute([&] { out = decimate_meshopt(fine, target_faces, threads, passes); });
        } else passes = 0;
        if (out.triangle_count() == 0) out = collapse(), fallback = true;
    } else if (options.decimator == Decimator::collapse) out = collapse();
    else out = decimate_openmesh(fine, target_faces);
    if (stats) {
        stats->fine_faces = fine.triangle_count();
        stats->faces = out.triangle_count();
        stats->vertices = out.vertex_count();
        stats->target_faces = std::min(target_faces, fine.triangle_count());
        stats->floor_faces = floor.faces;
        stats->passes = passes;
        stats->fallback = fallback;
        stats->seconds = timer.seconds();
        stats->shortfall.clear();
        if (!stats->reached()) {
            const std::string topology =
                std::to_string(floor.components) + " piece" + (floor.components == 1 ? "" : "s") +
                ", Euler characteristic " + std::to_string(floor.euler) +
                (floor.border_edges ? ", " + std::to_string(floor.border_edges) + " border edges kept" : std::string());
            stats->shortfall =
                floor.faces > target_faces
                    ? "the surface's topology needs at least " + std::to_string(floor.faces) + " faces (" + topology +
                          ")"
                    : "no collapse past " + std::to_string(out.triangle_count()) +
                          " faces keeps the topology and every face's side (the topology alone needs at least " +
                          std::to_string(floor.faces) + ": " + topology + ")";
        }
    }
    return out;
}

}  // namespace isokit
