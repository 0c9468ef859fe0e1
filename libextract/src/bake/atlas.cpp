// Texture atlas: charts by dominant normal axis, split into edge-connected components and where
// they overlap themselves, each projected orthographically onto its axis plane at one common scale,
// packed as rectangles by stb_rect_pack at the largest scale that fits. Projecting triangles that
// face within 60 degrees of the axis preserves their orientation, so no UV triangle is flipped, and
// bounds the distortion (areas shrink by the cosine, at most by half).
#include "isokit/bake/atlas.hpp"

#define STB_RECT_PACK_IMPLEMENTATION
#define STBRP_STATIC
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_rect_pack.h>
#pragma GCC diagnostic pop
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "isokit/error.hpp"

namespace isokit {
namespace {

constexpr int kAutoMin = 512, kAutoMax = 4096;

bool is_power_of_two(long long n) { return n > 0 && (n & (n - 1)) == 0; }

void check_size_range(int size, const std::string& option) {
    if (!is_power_of_two(size)) throw Error(option + ": " + std::to_string(size) + " is not a power of two");
    if (size < kMinTextureSize || size > kMaxTextureSize)
        throw Error(option + ": " + std::to_string(size) + " is outside " + std::to_string(kMinTextureSize) + ".." +
                    std::to_string(kMaxTextureSize));
}

// Chart axis of a triangle: 2 * axis + (1 if the normal points to -axis).
int dominant_axis(const Vec3& n) {
    int a = 0;
    if (std::fabs(n[1]) > std::fabs(n[a])) a = 1;
    if (std::fabs(n[2]) > std::fabs(n[a])) a = 2;
    return 2 * a + (n[a] < 0 ? 1 : 0);
}

// In-plane coordinates for a chart axis: (e_u, e_v) with e_u x e_v = the axis (right-handed seen
// from where the normals point).
std::array<double, 2> project(const Vec3f& p, int label) {
    const int a = label / 2;
    const bool negative = label % 2;
    const int u = (a + 1) % 3, v = (a + 2) % 3;  // x: (y, z); y: (z, x); z: (x, y)
    return {negative ? -double(p[u]) : double(p[u]), double(p[v])};
}

struct DisjointSets {
    std::vector<std::uint32_t> parent;
    explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(std::uint32_t a, std::uint32_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the lowest triangle
    }
};

struct Chart {
    int label = 0;
    double lo[2] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    double hi[2] = {std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest()};
};

// The rectangle a chart of the given extent takes at density s: its texel footprint under
// conservative rasterisation (ceil(extent) + 1 texels) plus the gutter.
int rect_side(double extent, double s, int gutter) { return int(std::ceil(extent * s)) + 1 + gutter; }

// Packs the charts into size x size at density s; fills rects and returns whether all fit.
bool pack(const std::vector<Chart>& charts, double s, int size, int gutter, std::vector<stbrp_rect>& rects) {
    rects.resize(charts.size());
    if (charts.empty()) return true;  // an empty surface: nothing to pack (stb would qsort a null array)
    for (std::size_t c = 0; c < charts.size(); ++c) {
        const double w = rect_side(charts[c].hi[0] - charts[c].lo[0], s, gutter);
        const double h = rect_side(charts[c].hi[1] - charts[c].lo[1], s, gutter);
        if (w > size || h > size) return false;
        rects[c] = {int(c), int(w), int(h), 0, 0, 0};
    }
    std::vector<stbrp_node> nodes(static_cast<std::size_t>(size));
    stbrp_context context;
    stbrp_init_target(&context, size, size, nodes.data(), size);
    return stbrp_pack_rects(&context, rects.data(), int(rects.size())) == 1;
}

// The largest density (to 0.1 %) at which the charts pack into size x size, with the packing;
// 0 when they do not fit even as single texels.
double fit_density(const std::vector<Chart>& charts, int size, int gutter, std::vector<stbrp_rect>& best) {
    double area = 0;
    for (const Chart& c : charts) area += (c.hi[0] - c.lo[0]) * (c.hi[1] - c.lo[1]);
    std::vector<stbrp_rect> rects;
    if (!pack(charts, 0, size, gutter, rects)) return 0;
    best = rects;
    if (area <= 0) return 0;
    double lo = 0, hi = size / std::sqrt(area);  // the area bound: no packing is denser
    while (hi - lo > 1e-3 * hi) {
        const double mid = 0.5 * (lo + hi);
        if (pack(charts, mid, size, gutter, rects)) {
            lo = mid;
            best = rects;
        } else {
            hi = mid;
        }
    }
    return lo;
}

// A triangle may join a chart whose axis is within 60 degrees of its geometric normal: the
// projection then keeps its orientation and at least half its area.
constexpr double kMinCosine = 0.5;
// Components smaller than this are merged into a neighbouring chart where the angle allows.
constexpr std::size_t kSmallChart = 16;
constexpr int kMajorityPasses = 3, kMergePasses = 3;

Vec3 axis_vector(int label) {
    Vec3 a{0, 0, 0};
    a[label / 2] = label % 2 ? -1 : 1;
    return a;
}

Vec3 geometric_normal(const TriangleMesh& mesh, std::size_t t) {
    const std::uint32_t* v = &mesh.indices[3 * t];
    const Vec3 p0 = to_double(mesh.positions[v[0]]);
    return cross(to_double(mesh.positions[v[1]]) - p0, to_double(mesh.positions[v[2]]) - p0);
}

bool fits_axis(const Vec3& n, int label) {
    const double l = length(n);
    return !(l > 0) || dot(n, axis_vector(label)) >= kMinCosine * l;
}

// Pairs of triangles that share an edge (by vertex index), each pair once, in a fixed order.
std::vector<std::pair<std::uint32_t, std::uint32_t>> edge_pairs(const TriangleMesh& mesh) {
    struct Edge {
        std::uint32_t a, b, t;
    };
    std::vector<Edge> edges;
    edges.reserve(mesh.indices.size());
    for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t)
        for (int i = 0; i < 3; ++i) {
            const std::uint32_t a = mesh.indices[3 * t + i], b = mesh.indices[3 * t + (i + 1) % 3];
            edges.push_back({std::min(a, b), std::max(a, b), t});
        }
    std::sort(edges.begin(), edges.end(),
              [](const Edge& x, const Edge& y) { return std::tie(x.a, x.b, x.t) < std::tie(y.a, y.b, y.t); });
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i + 1;
        while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
        for (std::size_t k = i; k < j; ++k)
            for (std::size_t m = k + 1; m < j; ++m)
                if (edges[k].t != edges[m].t) pairs.emplace_back(edges[k].t, edges[m].t);
        i = j;
    }
    return pairs;
}

// Edge-connected components of equal key, numbered in the order of their first triangle.
std::vector<std::uint32_t> components(const std::vector<std::uint64_t>& key,
                                      const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
    DisjointSets sets(key.size());
    for (const auto& [a, b] : pairs)
        if (key[a] == key[b]) sets.unite(a, b);
    std::vector<std::uint32_t> id(key.size()), of_root(key.size(), std::numeric_limits<std::uint32_t>::max());
    std::uint32_t next = 0;
    for (std::size_t t = 0; t < key.size(); ++t) {
        std::uint32_t& c = of_root[sets.find(std::uint32_t(t))];
        if (c == std::numeric_limits<std::uint32_t>::max()) c = next++;
        id[t] = c;
    }
    return id;
}

void merge_small(std::vector<int>& label, const std::vector<Vec3>& normal,
                 const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs);

// The chart axis of each triangle: the dominant axis of its smooth (vertex) normal where the
// geometric normal allows it, which gives charts with smooth borders on marching-cubes meshes,
// else that of the geometric normal; then a few passes of a majority filter over edge neighbours
// and of merging small components into the neighbouring label they share the most edges with,
// each only where the angle allows: fewer, rounder charts on irregular (decimated) meshes.
std::vector<int> chart_labels(const TriangleMesh& mesh,
                              const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
    const std::size_t triangles = mesh.triangle_count();
    const bool smooth = mesh.normals.size() == mesh.positions.size();
    std::vector<int> label(triangles);
    std::vector<Vec3> normal(triangles);
    for (std::size_t t = 0; t < triangles; ++t) {
        const std::uint32_t* v = &mesh.indices[3 * t];
        normal[t] = geometric_normal(mesh, t);
        const Vec3 s =
            smooth ? to_double(mesh.normals[v[0]]) + to_double(mesh.normals[v[1]]) + to_double(mesh.normals[v[2]])
                   : normal[t];
        label[t] =
            length(s) > 0 && fits_axis(normal[t], dominant_axis(s)) ? dominant_axis(s) : dominant_axis(normal[t]);
    }
    // Majority filter: a triangle takes the label most of its edge neighbours have, where it fits.
    for (int pass = 0; pass < kMajorityPasses; ++pass) {
        std::vector<std::array<std::uint8_t, 6>> votes(triangles, std::array<std::uint8_t, 6>{});
        for (const auto& [a, b] : pairs) {
            votes[a][label[b]] = std::uint8_t(std::min(255, votes[a][label[b]] + 1));
            votes[b][label[a]] = std::uint8_t(std::min(255, votes[b][label[a]] + 1));
        }
        std::vector<int> next = label;
        for (std::size_t t = 0; t < triangles; ++t)
            for (int l = 0; l < 6; ++l)
                if (l != label[t] && votes[t][l] >= 2 && votes[t][l] > votes[t][label[t]] && fits_axis(normal[t], l))
                    next[t] = l;
        label.swap(next);
    }
    for (int pass = 0; pass < kMergePasses; ++pass) merge_small(label, normal, pairs);
    return label;
}

// Small components join the neighbouring label they share the most edges with, where all of
// their triangles fit its axis.
void merge_small(std::vector<int>& label, const std::vector<Vec3>& normal,
                 const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
    const std::size_t triangles = label.size();
    const std::vector<std::uint32_t> id = components(std::vector<std::uint64_t>(label.begin(), label.end()), pairs);
    std::vector<std::size_t> size(triangles, 0);
    for (std::uint32_t c : id) ++size[c];
    // For each small component, the edges it shares with each neighbouring label.
    std::vector<std::array<std::uint32_t, 6>> shared(triangles, std::array<std::uint32_t, 6>{});
    for (const auto& [a, b] : pairs)
        if (id[a] != id[b]) {
            if (size[id[a]] < kSmallChart) ++shared[id[a]][label[b]];
            if (size[id[b]] < kSmallChart) ++shared[id[b]][label[a]];
        }
    std::vector<int> target(triangles, -1);
    for (std::size_t c = 0; c < triangles; ++c) {
        if (size[c] == 0 || size[c] >= kSmallChart) continue;
        int best = -1;
        for (int l = 0; l < 6; ++l)
            if (shared[c][l] > 0 && (best < 0 || shared[c][l] > shared[c][best])) best = l;
        target[c] = best;
    }
    // A component moves only if all of its triangles face the new axis closely enough.
    for (std::size_t t = 0; t < triangles; ++t)
        if (target[id[t]] >= 0 && !fits_axis(normal[t], target[id[t]])) target[id[t]] = -1;
    for (std::size_t t = 0; t < triangles; ++t)
        if (target[id[t]] >= 0) label[t] = target[id[t]];
}

// Whether two triangles of one plane overlap in their interiors (separating axis test on the six
// edge normals; touching along an edge or at a vertex is not overlap).
bool interiors_overlap(const std::array<std::array<double, 2>, 3>& p, const std::array<std::array<double, 2>, 3>& q) {
    double scale = 0;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 2; ++k)
            scale = std::max({scale, std::fabs(p[i][k] - p[0][k]), std::fabs(q[i][k] - q[0][k])});
    for (const auto* tri : {&p, &q})
        for (int i = 0; i < 3; ++i) {
            const auto &a = (*tri)[i], &b = (*tri)[(i + 1) % 3];
            const double nx = b[1] - a[1], ny = a[0] - b[0];
            const double l = std::sqrt(nx * nx + ny * ny);
            if (!(l > 0)) continue;
            double lo1 = 1e300, hi1 = -1e300, lo2 = 1e300, hi2 = -1e300;
            for (int j = 0; j < 3; ++j) {
                const double d1 = nx * p[j][0] + ny * p[j][1], d2 = nx * q[j][0] + ny * q[j][1];
                lo1 = std::min(lo1, d1);
                hi1 = std::max(hi1, d1);
                lo2 = std::min(lo2, d2);
                hi2 = std::max(hi2, d2);
            }
            if (std::min(hi1, hi2) - std::max(lo1, lo2) <= 1e-9 * scale * l) return false;
        }
    return true;
}

// Triangles of one chart (by id) whose projections overlap another of the same chart: for each
// overlapping pair, the later triangle. Candidate pairs come from a grid of cells; a pair is tested
// in the first cell the two bounding boxes share.
std::vector<std::uint32_t> overlapping(const TriangleMesh& mesh, const std::vector<int>& label,
                                       const std::vector<std::uint32_t>& id) {
    const std::size_t triangles = mesh.triangle_count();
    std::vector<std::array<std::array<double, 2>, 3>> uv(triangles);
    std::vector<std::array<double, 4>> box(triangles);
    double largest = 0, sum = 0;
    for (std::size_t t = 0; t < triangles; ++t) {
        for (int i = 0; i < 3; ++i) uv[t][i] = project(mesh.positions[mesh.indices[3 * t + i]], label[t]);
        box[t] = {std::min({uv[t][0][0], uv[t][1][0], uv[t][2][0]}), std::min({uv[t][0][1], uv[t][1][1], uv[t][2][1]}),
                  std::max({uv[t][0][0], uv[t][1][0], uv[t][2][0]}), std::max({uv[t][0][1], uv[t][1][1], uv[t][2][1]})};
        const double extent = std::max(box[t][2] - box[t][0], box[t][3] - box[t][1]);
        largest = std::max(largest, extent);
        sum += extent;
    }
    // Cells of twice the mean extent; no triangle spans more than 64 x 64 of them.
    const double cell = std::max(2 * sum / double(std::max<std::size_t>(triangles, 1)), largest / 64);
    if (!(cell > 0)) return {};
    auto cell_of = [&](double x) { return std::int64_t(std::floor(x / cell)); };
    struct Entry {
        std::uint32_t chart;
        std::int64_t cx, cy;
        std::uint32_t t;
    };
    std::vector<Entry> entries;
    for (std::uint32_t t = 0; t < triangles; ++t)
        for (std::int64_t cy = cell_of(box[t][1]); cy <= cell_of(box[t][3]); ++cy)
            for (std::int64_t cx = cell_of(box[t][0]); cx <= cell_of(box[t][2]); ++cx)
                entries.push_back({id[t], cx, cy, t});
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
        return std::tie(a.chart, a.cx, a.cy, a.t) < std::tie(b.chart, b.cx, b.cy, b.t);
    });
    std::vector<std::uint32_t> moved;
    for (std::size_t i = 0; i < entries.size();) {
        std::size_t j = i + 1;
        while (j < entries.size() && entries[j].chart == entries[i].chart && entries[j].cx == entries[i].cx &&
               entries[j].cy == entries[i].cy)
            ++j;
        for (std::size_t a = i; a < j; ++a)
            for (std::size_t b = a + 1; b < j; ++b) {
                const std::uint32_t s = entries[a].t, t = entries[b].t;
                if (cell_of(std::max(box[s][0], box[t][0])) != entries[i].cx ||
                    cell_of(std::max(box[s][1], box[t][1])) != entries[i].cy)
                    continue;  // tested in another cell, or the boxes do not meet
                if (box[s][0] >= box[t][2] || box[t][0] >= box[s][2] || box[s][1] >= box[t][3] ||
                    box[t][1] >= box[s][3])
                    continue;
                if (interiors_overlap(uv[s], uv[t])) moved.push_back(t);
            }
        i = j;
    }
    std::sort(moved.begin(), moved.end());
    moved.erase(std::unique(moved.begin(), moved.end()), moved.end());
    return moved;
}

// Charts: components of one label; where a chart's projection overlaps itself (it folds, or wraps
// around a triangle of another chart), the later triangle of each overlapping pair moves to a new
// generation, whose components are charts of their own, until nothing overlaps (a single triangle
// never does).
std::vector<std::uint32_t> split_overlaps(const TriangleMesh& mesh, const std::vector<int>& label,
                                          const std::vector<std::uint32_t>& initial,
                                          const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
    std::vector<std::uint64_t> key(initial.begin(), initial.end());
    for (std::uint64_t generation = 1;; ++generation) {
        std::vector<std::uint32_t> id = components(key, pairs);
        const std::vector<std::uint32_t> moved = overlapping(mesh, label, id);
        if (moved.empty()) return id;
        for (std::uint32_t t : moved) key[t] = (generation << 32) | std::uint64_t(label[t]);
    }
}
}  // namespace

void check_texture_size(int size, double bytes_per_texel, const std::string& option) {
    check_size_range(size, option);
    const double pages = double(sysconf(_SC_PHYS_PAGES)), page = double(sysconf(_SC_PAGESIZE));
    const double need = double(size) * double(size) * bytes_per_texel;
    if (pages > 0 && page > 0 && need > 0.5 * pages * page)
        throw Error(option + ": " + std::to_string(size) + " needs " + std::to_string(int(need / (1 << 20))) +
                    " MiB, more than half of this machine's memory");
}

int parse_texture_size(const std::string& text, const std::string& option) {
    if (text == "auto") return 0;
    std::size_t used = 0;
    long long n = 0;
    try {
        n = std::stoll(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != text.size()) throw Error(option + ": '" + text + "' is neither a number nor 'auto'");
    if (!is_power_of_two(n)) throw Error(option + ": '" + text + "' is not a power of two");
    if (n < kMinTextureSize || n > kMaxTextureSize)
        throw Error(option + ": '" + text + "' is outside " + std::to_string(kMinTextureSize) + ".." +
                    std::to_string(kMaxTextureSize));
    return int(n);
}

AtlasMesh build_atlas(const TriangleMesh& mesh, const AtlasOptions& options) {
    if (options.texture_size != 0) check_size_range(options.texture_size, "atlas texture size");
    if (options.texture_size == 0 && !(options.voxel_spacing > 0 && std::isfinite(options.voxel_spacing)))
        throw Error("atlas: the voxel spacing must be positive for an automatic texture size");
    const int largest = options.texture_size ? options.texture_size : kAutoMax;
    if (options.gutter < 0 || options.gutter > largest / 4)
        throw Error("atlas: gutter " + std::to_string(options.gutter) + " is outside 0.." +
                    std::to_string(largest / 4));
    for (const Vec3f& p : mesh.positions)
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            throw Error("atlas: a vertex position is not finite");
    const std::size_t triangles = mesh.triangle_count();
    for (std::uint32_t i : mesh.indices)
        if (i >= mesh.positions.size()) throw Error("atlas: a triangle index is out of range");

    const auto pairs = edge_pairs(mesh);
    const std::vector<int> label = chart_labels(mesh, pairs);
    const std::vector<std::uint32_t> chart_of =
        split_overlaps(mesh, label, components(std::vector<std::uint64_t>(label.begin(), label.end()), pairs), pairs);

    // The extent of each chart in its plane.
    AtlasMesh out;
    out.chart = chart_of;
    std::vector<Chart> charts;
    for (std::size_t t = 0; t < triangles; ++t) {
        if (chart_of[t] == charts.size()) charts.push_back({label[t]});
        Chart& chart = charts[chart_of[t]];
        for (int i = 0; i < 3; ++i) {
            const auto q = project(mesh.positions[mesh.indices[3 * t + i]], chart.label);
            for (int k = 0; k < 2; ++k) {
                chart.lo[k] = std::min(chart.lo[k], q[k]);
                chart.hi[k] = std::max(chart.hi[k], q[k]);
            }
        }
    }
    out.charts = int(charts.size());

    // The texture size and the common density.
    std::vector<stbrp_rect> rects;
    int size = options.texture_size;
    double s = 0;
    if (size != 0) {
        s = fit_density(charts, size, options.gutter, rects);
    } else if (triangles == 0) {
        size = kAutoMin;
    } else {
        const double wanted = 2.0 / options.voxel_spacing;
        for (size = kAutoMin;; size *= 2) {
            s = fit_density(charts, size, options.gutter, rects);
            if (s >= wanted || size == kAutoMax) break;
        }
    }
    if (triangles > 0 && rects.empty())
        throw Error("atlas: " + std::to_string(charts.size()) + " charts do not fit a " + std::to_string(size) +
                    "^2 texture");
    out.texture_size = size;
    out.texels_per_unit = s;

    // UVs: the footprint sits centred in its rectangle after gutter / 2 texels; image rows run
    // down, so the chart's v axis is mirrored to keep it unmirrored seen from outside.
    std::vector<std::array<double, 2>> origin(charts.size());  // texel coordinates of (lo_u, hi_v)
    const int lead = options.gutter / 2;
    for (std::size_t c = 0; c < charts.size(); ++c) {
        const Chart& chart = charts[c];
        for (int k = 0; k < 2; ++k) {
            const double footprint = (chart.hi[k] - chart.lo[k]) * s;
            const double centring = 0.5 * (std::ceil(footprint) + 1 - footprint);
            origin[c][k] = (k == 0 ? rects[c].x : rects[c].y) + lead + centring;
        }
    }
    std::unordered_map<std::uint64_t, std::uint32_t> vertex_of;  // (source vertex, chart) -> vertex
    vertex_of.reserve(mesh.vertex_count() + mesh.vertex_count() / 4);
    const bool has_normals = mesh.normals.size() == mesh.positions.size();
    out.mesh.indices.resize(mesh.indices.size());
    double fill = 0;
    for (std::size_t t = 0; t < triangles; ++t) {
        const std::uint32_t c = out.chart[t];
        const Chart& chart = charts[c];
        for (int i = 0; i < 3; ++i) {
            const std::uint32_t v = mesh.indices[3 * t + i];
            const auto [it, added] = vertex_of.try_emplace((std::uint64_t(v) << 32) | c, 0u);
            if (added) {
                it->second = std::uint32_t(out.mesh.positions.size());
                out.mesh.positions.push_back(mesh.positions[v]);
                if (has_normals) out.mesh.normals.push_back(mesh.normals[v]);
                out.source_vertex.push_back(v);
                const auto q = project(mesh.positions[v], chart.label);
                const double x = origin[c][0] + (q[0] - chart.lo[0]) * s;
                const double y = origin[c][1] + (chart.hi[1] - q[1]) * s;
                out.uvs.push_back({float(x / size), float(y / size)});
            }
            out.mesh.indices[3 * t + i] = it->second;
        }
        const Vec2f &a = out.uvs[out.mesh.indices[3 * t]], &b = out.uvs[out.mesh.indices[3 * t + 1]],
                    &d = out.uvs[out.mesh.indices[3 * t + 2]];
        fill += 0.5 * std::fabs((double(b[0]) - a[0]) * (double(d[1]) - a[1]) -
                                (double(b[1]) - a[1]) * (double(d[0]) - a[0]));
    }
    out.fill = fill;
    return out;
}

}  // namespace isokit
