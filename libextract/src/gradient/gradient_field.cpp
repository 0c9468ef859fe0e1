#include "isokit/gradient/gradient_field.hpp"

#include <algorithm>
#include <cmath>

#include "isokit/error.hpp"

namespace isokit {

namespace {

inline std::size_t clamp_index(std::ptrdiff_t i, std::size_t n) {
    // Border policy: clamp the index, so outside the volume the border voxel repeats. A border row
    // then gets a one-sided estimate of the slope instead of a spike from zero padding.
    return static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(i, 0, static_cast<std::ptrdiff_t>(n) - 1));
}

// Coefficients c[m + r] = h(-m) / spacing * scale, so that g = sum_m c[m + r] v(i + m): the paper's
// convolution sum_m h(-m) v(i+m) folded with the axis spacing (physical units) and the value scale.
std::vector<double> fold(const Kernel& k, double factor) {
    std::vector<double> c(k.taps.size());
    const int r = k.radius();
    for (int m = -r; m <= r; ++m) c[static_cast<std::size_t>(m + r)] = k.at(-m) * factor;
    return c;
}

struct Prepared {
    std::vector<double> deriv[3];  // folded derivative taps per axis
    std::vector<double> smooth;    // folded smoothing taps (symmetric kernels), empty for identity
    std::array<std::array<std::array<double, 3>, 3>, 3> stencil{};
    double stencil_factor[3] = {1, 1, 1};
    bool separable = true;
    // The whole 3-D operator of each component as mirrored pairs: g_a = sum w (v[c + plus] - v[c + minus])
    // with linear offsets, for points whose neighbourhood lies inside the volume (no clamping needed).
    struct Pairs {
        std::vector<std::ptrdiff_t> plus, minus;
        std::vector<double> weight;
    } pairs[3];
    std::size_t reach = 0;
};

// Flattens a separable operator (derivative along a, smoothing across) or the stencil into pairs.
void build_pairs(Prepared& p, const Dims& dims) {
    const std::ptrdiff_t stride[3] = {1, static_cast<std::ptrdiff_t>(dims[0]),
                                      static_cast<std::ptrdiff_t>(dims[0] * dims[1])};
    for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, e = (a + 2) % 3;
        auto& out = p.pairs[a];
        if (p.separable) {
            const std::ptrdiff_t rd = static_cast<std::ptrdiff_t>(p.deriv[a].size() / 2);
            const std::ptrdiff_t rs = static_cast<std::ptrdiff_t>(p.smooth.size() / 2);
            p.reach = static_cast<std::size_t>(std::max(rd, rs));
            for (std::ptrdiff_t l = -rs; l <= rs; ++l)
                for (std::ptrdiff_t q = -rs; q <= rs; ++q)
                    for (std::ptrdiff_t m = 1; m <= rd; ++m) {
                        const double w = p.smooth[q + rs] * p.smooth[l + rs] * p.deriv[a][m + rd];
                        if (w == 0) continue;
                        const std::ptrdiff_t across = q * stride[b] + l * stride[e];
                        out.plus.push_back(across + m * stride[a]);
                        out.minus.push_back(across - m * stride[a]);
                        out.weight.push_back(w);
                    }
        } else {
            p.reach = 1;
            // stencil[e][q][2]: weight of the +1 neighbour along the component's axis, at cross offsets.
            for (int e2 = 0; e2 < 3; ++e2)
                for (int q = 0; q < 3; ++q) {
                    const double w = p.stencil[e2][q][2] * p.stencil_factor[a];
                    if (w == 0) continue;
                    // The x operator's (y, z) roles go to the two other axes of component a, in the same
                    // order the clamped path uses: x -> (y: q, z: e2), y -> (x: q, z: e2), z -> (x: q, y: e2).
                    const int qa = a == 0 ? 1 : 0, ea = a == 2 ? 1 : 2;
                    const std::ptrdiff_t across = (q - 1) * stride[qa] + (e2 - 1) * stride[ea];
                    out.plus.push_back(across + stride[a]);
                    out.minus.push_back(across - stride[a]);
                    out.weight.push_back(w);
                }
        }
    }
}

template <class T>
bool pairs_fit(const VolumeView<T>& v, const Prepared& p, std::size_t i, std::size_t j, std::size_t k) {
    const std::size_t r = p.reach;
    return i >= r && j >= r && k >= r && i + r < v.dims[0] && j + r < v.dims[1] && k + r < v.dims[2];
}

template <class T>
Vec3 pairs_eval(const VolumeView<T>& v, const Prepared& p, std::size_t i, std::size_t j, std::size_t k) {
    const T* c = v.data + i + v.sy * j + v.sz * k;
    Vec3 g{0, 0, 0};
    for (int a = 0; a < 3; ++a) {
        const auto& pa = p.pairs[a];
        double s = 0;
        for (std::size_t t = 0; t < pa.weight.size(); ++t)
            s += pa.weight[t] * (static_cast<double>(c[pa.plus[t]]) - static_cast<double>(c[pa.minus[t]]));
        g[a] = s;
    }
    return g;
}

template <class T>
Vec3 separable_identity(const VolumeView<T>& v, const Prepared& p, std::size_t i, std::size_t j, std::size_t k) {
    Vec3 g{0, 0, 0};
    const std::size_t n[3] = {v.dims[0], v.dims[1], v.dims[2]};
    const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(p.deriv[0].size() / 2);
    const std::ptrdiff_t c[3] = {static_cast<std::ptrdiff_t>(i), static_cast<std::ptrdiff_t>(j),
                                 static_cast<std::ptrdiff_t>(k)};
    const bool interior[3] = {c[0] >= r && c[0] + r < std::ptrdiff_t(n[0]),
                              c[1] >= r && c[1] + r < std::ptrdiff_t(n[1]),
                              c[2] >= r && c[2] + r < std::ptrdiff_t(n[2])};
    const std::size_t stride[3] = {1, v.sy, v.sz};
    const std::size_t centre = i + v.sy * j + v.sz * k;
    for (int a = 0; a < 3; ++a) {
        const double* taps = p.deriv[a].data();
        double s = 0;
        // Derivative taps are odd-symmetric: sum c_m (v(i+m) - v(i-m)) over m > 0 halves the work and
        // gives exactly zero on constant runs (a plain sum of +-c v terms leaves rounding residue).
        if (interior[a]) {
            const T* mid = v.data + centre;
            const std::ptrdiff_t st = static_cast<std::ptrdiff_t>(stride[a]);
            for (std::ptrdiff_t m = 1; m <= r; ++m)
                s += taps[r + m] * (static_cast<double>(mid[m * st]) - static_cast<double>(mid[-m * st]));
        } else {
            const std::size_t others = centre - static_cast<std::size_t>(c[a]) * stride[a];
            for (std::ptrdiff_t m = 1; m <= r; ++m)
                s += taps[r + m] * (static_cast<double>(v.data[others + clamp_index(c[a] + m, n[a]) * stride[a]]) -
                                    static_cast<double>(v.data[others + clamp_index(c[a] - m, n[a]) * stride[a]]));
        }
        g[a] = s;
    }
    return g;
}

template <class T>
Vec3 separable_general(const VolumeView<T>& v, const Prepared& p, std::size_t i, std::size_t j, std::size_t k) {
    if (pairs_fit(v, p, i, j, k)) return pairs_eval(v, p, i, j, k);
    Vec3 g{0, 0, 0};
    const std::size_t n[3] = {v.dims[0], v.dims[1], v.dims[2]};
    const std::ptrdiff_t c[3] = {static_cast<std::ptrdiff_t>(i), static_cast<std::ptrdiff_t>(j),
                                 static_cast<std::ptrdiff_t>(k)};
    const std::ptrdiff_t rs = static_cast<std::ptrdiff_t>(p.smooth.size() / 2);
    for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, e = (a + 2) % 3;  // the two axes smoothed across
        const std::ptrdiff_t rd = static_cast<std::ptrdiff_t>(p.deriv[a].size() / 2);
        double sum = 0;
        for (std::ptrdiff_t l = -rs; l <= rs; ++l) {
            const double we = p.smooth[l + rs];
            for (std::ptrdiff_t q = -rs; q <= rs; ++q) {
                const double wb = p.smooth[q + rs] * we;
                std::size_t idx[3];
                idx[b] = clamp_index(c[b] + q, n[b]);
                idx[e] = clamp_index(c[e] + l, n[e]);
                double line = 0;
                for (std::ptrdiff_t m = 1; m <= rd; ++m) {  // odd-symmetric taps, as above
                    idx[a] = clamp_index(c[a] + m, n[a]);
                    const double ahead = static_cast<double>(v.raw(idx[0], idx[1], idx[2]));
                    idx[a] = clamp_index(c[a] - m, n[a]);
                    line += p.deriv[a][m + rd] * (ahead - static_cast<double>(v.raw(idx[0], idx[1], idx[2])));
                }
                sum += wb * line;
            }
        }
        g[a] = sum;
    }
    return g;
}

template <class T>
Vec3 stencil_eval(const VolumeView<T>& v, const Prepared& p, std::size_t i, std::size_t j, std::size_t k) {
    if (pairs_fit(v, p, i, j, k)) return pairs_eval(v, p, i, j, k);
    Vec3 g{0, 0, 0};
    const std::size_t n[3] = {v.dims[0], v.dims[1], v.dims[2]};
    double val[3][3][3];
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
                val[dz + 1][dy + 1][dx + 1] = static_cast<double>(v.raw(clamp_index(std::ptrdiff_t(i) + dx, n[0]),
                                                                        clamp_index(std::ptrdiff_t(j) + dy, n[1]),
                                                                        clamp_index(std::ptrdiff_t(k) + dz, n[2])));
    // The operator is odd in its own axis: pair each neighbour with its mirror (exact zero on
    // constants). Component a uses the x-operator with axis a in the x role.
    for (int q = 0; q < 3; ++q)
        for (int e = 0; e < 3; ++e) {
            g[0] += p.stencil[e][q][2] * (val[e][q][2] - val[e][q][0]);
            g[1] += p.stencil[e][q][2] * (val[e][2][q] - val[e][0][q]);
            g[2] += p.stencil[e][q][2] * (val[2][e][q] - val[0][e][q]);
        }
    for (int a = 0; a < 3; ++a) g[a] *= p.stencil_factor[a];
    return g;
}

}  // namespace

// A run along x for the separable filters without cross smoothing (center difference, Goss): each
// component is sum_m c_m (v(p + m e_a) - v(p - m e_a)), computed for the whole run with x innermost.
// Points whose stencil would leave the volume fall back to the clamped per-point path.
template <class T>
void separable_identity_row(const VolumeView<T>& v, const Prepared& p, std::size_t i0, std::size_t count, std::size_t j,
                            std::size_t k, double* gx, double* gy, double* gz) {
    const std::size_t r = p.deriv[0].size() / 2;
    const bool yz_inside = j >= r && j + r < v.dims[1] && k >= r && k + r < v.dims[2];
    const std::size_t lo = std::max(i0, r), hi = std::min(i0 + count, v.dims[0] >= r ? v.dims[0] - r : 0);
    double* out[3] = {gx, gy, gz};
    for (std::size_t i = i0; i < i0 + count; ++i) {
        if (yz_inside && i >= lo && i < hi) continue;
        const Vec3 g = separable_identity(v, p, i, j, k);
        gx[i - i0] = g[0], gy[i - i0] = g[1], gz[i - i0] = g[2];
    }
    if (!yz_inside || lo >= hi) return;
    const T* row = v.data + v.sy * j + v.sz * k;
    const std::size_t stride[3] = {1, v.sy, v.sz};
    for (int a = 0; a < 3; ++a) {
        double* o = out[a] + (lo - i0);
        const std::size_t n = hi - lo;
        for (std::size_t t = 0; t < n; ++t) o[t] = 0;
        for (std::size_t m = 1; m <= r; ++m) {
            const double c = p.deriv[a][r + m];
            const T* ahead = row + lo + m * stride[a];
            const T* behind = row + lo - m * stride[a];
            for (std::size_t t = 0; t < n; ++t)
                o[t] += c * (static_cast<double>(ahead[t]) - static_cast<double>(behind[t]));
        }
    }
}

// Scattered points of one row for the same filters: the dispatch, the border test of y and z and the
// row pointer are paid once per row; R > 0 fixes the radius at compile time (7 taps: R = 3) so the
// tap loops unroll. The sums are those of separable_identity, term by term, so the values agree.
template <class T, std::size_t R>
void separable_identity_points_r(const VolumeView<T>& v, const Prepared& p, const std::uint32_t* is, std::size_t n,
                                 std::size_t j, std::size_t k, Vec3* out) {
    const std::size_t r = R > 0 ? R : p.deriv[0].size() / 2;
    const bool yz_inside = j >= r && j + r < v.dims[1] && k >= r && k + r < v.dims[2];
    const T* row = v.data + v.sy * j + v.sz * k;
    const std::ptrdiff_t stride[3] = {1, static_cast<std::ptrdiff_t>(v.sy), static_cast<std::ptrdiff_t>(v.sz)};
    const double* taps[3] = {p.deriv[0].data() + r, p.deriv[1].data() + r, p.deriv[2].data() + r};
    for (std::size_t q = 0; q < n; ++q) {
        const std::size_t i = is[q];
        if (!yz_inside || i < r || i + r >= v.dims[0]) {
            out[q] = separable_identity(v, p, i, j, k);
            continue;
        }
        const T* mid = row + i;
        for (int a = 0; a < 3; ++a) {
            const std::ptrdiff_t st = stride[a];
            double s = 0;
            for (std::size_t m = 1; m <= r; ++m) {
                const std::ptrdiff_t o = static_cast<std::ptrdiff_t>(m) * st;
                s += taps[a][m] * (static_cast<double>(mid[o]) - static_cast<double>(mid[-o]));
            }
            out[q][a] = s;
        }
    }
}

template <class T>
void separable_identity_points(const VolumeView<T>& v, const Prepared& p, const std::uint32_t* is, std::size_t n,
                               std::size_t j, std::size_t k, Vec3* out) {
    switch (p.deriv[0].size() / 2) {
        case 1:
            return separable_identity_points_r<T, 1>(v, p, is, n, j, k, out);
        case 2:
            return separable_identity_points_r<T, 2>(v, p, is, n, j, k, out);
        case 3:
            return separable_identity_points_r<T, 3>(v, p, is, n, j, k, out);
        case 4:
            return separable_identity_points_r<T, 4>(v, p, is, n, j, k, out);
        default:
            return separable_identity_points_r<T, 0>(v, p, is, n, j, k, out);
    }
}

template <class T>
void generic_points(const VolumeView<T>& v, const Prepared& p, const std::uint32_t* is, std::size_t n, std::size_t j,
                    std::size_t k, Vec3* out) {
    for (std::size_t q = 0; q < n; ++q)
        out[q] = p.separable ? separable_general(v, p, is[q], j, k) : stencil_eval(v, p, is[q], j, k);
}

template <class T>
void generic_row(const VolumeView<T>& v, const Prepared& p, std::size_t i0, std::size_t count, std::size_t j,
                 std::size_t k, double* gx, double* gy, double* gz) {
    for (std::size_t i = i0; i < i0 + count; ++i) {
        const Vec3 g = p.separable ? separable_general(v, p, i, j, k) : stencil_eval(v, p, i, j, k);
        gx[i - i0] = g[0], gy[i - i0] = g[1], gz[i - i0] = g[2];
    }
}

struct GradientField::Impl {
    Prepared prepared;
    Vec3 (*eval)(const Volume&, const Prepared&, std::size_t, std::size_t, std::size_t) = nullptr;
    void (*row)(const Volume&, const Prepared&, std::size_t, std::size_t, std::size_t, std::size_t, double*, double*,
                double*) = nullptr;
    void (*points)(const Volume&, const Prepared&, const std::uint32_t*, std::size_t, std::size_t, std::size_t,
                   Vec3*) = nullptr;
};

namespace {
template <class T, Vec3 (*F)(const VolumeView<T>&, const Prepared&, std::size_t, std::size_t, std::size_t)>
Vec3 typed_entry(const Volume& vol, const Prepared& p, std::size_t i, std::size_t j, std::size_t k) {
    return F(view_of<T>(vol), p, i, j, k);
}
template <class T, void (*F)(const VolumeView<T>&, const Prepared&, std::size_t, std::size_t, std::size_t, std::size_t,
                             double*, double*, double*)>
void typed_row(const Volume& vol, const Prepared& p, std::size_t i0, std::size_t count, std::size_t j, std::size_t k,
               double* gx, double* gy, double* gz) {
    F(view_of<T>(vol), p, i0, count, j, k, gx, gy, gz);
}
template <class T, void (*F)(const VolumeView<T>&, const Prepared&, const std::uint32_t*, std::size_t, std::size_t,
                             std::size_t, Vec3*)>
void typed_points(const Volume& vol, const Prepared& p, const std::uint32_t* is, std::size_t n, std::size_t j,
                  std::size_t k, Vec3* out) {
    F(view_of<T>(vol), p, is, n, j, k, out);
}
}  // namespace

GradientField::GradientField(const Volume& planes, GradientFilter filter, std::size_t first_plane,
                             std::size_t total_planes)
    : GradientField(planes, std::move(filter)) {
    if (first_plane + planes.dims[2] > total_planes)
        throw Error("gradient field: planes " + std::to_string(first_plane) + ".." +
                    std::to_string(first_plane + planes.dims[2] - 1) + " lie outside a volume of " +
                    std::to_string(total_planes) + " planes");
    first_plane_ = first_plane;
    total_planes_ = total_planes;
}

GradientField::GradientField(const Volume& volume, GradientFilter filter)
    : volume_(&volume), filter_(std::move(filter)), total_planes_(volume.dims[2]) {
    auto impl = std::make_shared<Impl>();
    validate_geometry(volume.dims, volume.spacing, volume.source.empty() ? "volume" : volume.source);
    if (!std::isfinite(volume.scale) || !std::isfinite(volume.offset))
        throw Error("volume: value scale and offset must be finite");
    Prepared& p = impl->prepared;
    p.separable = filter_.separable;
    bool identity = true;
    if (filter_.separable) {
        const Kernel& d = filter_.derivative;
        for (int m = 0; m <= d.radius(); ++m)
            if (d.at(m) != -d.at(-m))
                throw Error("gradient filter '" + filter_.name + "': derivative taps must be odd-symmetric");
        for (int a = 0; a < 3; ++a) p.deriv[a] = fold(filter_.derivative, volume.scale / volume.spacing[a]);
        identity = filter_.smoothing.taps.size() == 1;
        if (!identity) p.smooth = fold(filter_.smoothing, 1.0);
        if (identity)
            for (int a = 0; a < 3; ++a)
                for (double& c : p.deriv[a]) c *= filter_.smoothing.taps[0];
    } else {
        p.stencil = filter_.stencil;
        for (int a = 0; a < 3; ++a) p.stencil_factor[a] = volume.scale / volume.spacing[a];
    }
    if (!identity || !filter_.separable) build_pairs(p, volume.dims);
    // The one dispatch on the voxel type: pick the typed evaluator now, not per point.
    std::visit(
        [&](const auto& vec) {
            using T = typename std::decay_t<decltype(vec)>::value_type;
            if (!filter_.separable) impl->eval = &typed_entry<T, &stencil_eval<T>>;
            else if (identity) impl->eval = &typed_entry<T, &separable_identity<T>>;
            else impl->eval = &typed_entry<T, &separable_general<T>>;
            impl->row = identity && filter_.separable ? &typed_row<T, &separable_identity_row<T>>
                                                      : &typed_row<T, &generic_row<T>>;
            impl->points = identity && filter_.separable ? &typed_points<T, &separable_identity_points<T>>
                                                         : &typed_points<T, &generic_points<T>>;
        },
        volume.voxels);
    impl_ = std::move(impl);
}

Vec3 GradientField::at_grid(std::size_t i, std::size_t j, std::size_t k) const {
    return impl_->eval(*volume_, impl_->prepared, i, j, k - first_plane_);
}

void GradientField::at_row(std::size_t i0, std::size_t count, std::size_t j, std::size_t k, double* gx, double* gy,
                           double* gz) const {
    if (i0 + count > volume_->dims[0] || j >= volume_->dims[1] || k < first_plane_ ||
        k - first_plane_ >= volume_->dims[2])
        throw Error("gradient row outside the volume");
    impl_->row(*volume_, impl_->prepared, i0, count, j, k - first_plane_, gx, gy, gz);
}

void GradientField::at_points(const std::uint32_t* is, std::size_t n, std::size_t j, std::size_t k, Vec3* out) const {
    if (j >= volume_->dims[1] || k < first_plane_ || k - first_plane_ >= volume_->dims[2])
        throw Error("gradient points outside the volume");
    for (std::size_t q = 0; q < n; ++q)
        if (is[q] >= volume_->dims[0]) throw Error("gradient points outside the volume");
    impl_->points(*volume_, impl_->prepared, is, n, j, k - first_plane_, out);
}

namespace {
struct Trilinear {
    std::size_t i0[3], i1[3];
    double t[3];
};

// `nz`: planes of the whole volume (a slab's field locates in the whole volume's grid).
Trilinear locate(const Volume& v, std::size_t nz, const Vec3& p) {
    Trilinear c{};
    const Dims dims{v.dims[0], v.dims[1], nz};
    for (int a = 0; a < 3; ++a) {
        const double n = static_cast<double>(dims[a]);
        double u = (p[a] - v.origin[a]) / v.spacing[a];
        if (!(u >= 0)) u = 0;  // also catches NaN
        if (u > n - 1) u = n - 1;
        double f = std::floor(u);
        if (f >= n - 1) f = std::max(0.0, n - 2);
        c.i0[a] = static_cast<std::size_t>(f);
        c.i1[a] = std::min(c.i0[a] + 1, dims[a] - 1);
        c.t[a] = std::clamp(u - f, 0.0, 1.0);
    }
    return c;
}

template <class Get>
Vec3 blend(const Trilinear& c, Get&& get) {
    Vec3 out{0, 0, 0};
    for (int corner = 0; corner < 8; ++corner) {
        const int bx = corner & 1, by = (corner >> 1) & 1, bz = (corner >> 2) & 1;
        const double w = (bx ? c.t[0] : 1 - c.t[0]) * (by ? c.t[1] : 1 - c.t[1]) * (bz ? c.t[2] : 1 - c.t[2]);
        if (w == 0) continue;
        const Vec3 g = get(bx ? c.i1[0] : c.i0[0], by ? c.i1[1] : c.i0[1], bz ? c.i1[2] : c.i0[2]);
        out = out + w * g;
    }
    return out;
}
}  // namespace

Vec3 GradientField::interpolate(const Vec3& position) const {
    const Trilinear c = locate(*volume_, total_planes_, position);
    return blend(c, [&](std::size_t i, std::size_t j, std::size_t k) { return at_grid(i, j, k); });
}

// ---- cache ---------------------------------------------------------------------------------------

namespace {
constexpr std::size_t kBrick = GradientCache::kBrickEdge;  // 4^3 points: small enough that a surface wastes little
constexpr std::size_t kBrickPoints = kBrick * kBrick * kBrick;

std::uint64_t brick_key(std::size_t bi, std::size_t bj, std::size_t bk) {
    return (static_cast<std::uint64_t>(bk) << 42) | (static_cast<std::uint64_t>(bj) << 21) | bi;
}
}  // namespace

struct GradientCache::Brick {
    Vec3 g[kBrickPoints];
    std::uint64_t known = 0;  // bit per point
};

GradientCache::GradientCache(const GradientField& field) : field_(&field) {
    for (int a = 0; a < 3; ++a)
        if ((a == 2 ? field.total_planes() : field.volume().dims[a]) / kBrick >= (std::size_t(1) << 21))
            throw Error("volume too large for the gradient cache (a dimension above 8 million)");
}
GradientCache::~GradientCache() = default;
GradientCache::GradientCache(GradientCache&&) noexcept = default;

Vec3 GradientCache::at_grid(std::size_t i, std::size_t j, std::size_t k) {
    const std::uint64_t key = brick_key(i / kBrick, j / kBrick, k / kBrick);
    if (key != last_key_) {
        auto& slot = bricks_[key];
        if (!slot) slot = std::make_unique<Brick>();
        last_key_ = key;
        last_brick_ = slot.get();
    }
    Brick* const brick = last_brick_;
    const std::size_t local = (i % kBrick) + kBrick * ((j % kBrick) + kBrick * (k % kBrick));
    const std::uint64_t bit = std::uint64_t(1) << local;
    if (!(brick->known & bit)) {
        brick->g[local] = field_->at_grid(i, j, k);
        brick->known |= bit;
        ++computed_;
    }
    return brick->g[local];
}

Vec3 GradientCache::interpolate(const Vec3& position) {
    const Trilinear c = locate(field_->volume(), field_->total_planes(), position);
    return blend(c, [&](std::size_t i, std::size_t j, std::size_t k) { return at_grid(i, j, k); });
}

void GradientCache::release_below(std::size_t z) {
    last_key_ = ~std::uint64_t(0);
    last_brick_ = nullptr;
    for (auto it = bricks_.begin(); it != bricks_.end();) {
        const std::size_t bk = static_cast<std::size_t>(it->first >> 42);
        if ((bk + 1) * kBrick <= z) it = bricks_.erase(it);
        else ++it;
    }
}

std::size_t GradientCache::bytes() const {
    static_assert(sizeof(Brick) + 48 <= kBrickBytes, "kBrickBytes promises what a brick takes");
    // Brick payload plus the hash node (key, pointer, bucket) per brick.
    return bricks_.size() * (sizeof(Brick) + 48);
}

}  // namespace isokit
