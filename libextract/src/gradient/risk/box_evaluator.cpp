#include "box_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "isokit/error.hpp"
#include "selection_table.hpp"
#include "table.hpp"

namespace isokit::risk_detail {

namespace {

double tap(const Kernel& k, int n) { return std::abs(n) > k.radius() ? 0.0 : k.at(n); }

double sum_squares(const Kernel& k) {
    double s = 0;
    for (double t : k.taps) s += t * t;
    return s;
}
double lag_one(const Kernel& k) {
    double s = 0;
    for (int n = -k.radius(); n < k.radius(); ++n) s += k.at(n) * k.at(n + 1);
    return s;
}

// sum_n s(n) b(n) for a symmetric kernel s of radius r: its taps pair up around the centre.
template <class At>
double symmetric_sum(const Kernel& s, int r, At b) {
    double acc = s.at(0) * b(0);
    for (int n = 1; n <= r; ++n) acc += s.at(n) * (b(n) + b(-n));
    return acc;
}

void reduce(const Box& box, const Smoothing& sm, Reduced& out, std::vector<double>& y, std::vector<double>& z) {
    const Kernel& s = sm.kernel;
    const int r = s.radius(), R = sm.reach;
    y.resize(kAlong * kAcross);  // the entries within the reach are written below
    z.resize(kAlong * kAcross);
    auto cell = [](int x, int a) { return static_cast<std::size_t>((x + kReach) * kAcross + a + kReach); };
    // y (smoothed along local axis 2) is read at a = -r..r for every x (the component along the
    // edge) and at every a for x = -r..r + 1 (across it, at either end); z (along local axis 1) only
    // there. Only those entries are formed: a narrow kernel skips most of the box.
    for (int x = -R; x <= R + 1; ++x) {
        const bool near = x >= -r && x <= r + 1;
        for (int a = near ? -R : -r; a <= (near ? R : r); ++a)
            y[cell(x, a)] = symmetric_sum(s, r, [&](int n) { return box.at(x, a, n); });
        if (near)
            for (int a = -R; a <= R; ++a) z[cell(x, a)] = symmetric_sum(s, r, [&](int n) { return box.at(x, n, a); });
    }
    for (int x = -R; x <= R + 1; ++x)
        out.along[static_cast<std::size_t>(x + kReach)] = symmetric_sum(s, r, [&](int n) { return y[cell(x, n)]; });
    for (int p = 0; p < 2; ++p)
        for (int m = -R; m <= R; ++m) {
            double a1 = 0, a2 = 0;
            for (int n = -r; n <= r; ++n) {  // p + n stays within -R .. R + 1
                a1 += s.at(n) * y[cell(p + n, m)];
                a2 += s.at(n) * z[cell(p + n, m)];
            }
            out.across1[static_cast<std::size_t>(p)][static_cast<std::size_t>(m + kReach)] = a1;
            out.across2[static_cast<std::size_t>(p)][static_cast<std::size_t>(m + kReach)] = a2;
        }
}

// <filter, reference> along the edge: the interpolated derivative A(x) = (1-t) h(-x) + t h(1-x)
// against Dt. It depends on the derivative kernel alone, so each distinct one is met once a vertex.
double inner_along(const Kernel& h, double t, const Reference& ref) {
    double sum = 0;
    for (int x = -h.radius(); x <= h.radius() + 1; ++x)
        sum += ((1 - t) * tap(h, -x) + t * tap(h, 1 - x)) * ref.dt[static_cast<std::size_t>(x + kReach)];
    return sum;
}

// The same across it: the interpolated smoothing B(x) = (1-t) s(x) + t s(x-1) against St.
double inner_across(const Kernel& s, double t, const Reference& ref) {
    double sum = 0;
    for (int x = -s.radius(); x <= s.radius() + 1; ++x)
        sum += ((1 - t) * tap(s, x) + t * tap(s, x - 1)) * ref.st[static_cast<std::size_t>(x + kReach)];
    return sum;
}

// a_dt and b_st: inner_along of the filter's derivative and inner_across of its smoothing.
Evaluation evaluate_separable(const Prepared& f, const Reduced& red, double t, double a_dt, double b_st,
                              double ref_along2, double ref_across2) {
    const Kernel& h = f.filter->derivative;
    const int rd = h.radius();
    Evaluation ev;
    double g0[2] = {0, 0}, g1[2] = {0, 0}, g2[2] = {0, 0};
    for (int p = 0; p < 2; ++p)
        for (int m = -rd; m <= rd; ++m) {
            const double w = h.at(-m);
            g0[p] += w * red.along[static_cast<std::size_t>(p + m + kReach)];
            g1[p] += w * red.across1[static_cast<std::size_t>(p)][static_cast<std::size_t>(m + kReach)];
            g2[p] += w * red.across2[static_cast<std::size_t>(p)][static_cast<std::size_t>(m + kReach)];
        }
    ev.g = {(1 - t) * g0[0] + t * g0[1], (1 - t) * g1[0] + t * g1[1], (1 - t) * g2[0] + t * g2[1]};
    const double same = (1 - t) * (1 - t) + t * t, cross = 2 * t * (1 - t);
    const double own_along = (same * f.h0 + cross * f.h1) * f.s0 * f.s0;
    const double own_across = (same * f.s0 + cross * f.s1) * f.h0 * f.s0;
    const double diff_along = own_along + ref_along2 - 2 * a_dt * f.centre * f.centre;
    ev.edge_step =
        (((1 - t) * tap(h, -1) + t * tap(h, 0)) - ((1 - t) * tap(h, 0) + t * tap(h, 1))) * f.centre * f.centre;
    const double diff_across = own_across + ref_across2 - 2 * b_st * f.across_inner * f.centre;
    ev.own = {own_along, own_across, own_across};
    ev.diff = {diff_along, diff_across, diff_across};
    return ev;
}

// A 3x3x3 stencil w[dz][dy][dx] (derivative along dx); component along local axis L at end p reads
// box offsets (p + along, ...). Its weights interpolated to the vertex span 4 x 3 x 3 offsets.
Evaluation evaluate_stencil(const GradientFilter& f, const Box& box, double t, const Reference& ref,
                            const std::array<double, kAcross>& d0, double ref_along2, double ref_across2) {
    const auto& w = f.stencil;
    Evaluation ev;
    for (int p = 0; p < 2; ++p) {
        const double wp = p == 0 ? 1 - t : t;
        for (int c = 0; c < 3; ++c)
            for (int b = 0; b < 3; ++b)
                for (int a = 0; a < 3; ++a) {
                    const double k = wp * w[c][b][a];
                    ev.g[0] += k * box.at(p + a - 1, b - 1, c - 1);
                    ev.g[1] += k * box.at(p + b - 1, a - 1, c - 1);
                    ev.g[2] += k * box.at(p + b - 1, c - 1, a - 1);
                }
    }
    // Interpolated weights: along-edge offset x in -1..2.
    double along2 = 0, across2 = 0, inner_along = 0, inner_across = 0;
    for (int x = -1; x <= 2; ++x)
        for (int c = 0; c < 3; ++c)
            for (int b = 0; b < 3; ++b) {
                auto weight = [&](int along, int other1, int other2, bool derivative_along) {
                    double k = 0;
                    for (int p = 0; p < 2; ++p) {
                        const int o = along - p + 1;
                        if (o < 0 || o > 2) continue;
                        const double wp = p == 0 ? 1 - t : t;
                        k += wp * (derivative_along ? w[other2][other1][o] : w[other2][o][other1]);
                    }
                    return k;
                };
                const double ka = weight(x, b, c, true);   // component along the edge: dx = x
                const double kc = weight(x, b, c, false);  // across: dy = x, dx = b (derivative offset)
                along2 += ka * ka;
                across2 += kc * kc;
                if (b == 1 && c == 1) {
                    inner_along += ka * ref.dt[static_cast<std::size_t>(x + kReach)];
                    if (x == 0) ev.edge_step -= ka;
                    if (x == 1) ev.edge_step += ka;
                }
                if (c == 1)
                    inner_across += kc * ref.st[static_cast<std::size_t>(x + kReach)] * d0[std::size_t(b - 1 + kReach)];
            }
    const double diff_across = across2 + ref_across2 - 2 * inner_across;
    ev.own = {along2, across2, across2};
    ev.diff = {along2 + ref_along2 - 2 * inner_along, diff_across, diff_across};
    return ev;
}

// A 3x3x3 stencil's weights folded onto the voxels they read at a box past a face (as
// evaluate_stencil, component L at end p reads offsets (p + a - 1, b - 1, c - 1) in its own order,
// clamped): per component, |w|^2 in own and <w, the reference's w> in cross, the reference's
// folded weights dt and st along the edge and d1, d2 across it.
void fold_stencil(const GradientFilter& f, const FacePlace& place, double t, const Folded& dt, const Folded& st,
                  const Folded& d1, const Folded& d2, std::array<double, 3>& own, std::array<double, 3>& cross) {
    const auto& w = f.stencil;
    const std::size_t centre = std::size_t(-kFoldLow);
    for (int L = 0; L < 3; ++L) {
        double map[4][3][3] = {};  // offsets -1..2 along the edge, -1..1 across
        for (int p = 0; p < 2; ++p)
            for (int c = 0; c < 3; ++c)
                for (int b = 0; b < 3; ++b)
                    for (int a = 0; a < 3; ++a) {
                        const int o[3][3] = {
                            {p + a - 1, b - 1, c - 1}, {p + b - 1, a - 1, c - 1}, {p + b - 1, c - 1, a - 1}};
                        const long x = place.axes[0].clamped(o[L][0]), y = place.axes[1].clamped(o[L][1]),
                                   z = place.axes[2].clamped(o[L][2]);
                        map[x + 1][y + 1][z + 1] += (p == 0 ? 1 - t : t) * w[c][b][a];
                    }
        const Folded& along = L == 0 ? dt : st;
        for (int x = 0; x < 4; ++x)
            for (int y = 0; y < 3; ++y)
                for (int z = 0; z < 3; ++z) {
                    const double m = map[x][y][z];
                    if (m == 0) continue;
                    own[std::size_t(L)] += m * m;
                    const double ry = L == 1 ? d1[centre + std::size_t(y) - 1] : (y == 1 ? 1.0 : 0.0);
                    const double rz = L == 2 ? d2[centre + std::size_t(z) - 1] : (z == 1 ? 1.0 : 0.0);
                    cross[std::size_t(L)] += m * along[centre + std::size_t(x) - 1] * ry * rz;
                }
    }
}

}  // namespace

BoxEvaluator::BoxEvaluator(const std::vector<GradientFilter>& all, const Vec3& spacing)
    : d0_(reference_across()), sp_(spacing) {
    for (const GradientFilter& f : all) {
        if (f.radius() > kReach)
            throw Error("filter " + f.name + " reaches " + std::to_string(f.radius()) +
                        " voxels; the risk estimate handles filters up to " + std::to_string(kReach));
        Prepared p{&f};
        if (f.separable) {
            std::size_t s = 0;
            while (s < smoothings_.size() && smoothings_[s].kernel.taps != f.smoothing.taps) ++s;
            if (s == smoothings_.size()) smoothings_.push_back({f.smoothing, 0});
            smoothings_[s].reach = std::max({smoothings_[s].reach, f.derivative.radius(), f.smoothing.radius()});
            p.smoothing = static_cast<int>(s);
            std::size_t d = 0;
            while (d < derivatives_.size() && derivatives_[d].taps != f.derivative.taps) ++d;
            if (d == derivatives_.size()) derivatives_.push_back(f.derivative);
            p.derivative = static_cast<int>(d);
            p.h0 = sum_squares(f.derivative), p.h1 = lag_one(f.derivative);
            p.s0 = sum_squares(f.smoothing), p.s1 = lag_one(f.smoothing);
            p.centre = f.smoothing.at(0);
            for (int m = -kReach; m <= kReach; ++m)
                p.across_inner += tap(f.derivative, -m) * d0_[static_cast<std::size_t>(m + kReach)];
        }
        prep_.push_back(p);
    }
    for (double w : d0_) d0_2_ += w * w;
}

BoxEvaluator::Scratch BoxEvaluator::scratch() const {
    Scratch sc;
    sc.reduced.resize(smoothings_.size());
    sc.a_dt.resize(derivatives_.size());
    sc.b_st.resize(smoothings_.size());
    sc.folded.resize(prep_.size());
    sc.along_d.resize(derivatives_.size()), sc.across_d.resize(derivatives_.size());
    sc.along_s.resize(smoothings_.size()), sc.across_s.resize(smoothings_.size());
    return sc;
}

BoxEvaluator::AtT BoxEvaluator::prepare(Scratch& sc, double t) const {
    for (std::size_t k = 0; k < smoothings_.size(); ++k) reduce(sc.box, smoothings_[k], sc.reduced[k], sc.ys, sc.zs);
    AtT a{reference_along(t)};
    for (std::size_t d = 0; d < derivatives_.size(); ++d) sc.a_dt[d] = inner_along(derivatives_[d], t, a.ref);
    for (std::size_t k = 0; k < smoothings_.size(); ++k) sc.b_st[k] = inner_across(smoothings_[k].kernel, t, a.ref);
    double st2 = 0;
    for (double w : a.ref.dt) a.along2 += w * w;
    for (double w : a.ref.st) st2 += w * w;
    a.across2 = st2 * d0_2_;
    a.ref_var = {a.along2, a.across2, a.across2};
    a.step = a.ref.dt[std::size_t(kReach + 1)] - a.ref.dt[std::size_t(kReach)];
    return a;
}

void BoxEvaluator::fold_at_faces(const FacePlace& place, double t, Scratch& sc, AtT& a) const {
    const auto& ax = place.axes;
    auto folded_along = [&](bool reflect, auto&& w) { return fold(ax[0], -kReach, kReach + 1, reflect, w); };
    auto folded_across = [&](std::size_t L, bool reflect, auto&& w) {
        return fold(ax[L], -kReach, kReach, reflect, w);
    };
    auto d0 = [&](int o) { return d0_[std::size_t(o + kReach)]; };
    const Folded dt = folded_along(true, [&](int o) { return a.ref.dt[std::size_t(o + kReach)]; });
    const Folded st = folded_along(true, [&](int o) { return a.ref.st[std::size_t(o + kReach)]; });
    const Folded d1 = folded_across(1, true, d0), d2 = folded_across(2, true, d0);
    const double st2 = folded_dot(st, st);
    a.ref_var = {folded_dot(dt, dt), st2 * folded_dot(d1, d1), st2 * folded_dot(d2, d2)};
    a.folded = true;
    const std::size_t centre = std::size_t(-kFoldLow);
    // A kernel's folded weights across: |w|^2, <w, D0> and w(0), across 1 then across 2.
    auto across = [&](auto&& w) {
        const Folded x1 = folded_across(1, false, w), x2 = folded_across(2, false, w);
        return std::array<double, 6>{folded_dot(x1, x1), folded_dot(x1, d1), x1[centre],
                                     folded_dot(x2, x2), folded_dot(x2, d2), x2[centre]};
    };
    for (std::size_t d = 0; d < derivatives_.size(); ++d) {
        const Kernel& h = derivatives_[d];
        const Folded w = folded_along(false, [&](int o) { return (1 - t) * tap(h, -o) + t * tap(h, 1 - o); });
        sc.along_d[d] = {folded_dot(w, w), folded_dot(w, dt)};
        sc.across_d[d] = across([&](int o) { return tap(h, -o); });
    }
    for (std::size_t k = 0; k < smoothings_.size(); ++k) {
        const Kernel& sm = smoothings_[k].kernel;
        const Folded w = folded_along(false, [&](int o) { return (1 - t) * tap(sm, o) + t * tap(sm, o - 1); });
        sc.along_s[k] = {folded_dot(w, w), folded_dot(w, st)};
        sc.across_s[k] = across([&](int o) { return tap(sm, o); });
    }
    for (std::size_t f = 0; f < prep_.size(); ++f) {
        const Prepared& p = prep_[f];
        std::array<double, 3> own{}, cross{};  // |w|^2 and <w, reference's w> per component
        if (p.filter->separable) {
            const auto& A = sc.along_d[std::size_t(p.derivative)];
            const auto& B = sc.along_s[std::size_t(p.smoothing)];
            const auto& H = sc.across_d[std::size_t(p.derivative)];
            const auto& S = sc.across_s[std::size_t(p.smoothing)];
            own = {A[0] * S[0] * S[3], B[0] * H[0] * S[3], B[0] * S[0] * H[3]};
            cross = {A[1] * S[2] * S[5], B[1] * H[1] * S[5], B[1] * S[2] * H[4]};
        } else {
            fold_stencil(*p.filter, place, t, dt, st, d1, d2, own, cross);
        }
        std::array<double, 6>& g = sc.folded[f];
        for (std::size_t L = 0; L < 3; ++L) g[L] = own[L], g[3 + L] = own[L] + a.ref_var[L] - 2 * cross[L];
    }
}

Evaluation BoxEvaluator::evaluate(std::size_t f, const Scratch& sc, const AtT& a, double t) const {
    const Prepared& p = prep_[f];
    return p.filter->separable ? evaluate_separable(p, sc.reduced[static_cast<std::size_t>(p.smoothing)], t,
                                                    sc.a_dt[static_cast<std::size_t>(p.derivative)],
                                                    sc.b_st[static_cast<std::size_t>(p.smoothing)], a.along2, a.across2)
                               : evaluate_stencil(*p.filter, sc.box, t, a.ref, d0_, a.along2, a.across2);
}

EdgeLines BoxEvaluator::edge_lines(const Box& box, double t) const {
    const Kernel& h = prep_.back().filter->derivative;  // Farid7's (it is last)
    EdgeLines l;
    double sum = 0;
    for (int x = -kReach; x <= kReach + 1; ++x) {
        const double u = (1 - t) * tap(h, -x) + t * tap(h, 1 - x);
        sum += u * (box.at(x, 1, 0) + box.at(x, -1, 0) + box.at(x, 0, 1) + box.at(x, 0, -1));
        l.variance += u * u / 4;
    }
    l.slope = sum / 4;
    return l;
}

double BoxEvaluator::selection_k(const EdgeLines& lines, double sigma) const {
    const double g2 = lines.slope * lines.slope;
    return built_once<SelectionTable>()(sigma / std::sqrt(std::max(g2 - sigma * sigma * lines.variance, 0.1 * g2)));
}

}  // namespace isokit::risk_detail
