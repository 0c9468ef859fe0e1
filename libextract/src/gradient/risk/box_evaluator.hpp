#pragma once
// Internal to libextract: every candidate filter's gradient at one vertex's box as extraction
// computes it, with its noise variances and the reference's (the risk estimate, filter_risk.hpp).
#include <array>
#include <cstddef>
#include <vector>

#include "edge_box.hpp"
#include "isokit/gradient/filter.hpp"
#include "reference_derivative.hpp"

namespace isokit::risk_detail {

// What each filter needs at every vertex, computed once per filter.
struct Prepared {
    const GradientFilter* filter;
    int smoothing = -1;                                 // index into the distinct smoothing kernels (separable filters)
    int derivative = -1;                                // and into the distinct derivative kernels
    double h0 = 0, h1 = 0, s0 = 0, s1 = 0, centre = 0;  // sum h^2, sum h(n)h(n+1), same for s, s(0)
    double across_inner = 0;                            // sum_m h(-m) D0(m)
};

// Gradient components (local axes) at the vertex and the squared weight norm of each: the filter's
// own (noise of the filter) and the difference with the reference (noise of the difference), per
// component (along the edge, across 1, across 2: the two across differ only where the box reads
// past a face).
struct Evaluation {
    std::array<double, 3> g{};
    std::array<double, 3> own{}, diff{};
    double edge_step = 0;  // the along component's weight on the edge's far voxel less that on its near one
};

// The two voxels of a vertex's edge are the ones its existence selects (SelectionTable); the grid
// lines beside the edge, (x, +-1, 0) and (x, 0, +-1), are not. Their mean slope along the edge,
// with Farid7's derivative taps interpolated to the vertex (the least noise: under a thirtieth of
// sigma^2 for the mean of the four), stands in for the clean field's slope there. (Where the edge
// lies in a face, the box clamped there repeats the edge's own line for one of them.)
struct EdgeLines {
    double slope = 0;     // the lines' mean slope along the edge (voxel units)
    double variance = 0;  // its white-noise variance per sigma^2
};

// The weights that turn noise variances of a vertex's three local components (along its edge,
// axis e, and across it), per voxel, into their share perpendicular to the surface direction u, in
// physical units: a variance along axis a projects by 1 - u_a^2 and divides by its squared spacing.
inline std::array<double, 3> perpendicular_weights(const Vec3& u, int e, const Vec3& spacing) {
    auto weight = [&](int a) { return (1 - u[a] * u[a]) / (spacing[a] * spacing[a]); };
    return {weight(e), weight((e + 1) % 3), weight((e + 2) % 3)};
}

// Per-component variances c weighted by w.
template <class C>
double weighted(const std::array<C, 3>& c, const std::array<double, 3>& w) {
    return double(c[0]) * w[0] + double(c[1]) * w[1] + double(c[2]) * w[2];
}

// |d|^2 across the unit direction u: what tilts a normal along u.
inline double perpendicular_energy(const Vec3& d, const Vec3& u) {
    const double along = dot(d, u);
    return dot(d, d) - along * along;
}

// A smoothing kernel applied across the component's axis, reduced from the box once per vertex:
// along[x] = sum s(j)s(k) box(x, j, k) (for the component along the edge), across1[p][m] =
// sum s(n)s(k) box(p + n, m, k) and across2[p][m] = sum s(n)s(j) box(p + n, j, m) (the components
// across it, at the edge's two ends p = 0, 1). `reach` bounds the offsets the filters using this
// smoothing read (their derivative's and the smoothing's radius): entries beyond it are not
// computed and never read.
struct Reduced {
    std::array<double, kAlong> along{};
    std::array<std::array<double, kAcross>, 2> across1{}, across2{};
};

struct Smoothing {
    Kernel kernel;
    int reach = 0;  // max over its filters of max(derivative radius, smoothing radius)
};

// Every filter's gradient at one vertex's box as extraction computes it, with its noise
// variances for white noise, and the reference's there: what the vertex pass and the rounding
// bootstrap both evaluate. Built once an estimate from the filters (Farid7 last); throws Error for
// a filter reaching past the box.
class BoxEvaluator {
public:
    // What evaluating every filter in one box takes, per thread.
    struct Scratch {
        Box box;
        std::vector<Reduced> reduced;
        std::vector<double> ys, zs, a_dt, b_st;
        std::vector<std::array<double, 6>> folded;  // per filter: own and difference variances (fold_at_faces)
        std::vector<std::array<double, 2>> along_d, along_s;    // per kernel: folded |w|^2 and <w, reference>
        std::vector<std::array<double, 6>> across_d, across_s;  // the same across 1 and 2, and w(0) there
    };
    // The reference at fraction t, with its squared weight norms along and across the edge, its
    // own noise variance per component (ref_var: along2, across2, across2 inside the volume), and
    // its weights' step across the edge (for the selection term). `folded`: the box reads past a
    // face and the variances are the folded ones in the scratch (fold_at_faces).
    struct AtT {
        Reference ref;
        double along2 = 0, across2 = 0, step = 0;
        std::array<double, 3> ref_var{};
        bool folded = false;
    };

    // For the filters given (Farid7 last), their kernels shared where equal; `spacing` turns
    // voxel units into physical ones.
    BoxEvaluator(const std::vector<GradientFilter>& all, const Vec3& spacing);

    std::size_t size() const { return prep_.size(); }
    // Whether filter f's derivative kernel alone carries more than twice the noise of the
    // reference's (sum h^2 against sum D0^2): Goss's filters near the unnormalisable limit
    // (goss:2:5 and goss:2:9, 5.5x) and any cross smoothing of them.
    bool near_unnormalisable(std::size_t f) const {
        const Prepared& p = prep_[f];
        return p.filter->separable && p.h0 > 2 * d0_2_;
    }
    const Vec3& spacing() const { return sp_; }

    // A scratch sized for these filters (one per thread).
    Scratch scratch() const;

    // The box's smoothings reduced and the inner products with the reference formed, once a box.
    AtT prepare(Scratch& sc, double t) const;

    // Where the box reads past a face, the noise variances of every filter and of the reference
    // with their weights folded onto the voxels they read (fold): the filters read the volume
    // clamped, the reference continued, and each weight on a voxel is the sum of the weights
    // folded onto it. Every weight is a product of one function per local axis (for a stencil,
    // its 4 x 3 x 3 interpolated weights are folded directly), and clamping and reflection act
    // per axis, so the folding is per axis too. Checked against each weight's impulse response
    // through the faces (farid7, central+s2, zucker-hummel on a tilted plane, 20 vertices at each
    // distance from a face): equal to 4 digits. Unfolded, the difference's variance read 25 % low
    // where the edge lies in a face (the reference's reflected reads, 2 f(0) - f(n), double the
    // face voxel's weight) and 2-6 % high one to three voxels in (the reflection's reads
    // anticorrelate), and a filter's own variance read half its size at the face (farid7 0.0131
    // against 0.0245). The components' covariances, which folding makes nonzero, stay under 0.6 %
    // of the variance there and are left out.
    void fold_at_faces(const FacePlace& place, double t, Scratch& sc, AtT& a) const;

    // Filter f in the prepared box, its variances unfolded and without the selection term
    // (evaluate_all adds both).
    Evaluation evaluate(std::size_t f, const Scratch& sc, const AtT& a, double t) const;

    // The reference's gradient (local axes, voxel units) from the voxels value(x, y, z) reads.
    template <class Value>
    std::array<double, 3> reference_gradient(const AtT& a, Value&& value) const {
        std::array<double, 3> gr{};
        for (int x = -kReach; x <= kReach + 1; ++x) {
            const std::size_t i = static_cast<std::size_t>(x + kReach);
            gr[0] += a.ref.dt[i] * value(x, 0, 0);
            double a1 = 0, a2 = 0;
            for (int m = -kReach; m <= kReach; ++m) {
                a1 += d0_[static_cast<std::size_t>(m + kReach)] * value(x, m, 0);
                a2 += d0_[static_cast<std::size_t>(m + kReach)] * value(x, 0, m);
            }
            gr[1] += a.ref.st[i] * a1;
            gr[2] += a.ref.st[i] * a2;
        }
        return gr;
    }

    // The reference's gradient from a box read clamped, the volume continued past its faces.
    std::array<double, 3> reference_through_faces(const AtT& a, const Box& box, const FacePlace& place) const {
        if (!place.past_faces) return reference_gradient(a, [&](int x, int y, int z) { return box.at(x, y, z); });
        return reference_gradient(a, [&](int x, int y, int z) { return continued(box, place, {x, y, z}); });
    }

    // Local axis L is volume axis (axis + L) % 3: physical units divide by its spacing.
    Vec3 physical(int axis, const std::array<double, 3>& g) const {
        Vec3 p;
        for (int L = 0; L < 3; ++L) {
            const int a = (axis + L) % 3;
            p[a] = g[static_cast<std::size_t>(L)] / sp_[a];
        }
        return p;
    }

    // The grid lines beside the edge (EdgeLines) in the box, read as the filters read it.
    EdgeLines edge_lines(const Box& box, double t) const;

    // The selection's noise along the edge (SelectionTable) for noise sigma. Its ramp slope: the
    // lines' beside the edge, its noise removed (at least a tenth of its square kept). A slope that
    // reads the edge's own two voxels sees them as the crossing selected them, steeper along the
    // edge: the ramp's term from Farid7's slope there, or the reference's less its noise, came out
    // 0.27 on average against the clean field's 0.45 on the 80^3 sphere at 3 % (seed 7), and the
    // differences read 1.24x their model along the edge (`bench/experiments/risk_readings.patch`,
    // CLEANCASE). From the lines: 0.448 against 0.447 and 1.03x; 0.383 against 0.375 on the f32
    // metaballs at 5 % (0.234 before). On Marschner-Lobb's ripple the taps see too little of the
    // slope (80^3 at 3 %, seed 101: 0.37 against 0.22; 0.18 before).
    double selection_k(const EdgeLines& lines, double sigma) const;

    // Every filter evaluated in the prepared box, the selection term k added: body(f, evaluation).
    template <class Body>
    void evaluate_all(const Scratch& sc, const AtT& a, double t, double k, Body&& body) const {
        const std::size_t nf = prep_.size();
        for (std::size_t f = 0; f < nf; ++f) {
            Evaluation ev = evaluate(f, sc, a, t);
            if (a.folded) {
                const std::array<double, 6>& g = sc.folded[f];
                ev.own = {g[0], g[1], g[2]}, ev.diff = {g[3], g[4], g[5]};
            }
            ev.own[0] += k * ev.edge_step * ev.edge_step;
            ev.diff[0] += k * (ev.edge_step - a.step) * (ev.edge_step - a.step);
            body(f, ev);
        }
    }

private:
    std::vector<Smoothing> smoothings_;
    std::vector<Kernel> derivatives_;
    std::vector<Prepared> prep_;
    std::array<double, kAcross> d0_;
    double d0_2_ = 0;
    Vec3 sp_;
};

}  // namespace isokit::risk_detail
