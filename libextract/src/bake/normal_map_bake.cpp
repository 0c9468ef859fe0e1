#include "isokit/bake/normal_map_bake.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "isokit/error.hpp"
#include "isokit/metrics/timer.hpp"

// Static, as in render/src/image.cpp: the library cannot link the renderer's copy (render depends on
// the library), and a static copy cannot clash with tinygltf's.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace isokit {

namespace {

constexpr int kBand = 8;        // texel rows per parallel task
constexpr double kMinZ = 0.01;  // tangent-space z floor: blue stays above 127

// The trilinear interpolant of the voxel values, with its derivative, at a world point (clamped to
// the grid as GradientField clamps).
template <class T>
struct TrilinearValue {
    VolumeView<T> view;
    Vec3 origin, spacing;

    double at(const Vec3& p) const {
        std::size_t i0[3], i1[3];
        double t[3];
        for (int a = 0; a < 3; ++a) {
            const double n = double(view.dims[a]);
            double u = (p[a] - origin[a]) / spacing[a];
            if (!(u >= 0)) u = 0;
            if (u > n - 1) u = n - 1;
            double f = std::floor(u);
            if (f >= n - 1) f = std::max(0.0, n - 2);
            i0[a] = std::size_t(f);
            i1[a] = std::min(i0[a] + 1, view.dims[a] - 1);
            t[a] = std::clamp(u - f, 0.0, 1.0);
        }
        auto v = [&](int c) { return view.value(c & 1 ? i1[0] : i0[0], c & 2 ? i1[1] : i0[1], c & 4 ? i1[2] : i0[2]); };
        auto lerp = [](double a, double b, double s) { return (1 - s) * a + s * b; };
        const double x00 = lerp(v(0), v(1), t[0]), x10 = lerp(v(2), v(3), t[0]);
        const double x01 = lerp(v(4), v(5), t[0]), x11 = lerp(v(6), v(7), t[0]);
        return lerp(lerp(x00, x10, t[1]), lerp(x01, x11, t[1]), t[2]);
    }
};

struct SurfaceHit {
    Vec3 point;
    double offset = 0;  // signed distance along the direction
    bool found = false;
};

// The crossing of value == iso nearest to p along the line p + t d, |t| <= reach, where values fall
// along d: steps of `step` outwards on both sides until such a sign change, then Illinois regula
// falsi inside the bracket.
// Without a crossing, the sampled point of smallest |value - iso|. Never NaN: d is unit.
template <class F>
SurfaceHit find_surface(const F& f, const Vec3& p, const Vec3& d, double reach, double step, double iso) {
    const double f0 = f.at(p) - iso;
    SurfaceHit best{p, 0, f0 == 0};
    if (f0 == 0) return best;
    double best_abs = std::abs(f0);
    double prev_t[2] = {0, 0}, prev_f[2] = {f0, f0};
    const int steps = std::max(1, int(std::ceil(reach / step)));
    // Values fall along the normal, so from a point above iso the surface is most likely ahead.
    const double ahead = f0 > 0 ? 1 : -1;
    for (int k = 1; k <= steps; ++k) {
        for (int side = 0; side < 2; ++side) {
            const double t = (side ? -ahead : ahead) * std::min(reach, k * step);
            const double ft = f.at(p + t * d) - iso;
            if (std::abs(ft) < best_abs) best_abs = std::abs(ft), best = {p + t * d, t, false};
            // Only a crossing of the surface's own orientation counts: values fall along +d (from
            // above iso to below going ahead, from below to above going back). Where a coarse face
            // bridges a fold, the nearer wall facing the other way is not the surface it stands for.
            const bool front = t > 0 ? (prev_f[side] > 0 && ft <= 0) : (prev_f[side] <= 0 && ft > 0);
            if (front) {
                double a = prev_t[side], fa = prev_f[side], b = t, fb = ft;
                int stale = 0;
                for (int it = 0; it < 40 && std::abs(b - a) > 1e-3 * step;
                     ++it) {  // 1/2000 voxel: far below what 8 bits resolve
                    const double c = (a * fb - b * fa) / (fb - fa);
                    const double fc = f.at(p + c * d) - iso;
                    if (fc == 0) {
                        a = b = c;
                        fa = fb = 0;
                        break;
                    }
                    if ((fc <= 0) == (fb <= 0)) {
                        b = c, fb = fc;
                        if (++stale >= 2) fa *= 0.5;  // Illinois: keep the old end moving
                    } else {
                        a = b, fa = fb, b = c, fb = fc, stale = 0;
                    }
                }
                const double c = std::abs(fa) < std::abs(fb) ? a : b;
                return {p + c * d, c, true};
            }
            prev_t[side] = t, prev_f[side] = ft;
        }
    }
    return best;
}

double min_spacing(const Volume& v) { return std::min({v.spacing[0], v.spacing[1], v.spacing[2]}); }

Vec3 normalized(const Vec3& v) {
    const double l = length(v);
    return l > 0 && std::isfinite(l) ? (1 / l) * v : Vec3{0, 0, 0};
}

// The interpolated frame at barycentric b of triangle tri, as a glTF client builds it.
struct Frame {
    Vec3 p, t, b, n;
};

Frame frame_at(const BakeMesh& m, std::size_t tri, const double bary[3]) {
    const TriangleMesh& mesh = *m.mesh;
    Frame f{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    double w = 1;
    for (int c = 0; c < 3; ++c) {
        const std::uint32_t v = mesh.indices[3 * tri + c];
        const Vec4f& tg = (*m.tangents)[v];
        f.p = f.p + bary[c] * to_double(mesh.positions[v]);
        f.n = f.n + bary[c] * to_double(mesh.normals[v]);
        f.t = f.t + bary[c] * Vec3{tg[0], tg[1], tg[2]};
        w = tg[3] < 0 ? -1 : 1;
    }
    f.n = normalized(f.n);
    f.t = normalized(f.t);
    f.b = w * normalized(cross(f.n, f.t));
    return f;
}

// The filter's unit normal at a point; the fallback where the gradient vanishes.
Vec3 filter_normal(GradientCache& cache, const Vec3& p, const Vec3& fallback) {
    const Vec3 g = cache.interpolate(p);
    const Vec3 n = normalized(-1.0 * g);
    return n == Vec3{0, 0, 0} ? fallback : n;
}

// Tangent-space vector t with normalize(t.x T + t.y B + t.z N) = n: the frame's inverse applied to n.
Vec3 to_tangent_space(const Frame& f, const Vec3& n) {
    const Mat3 m{{{f.t[0], f.b[0], f.n[0]}, {f.t[1], f.b[1], f.n[1]}, {f.t[2], f.b[2], f.n[2]}}};
    const double det = determinant(m);
    Vec3 t = std::abs(det) > 1e-9 ? normalized(inverse(m) * n) : Vec3{0, 0, 1};
    if (!(t[2] >= kMinZ)) {
        const double xy = std::hypot(t[0], t[1]);
        const double s = xy > 0 ? std::sqrt(1 - kMinZ * kMinZ) / xy : 0;
        t = {t[0] * s, t[1] * s, kMinZ};
    }
    return t;
}

std::uint8_t encode(double x) { return std::uint8_t(std::lround(std::clamp((x * 0.5 + 0.5) * 255.0, 0.0, 255.0))); }

// Point of triangle (a, b, c) nearest to q (2-D) as barycentric coordinates, and its distance.
double nearest_in_triangle(const double q[2], const double a[2], const double b[2], const double c[2], double bary[3]) {
    const double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (area != 0) {
        const double l1 = ((b[0] - q[0]) * (c[1] - q[1]) - (b[1] - q[1]) * (c[0] - q[0])) / area;
        const double l2 = ((c[0] - q[0]) * (a[1] - q[1]) - (c[1] - q[1]) * (a[0] - q[0])) / area;
        const double l3 = 1 - l1 - l2;
        if (l1 >= 0 && l2 >= 0 && l3 >= 0) {
            bary[0] = l1, bary[1] = l2, bary[2] = l3;
            return 0;
        }
    }
    double best = std::numeric_limits<double>::infinity();
    const double* p[3] = {a, b, c};
    for (int e = 0; e < 3; ++e) {
        const double* u = p[e];
        const double* v = p[(e + 1) % 3];
        const double dx = v[0] - u[0], dy = v[1] - u[1], len2 = dx * dx + dy * dy;
        const double s = len2 > 0 ? std::clamp(((q[0] - u[0]) * dx + (q[1] - u[1]) * dy) / len2, 0.0, 1.0) : 0.0;
        const double ex = u[0] + s * dx - q[0], ey = u[1] + s * dy - q[1], d = std::sqrt(ex * ex + ey * ey);
        if (d < best) {
            best = d;
            bary[e] = 1 - s, bary[(e + 1) % 3] = s, bary[(e + 2) % 3] = 0;
        }
    }
    return best;
}

void check_mesh(const BakeMesh& m) {
    if (!m.mesh || !m.uvs || !m.tangents) throw Error("bake: mesh, uvs and tangents are required");
    if (m.uvs->size() != m.mesh->vertex_count() || m.tangents->size() != m.mesh->vertex_count() ||
        m.mesh->normals.size() != m.mesh->vertex_count())
        throw Error("bake: positions, normals, uvs and tangents must have one entry per vertex");
}

// A triangle's UVs in texel units (texel x covers [x, x + 1)) and their bounding box.
struct TexelTriangle {
    double uv[3][2];
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
};

TexelTriangle texel_triangle(const BakeMesh& m, std::size_t tri, int size) {
    TexelTriangle t;
    for (int c = 0; c < 3; ++c)
        for (int a = 0; a < 2; ++a) {
            t.uv[c][a] = double((*m.uvs)[m.mesh->indices[3 * tri + c]][a]) * size;
            t.lo[a] = std::min(t.lo[a], t.uv[c][a]), t.hi[a] = std::max(t.hi[a], t.uv[c][a]);
        }
    return t;
}

template <class Work>
void run_parallel(int threads, Work&& work) {
    if (threads < 0) throw Error("bake: threads must be >= 0");
    if (threads > 0) tbb::task_arena(threads).execute(work);
    else work();
}

// work(band, f, cache) for every band in 0..bands, in parallel on `threads` (0: all cores): f is
// the trilinear value field of the field's volume, cache a gradient cache of the running thread.
template <class Work>
void for_each_band(const GradientField& field, std::size_t bands, int threads, Work&& work) {
    const Volume& vol = field.volume();
    visit(vol, [&](auto view) {
        using T = std::decay_t<decltype(view.raw(0, 0, 0))>;
        const TrilinearValue<T> f{view, vol.origin, vol.spacing};
        tbb::enumerable_thread_specific<GradientCache> caches([&] { return GradientCache(field); });
        run_parallel(threads, [&] {
            tbb::parallel_for(std::size_t(0), bands, [&](std::size_t band) { work(band, f, caches.local()); });
        });
    });
}

// Triangles per band of kBand rows, in triangle order, over texel rows touched within `reach` texels.
std::vector<std::vector<std::uint32_t>> bin_triangles(const BakeMesh& m, int size, double reach) {
    const int bands = (size + kBand - 1) / kBand;
    std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(bands));
    for (std::size_t t = 0; t < m.mesh->triangle_count(); ++t) {
        const TexelTriangle tt = texel_triangle(m, t, size);
        const int b0 = std::clamp(int(std::floor((tt.lo[1] - reach) / kBand)), 0, bands - 1);
        const int b1 = std::clamp(int(std::floor((tt.hi[1] + reach) / kBand)), 0, bands - 1);
        for (int b = b0; b <= b1; ++b) bins[std::size_t(b)].push_back(std::uint32_t(t));
    }
    return bins;
}

// Fills the texels with mask 0: `rings` rings of neighbour averages, then pull-push (each empty
// texel takes the average of its defined children in the next coarser level, recursively).
void dilate(std::vector<Vec3>& texel, std::vector<char>& mask, int size, int rings) {
    for (int r = 0; r < rings; ++r) {
        std::vector<char> next = mask;
        bool grew = false;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const std::size_t i = std::size_t(y) * size + x;
                if (mask[i]) continue;
                Vec3 sum{0, 0, 0};
                int n = 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int xx = x + dx, yy = y + dy;
                        if (xx < 0 || yy < 0 || xx >= size || yy >= size) continue;
                        const std::size_t j = std::size_t(yy) * size + xx;
                        if (mask[j]) sum = sum + texel[j], ++n;
                    }
                if (n) texel[i] = normalized(sum), next[i] = 1, grew = true;
            }
        mask.swap(next);
        if (!grew) break;
    }
    // Pull: a pyramid of averages of the defined texels.
    std::vector<std::vector<Vec3>> level{texel};
    std::vector<std::vector<char>> defined{mask};
    std::vector<int> side{size};
    while (side.back() > 1) {
        const int s = side.back() / 2;
        std::vector<Vec3> v(std::size_t(s) * s, Vec3{0, 0, 0});
        std::vector<char> d(std::size_t(s) * s, 0);
        for (int y = 0; y < s; ++y)
            for (int x = 0; x < s; ++x) {
                Vec3 sum{0, 0, 0};
                for (int c = 0; c < 4; ++c) {
                    const std::size_t j = std::size_t(2 * y + c / 2) * side.back() + 2 * x + c % 2;
                    if (defined.back()[j]) sum = sum + level.back()[j];
                }
                const Vec3 n = normalized(sum);
                if (n != Vec3{0, 0, 0}) v[std::size_t(y) * s + x] = n, d[std::size_t(y) * s + x] = 1;
            }
        level.push_back(std::move(v));
        defined.push_back(std::move(d));
        side.push_back(s);
    }
    if (!defined.back()[0]) level.back()[0] = {0, 0, 1}, defined.back()[0] = 1;
    // Push: undefined texels take their parent's value, from the top down.
    for (std::size_t l = level.size() - 1; l-- > 0;) {
        const int s = side[l];
        for (int y = 0; y < s; ++y)
            for (int x = 0; x < s; ++x) {
                const std::size_t i = std::size_t(y) * s + x;
                if (!defined[l][i])
                    level[l][i] = level[l + 1][std::size_t(y / 2) * side[l + 1] + x / 2], defined[l][i] = 1;
            }
    }
    texel.swap(level[0]);
}

}  // namespace

double bake_search_distance(const TriangleMesh& coarse, const GradientField& field, double iso) {
    const Volume& v = field.volume();
    const double h = min_spacing(v);
    return visit(v, [&](auto view) {
        using T = std::decay_t<decltype(view.raw(0, 0, 0))>;
        const TrilinearValue<T> f{view, v.origin, v.spacing};
        std::vector<double> offsets;
        for (std::size_t t = 0; t < coarse.triangle_count(); ++t) {
            Vec3 p[3];
            for (int c = 0; c < 3; ++c) p[c] = to_double(coarse.positions[coarse.indices[3 * t + c]]);
            const Vec3 n = normalized(cross(p[1] - p[0], p[2] - p[0]));
            if (n == Vec3{0, 0, 0}) continue;
            const double edge = std::max({length(p[1] - p[0]), length(p[2] - p[1]), length(p[0] - p[2])});
            const Vec3 probes[4] = {(1.0 / 3) * (p[0] + p[1] + p[2]), 0.5 * (p[0] + p[1]), 0.5 * (p[1] + p[2]),
                                    0.5 * (p[2] + p[0])};
            for (const Vec3& q : probes) {
                const SurfaceHit hit = find_surface(f, q, n, edge, 0.5 * h, iso);
                if (hit.found) offsets.push_back(std::abs(hit.offset));
            }
        }
        // The 99th percentile, not the largest: a probe on a thin part may reach the next sheet.
        if (offsets.empty()) return 2 * h;
        const auto q = offsets.begin() + std::ptrdiff_t(0.99 * double(offsets.size() - 1));
        std::nth_element(offsets.begin(), q, offsets.end());
        return std::max(2 * *q, 2 * h);
    });
}

NormalMap bake_normal_map(const BakeMesh& m, const GradientField& field, double iso, const BakeOptions& o,
                          BakeStats* stats) {
    check_mesh(m);
    if (o.size < 1 || (o.size & (o.size - 1))) throw Error("bake: the texture size must be a power of two");
    if (o.supersample < 1 || o.supersample > 8)
        throw Error("bake: supersample " + std::to_string(o.supersample) + " is outside 1..8");
    if (!(o.search_distance > 0) || !std::isfinite(o.search_distance))
        throw Error("bake: the search distance must be finite and > 0");
    const Timer timer;
    const int size = o.size, K = o.supersample;
    const std::size_t texels = std::size_t(size) * size;
    const Volume& vol = field.volume();
    const double step = 0.5 * min_spacing(vol);
    constexpr double kCover = 0.70710678118654752;  // half a texel diagonal
    const auto bins = bin_triangles(m, size, 1.0);

    std::vector<Vec3> value(texels, Vec3{0, 0, 0});
    std::vector<char> mask(texels, 0);
    struct Counts {
        std::size_t texels = 0, samples = 0, misses = 0;
        double max_offset = 0;
    };
    std::vector<Counts> band_counts(bins.size());

    // Each band's sample buffers, kept per thread: fresh ones per band cost page faults.
    struct Samples {
        std::vector<double> dist;
        std::vector<std::uint32_t> owner;
        std::vector<float> bary;
    };
    tbb::enumerable_thread_specific<Samples> buffers;
    for_each_band(field, bins.size(), o.threads, [&](std::size_t band, const auto& f, GradientCache& cache) {
        const int y0 = int(band) * kBand, y1 = std::min(size, y0 + kBand);
        const std::size_t per_row = std::size_t(size) * K * K;
        Samples& buffer = buffers.local();
        std::vector<double>& dist = buffer.dist;
        std::vector<std::uint32_t>& owner = buffer.owner;
        std::vector<float>& bary = buffer.bary;
        dist.assign(std::size_t(y1 - y0) * per_row, std::numeric_limits<double>::infinity());
        owner.assign(dist.size(), ~0u);
        bary.resize(dist.size() * 3);
        for (const std::uint32_t tri : bins[band]) {
            const TexelTriangle tt = texel_triangle(m, tri, size);
            const auto& uv = tt.uv;
            const double *lo = tt.lo, *hi = tt.hi;
            const int x0 = std::max(0, int(std::floor(lo[0] - kCover))),
                      x1 = std::min(size - 1, int(std::floor(hi[0] + kCover)));
            const int ya = std::max(y0, int(std::floor(lo[1] - kCover))),
                      yb = std::min(y1 - 1, int(std::floor(hi[1] + kCover)));
            for (int y = ya; y <= yb; ++y)
                for (int x = x0; x <= x1; ++x) {
                    double b[3];
                    const double centre[2] = {x + 0.5, y + 0.5};
                    if (nearest_in_triangle(centre, uv[0], uv[1], uv[2], b) > kCover) continue;
                    for (int s = 0; s < K * K; ++s) {
                        const double q[2] = {x + (s % K + 0.5) / K, y + (s / K + 0.5) / K};
                        const double d = nearest_in_triangle(q, uv[0], uv[1], uv[2], b);
                        const std::size_t i = std::size_t(y - y0) * per_row + std::size_t(x) * K * K + s;
                        if (d < dist[i]) {
                            dist[i] = d, owner[i] = tri;
                            for (int c = 0; c < 3; ++c) bary[3 * i + c] = float(b[c]);
                        }
                    }
                }
        }
        Counts& counts = band_counts[band];
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < size; ++x) {
                Vec3 sum{0, 0, 0};
                bool any = false;
                for (int s = 0; s < K * K; ++s) {
                    const std::size_t i = std::size_t(y - y0) * per_row + std::size_t(x) * K * K + s;
                    if (owner[i] == ~0u) continue;
                    const double b[3] = {bary[3 * i], bary[3 * i + 1], bary[3 * i + 2]};
                    const Frame fr = frame_at(m, owner[i], b);
                    const SurfaceHit hit = find_surface(f, fr.p, fr.n, o.search_distance, step, iso);
                    ++counts.samples;
                    if (!hit.found) ++counts.misses;
                    counts.max_offset = std::max(counts.max_offset, std::abs(hit.offset));
                    sum = sum + to_tangent_space(fr, filter_normal(cache, hit.point, fr.n));
                    any = true;
                }
                if (!any) continue;
                const std::size_t t = std::size_t(y) * size + x;
                value[t] = normalized(sum);
                if (value[t] == Vec3{0, 0, 0}) value[t] = {0, 0, 1};
                mask[t] = 1;
                ++counts.texels;
            }
    });

    BakeStats st;
    for (const Counts& c : band_counts) {
        st.texels += c.texels, st.samples += c.samples, st.misses += c.misses;
        st.max_offset = std::max(st.max_offset, c.max_offset);
    }
    dilate(value, mask, size, o.dilation_rings);
    NormalMap map{size, std::vector<std::uint8_t>(texels * 3)};
    for (std::size_t t = 0; t < texels; ++t) {
        Vec3 v = value[t];
        if (!(v[2] >= kMinZ)) v = to_tangent_space(Frame{{}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, v);
        for (int c = 0; c < 3; ++c) map.rgb[3 * t + c] = encode(v[c]);
    }
    st.seconds = timer.seconds();
    if (stats) *stats = st;
    return map;
}

std::vector<std::uint8_t> encode_png(const NormalMap& map) {
    std::vector<std::uint8_t> out;
    auto sink = [](void* ctx, void* data, int n) {
        auto* v = static_cast<std::vector<std::uint8_t>*>(ctx);
        v->insert(v->end(), static_cast<std::uint8_t*>(data), static_cast<std::uint8_t*>(data) + n);
    };
    if (!stbi_write_png_to_func(sink, &out, map.size, map.size, 3, map.rgb.data(), map.size * 3))
        throw Error("bake: PNG encoding of the normal map failed");
    return out;
}

NormalMapError normal_map_error(const BakeMesh& m, const NormalMap& map, const GradientField& field, double iso,
                                const NormalMapErrorOptions& o) {
    check_mesh(m);
    const int size = map.size;
    if (size < 1 || map.rgb.size() != std::size_t(size) * size * 3) throw Error("bake: the normal map is malformed");
    if (!(o.search_distance > 0)) throw Error("bake: the search distance must be > 0");
    const Volume& vol = field.volume();
    const double step = 0.5 * min_spacing(vol);
    const auto bins = bin_triangles(m, size, 0.0);
    // Every stride-th texel row and column: at most max_samples texels in all.
    const std::size_t stride = std::max<std::size_t>(
        1, std::size_t(std::ceil(std::sqrt(double(size) * size / double(std::max<std::size_t>(1, o.max_samples))))));

    // Bilinear fetch of the decoded texels, clamp to edge (texel centres at half-integers).
    auto fetch = [&](double u, double v) {
        const double x = u * size - 0.5, y = v * size - 0.5;
        const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
        const double fx = x - x0, fy = y - y0;
        Vec3 r{0, 0, 0};
        for (int c = 0; c < 4; ++c) {
            const int xx = std::clamp(x0 + c % 2, 0, size - 1), yy = std::clamp(y0 + c / 2, 0, size - 1);
            const double w = (c % 2 ? fx : 1 - fx) * (c / 2 ? fy : 1 - fy);
            const std::uint8_t* p = &map.rgb[(std::size_t(yy) * size + xx) * 3];
            r = r + w * Vec3{p[0] / 255.0 * 2 - 1, p[1] / 255.0 * 2 - 1, p[2] / 255.0 * 2 - 1};
        }
        return r;
    };

    struct Angles {
        std::vector<double> map, plain, truth_map, truth_plain;
    };
    std::vector<Angles> per_band(bins.size());
    for_each_band(field, bins.size(), o.threads, [&](std::size_t band, const auto& f, GradientCache& cache) {
        Angles& out = per_band[band];
        const int y0 = int(band) * kBand, y1 = std::min(size, y0 + kBand);
        std::vector<char> done(std::size_t(y1 - y0) * size, 0);
        for (const std::uint32_t tri : bins[band]) {
            const TexelTriangle tt = texel_triangle(m, tri, size);
            const auto& uv = tt.uv;
            const double *lo = tt.lo, *hi = tt.hi;
            const int st = int(stride);
            const int xa = std::max(0, int(std::floor(lo[0])) / st * st), xb = std::min(size - 1, int(hi[0]));
            const int ya = std::max(y0, int(std::floor(lo[1]))), yb = std::min(y1 - 1, int(hi[1]));
            for (int y = ya; y <= yb; ++y) {
                if (y % st) continue;
                for (int x = xa; x <= xb; x += st) {
                    const std::size_t i = std::size_t(y - y0) * size + x;
                    double b[3];
                    const double q[2] = {x + 0.5, y + 0.5};
                    if (done[i] || nearest_in_triangle(q, uv[0], uv[1], uv[2], b) > 0) continue;
                    done[i] = 1;
                    const Frame fr = frame_at(m, tri, b);
                    const SurfaceHit hit = find_surface(f, fr.p, fr.n, o.search_distance, step, iso);
                    const Vec3 want = filter_normal(cache, hit.point, fr.n);
                    const Vec3 t = fetch(q[0] / size, q[1] / size);
                    const Vec3 shown = normalized(t[0] * fr.t + t[1] * fr.b + t[2] * fr.n);
                    out.map.push_back(angle_degrees(shown, want));
                    out.plain.push_back(angle_degrees(fr.n, want));
                    if (o.truth) {
                        const Vec3 truth = o.truth(hit.point);
                        out.truth_map.push_back(angle_degrees(shown, truth));
                        out.truth_plain.push_back(angle_degrees(fr.n, truth));
                    }
                }
            }
        }
    });
    Angles all;
    for (Angles& a : per_band) {
        all.map.insert(all.map.end(), a.map.begin(), a.map.end());
        all.plain.insert(all.plain.end(), a.plain.begin(), a.plain.end());
        all.truth_map.insert(all.truth_map.end(), a.truth_map.begin(), a.truth_map.end());
        all.truth_plain.insert(all.truth_plain.end(), a.truth_plain.begin(), a.truth_plain.end());
    }
    NormalMapError r;
    r.samples = all.map.size();
    r.error = summarize(std::move(all.map));
    r.error_without_map = summarize(std::move(all.plain));
    if (o.truth) {
        r.truth_error = summarize(std::move(all.truth_map));
        r.truth_error_without_map = summarize(std::move(all.truth_plain));
    }
    return r;
}

}  // namespace isokit
