#include "isokit/gradient/filter_risk.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>

#include "isokit/uninitialized_buffer.hpp"
#include "risk/bias_floor.hpp"
#include "risk/box_evaluator.hpp"
#include "risk/edge_box.hpp"
#include "risk/face_groups.hpp"
#include "risk/mean_angle_table.hpp"
#include "risk/rounding_bootstrap.hpp"
#include "risk/table.hpp"

namespace isokit {

namespace {

using namespace risk_detail;

constexpr double kPi = std::numbers::pi;

// A bias is a fixed offset, not a spread: its mean angle is |b| / |grad f|, where a Gaussian error
// of the same variance gives sqrt(pi / 4) of that (the mean of a Rayleigh variable). Counting the
// squared bias 4 / pi-fold in the variance the mean-angle table takes makes both right when one
// dominates (the mean of |b + noise|, a Rice variable, lies within 4.5 % of
// sqrt(b^2 + pi/4 T_noise) in between: tests/bench/reference_checks.py).
constexpr double kBiasWeight = 4.0 / kPi;
// Relative uncertainty of the noise variance sigma^2 from the residual estimate (its MAD scale
// meets structure and non-Gaussian noise, such as quantisation, as well as noise).
constexpr double kSigmaUncertainty = 0.15;
// The bias floor is measured at every kFloorEvery-th vertex (125 of 1,500): each a second
// evaluation of every filter, on a smoothed box, which at all 1,500 would more than double the
// choice's cost (+19 ms on the 256x256x128 torus, one extraction being 20-24 ms); every 6th gave
// the same 168 picks of evaluate_auto_filter at twice the cost. What raising the biases there adds
// is added, so where no estimate is below its floor it adds no sampling noise.
constexpr std::size_t kFloorEvery = 12;
// The refit of the noise level takes the least of about a hundred candidates' upper bounds, each
// counted with this many standard errors of its own share. At two, one bound in 44 falls below the
// level by chance: on a sphere far from the faces at relative noise 0.26 (evaluate_auto_filter
// sweep, draw 1) one fell 2.8 standard errors below Farid7's, and every smoother read 3 deg of
// bias. Three fixed that but lost real biases the level then absorbed (the torus and
// Marschner-Lobb 80^3 at 3 %, seed 7, 1.12x the best each).
constexpr double kRefitMargin = 2.0;

// Per vertex and filter: the filter's gradient (physical units) and the noise variances of it
// and of its difference from the reference, per unit sigma^2 in voxel units, per component
// (the components' weights are orthogonal, odd along their own axis and even across, so the
// covariance is diagonal; past a face, folded, nearly so: BoxEvaluator::fold_at_faces).
// Stored as floats, the difference from the reference rather than the gradient: the passes
// below read every entry several times, and at 56 bytes a filter and vertex in doubles those
// reads, not arithmetic, set their pace (the estimate's figures need far less than float's 7
// digits; the difference keeps them relative to itself). What the bias pass reads sits apart (Shares):
// the energy pass's results, the own variance projected across the surface direction among them,
// so that the bias pass, which reads each entry three times, reads 20 bytes of it, not 28.
struct Sampled {
    std::array<float, 3> d;     // g_F - g_R, physical units
    std::array<float, 3> diff;  // the difference's noise variances per component
    std::array<float, 3> own;   // the filter's own noise variances per component
};
struct Shares {
    float own;             // the filter's own noise variance across the surface direction
    float x, gain, gain2;  // perpendicular difference energy, its noise gain, and the trace of
                           // the squared perpendicular noise covariance (all four: the energy pass)
    float bias2;           // the squared bias the estimate settles on (the bias pass)
};
// Per candidate and group of vertices (FaceGroups): the sums the refit of the difference's
// noise level reads.
struct RefitSums {
    double e = 0, e2 = 0, eb = 0, g = 0;  // sum x, x^2, x b (b: a base's x) and the noise gain
};
// Over n vertices, the sum of squared deviations of x - c b, c the gains' ratio r.g / b.g, from
// the sums of x, x^2 and x b (r) and of b and b^2 (b.e, b.e2): the spread of what sets a
// candidate's energy apart from a base's, whose shared noise cancels.
inline double contrast_spread(const RefitSums& r, const RefitSums& b, double n) {
    const double c = b.g > 0 ? r.g / b.g : 0.0, d = r.e - c * b.e;
    return std::max(0.0, r.e2 - 2 * c * r.eb + c * c * b.e2 - d * d / n);
}

// The risk estimate's state between its passes, and one member per pass: estimate_filter_risks
// runs read_vertices and apply_rounding once, then, per round of the ranking, set_direction,
// energies, refit_levels, surface_slopes and settle (each candidate), and last shares.
struct RiskPasses {
    RiskPasses(const Volume& volume_in, const std::vector<SurfaceVertex>& vertices_in,
               const std::vector<GradientFilter>& filters_in, double sigma_in, double sigma_low_in)
        : volume(volume_in),
          vertices(vertices_in),
          filters(filters_in),
          all(with_farid7(filters_in)),
          boxes(all, volume_in.spacing),
          nf(all.size()),
          nv(vertices_in.size()),
          sigma(sigma_in),
          sigma_low(sigma_low_in),
          sp(volume_in.spacing),
          at_memory(uninitialized_buffer(nf * nv * sizeof(Sampled))),
          at(static_cast<Sampled*>(at_memory.get())),
          shares_memory(uninitialized_buffer(nf * nv * sizeof(Shares))),
          shares(static_cast<Shares*>(shares_memory.get())),
          g_ref(nv),
          ref_gain(nv),
          selection_at(nv),
          groups(face_groups(volume_in.dims, vertices_in)),
          floors((nv + kFloorEvery - 1) / kFloorEvery),
          floor_b2(floors * nf),
          floor_shrunk(floors * nf),
          floor_held(floors, 0),
          per_sampled(double(nv) / double(floors)),
          h(built_once<MeanAngleTable>()),
          dir(nv),
          slope2(nv),
          perp_w(nv),
          square_w(nv),
          scaled(nv),
          own_gain(filters_in.size()),
          total(filters_in.size()),
          floor_added(filters_in.size()),
          bias2_mean(filters_in.size()),
          refit_sums(filters_in.size()),
          s2(sigma_in * sigma_in),
          base_x(nv) {}

    // The filters, and Farid7 last: the low-noise direction and slope the errors are measured against.
    static std::vector<GradientFilter> with_farid7(const std::vector<GradientFilter>& candidates) {
        std::vector<GradientFilter> with = candidates;
        with.push_back(make_filter(parse_filter("farid7")));
        return with;
    }
    std::size_t farid7() const { return nf - 1; }

    Vec3 difference(std::size_t f, std::size_t v) const {
        const std::array<float, 3>& d = at[f * nv + v].d;
        return Vec3{double(d[0]), double(d[1]), double(d[2])};
    }
    double inverse_square(int a) const { return 1.0 / (sp[a] * sp[a]); }
    template <class Body>
    void parallel_filters(Body&& body) const {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, filters.size()),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t f = r.begin(); f != r.end(); ++f) body(f);
                          });
    }
    // Whether vertex v holds a floor (its row is then v / kFloorEvery).
    bool holds_floor(std::size_t v) const { return v % kFloorEvery == 0 && floor_held[v / kFloorEvery]; }
    // The floor the bias pass last settled on at vertex v (floor_shrunk), 0 where none is held.
    double floor_of(std::size_t f, std::size_t v) const {
        return holds_floor(v) ? double(floor_shrunk[v / kFloorEvery * nf + f]) : 0.0;
    }

    // Every filter at every vertex's box, as extraction computes it, and the reference there; the
    // bias floor at every kFloorEvery-th vertex whose box lies inside the volume.
    void read_vertices() {
        visit(volume, [&](const auto& view) {
            tbb::parallel_for(
                tbb::blocked_range<std::size_t>(0, nv, 32), [&](const tbb::blocked_range<std::size_t>& r) {
                    BoxEvaluator::Scratch sc = boxes.scratch(), smoothed = boxes.scratch();
                    for (std::size_t v = r.begin(); v != r.end(); ++v) {
                        const SurfaceVertex& s = vertices[v];
                        fill_box(view, s, sc.box);
                        const FacePlace place = face_place(view.dims, s);
                        BoxEvaluator::AtT a = boxes.prepare(sc, s.t);
                        if (place.past_faces) boxes.fold_at_faces(place, s.t, sc, a);
                        ref_gain[v] = a.ref_var;
                        // The reference reads the volume continued beyond its faces (the filters read it
                        // clamped, as extraction does): near a face it is then still the gradient there.
                        const int e = s.axis;
                        const std::array<double, 3> gr = boxes.reference_through_faces(a, sc.box, place);
                        g_ref[v] = boxes.physical(e, gr);
                        selection_at[v] = boxes.selection_k(boxes.edge_lines(sc.box, s.t), sigma);
                        boxes.evaluate_all(sc, a, s.t, selection_at[v], [&](std::size_t f, const Evaluation& ev) {
                            const Vec3 d = boxes.physical(e, ev.g) - g_ref[v];
                            at[f * nv + v] = {{float(d[0]), float(d[1]), float(d[2])},
                                              {float(ev.diff[0]), float(ev.diff[1]), float(ev.diff[2])},
                                              {float(ev.own[0]), float(ev.own[1]), float(ev.own[2])}};
                        });
                        if (v % kFloorEvery == 0 && groups.distance[v] >= std::size_t(kReach)) {
                            const std::size_t m = v / kFloorEvery;
                            floor_held[m] = bias_floor(boxes, sc.box, smoothed, s.t, e, &floor_b2[m * nf]);
                        }
                    }
                });
        });
    }

    // The rounding bootstrap's factors on every noise variance (none where it did not run).
    void apply_rounding(const RoundingFactors& rounding) {
        rounded = rounding.draws > 0;
        if (!rounded) return;
        for (std::size_t f = 0; f < nf; ++f)
            for (std::size_t v = 0; v < nv; ++v) {
                for (float& x : at[f * nv + v].own) x *= float(rounding.own[f]);
                for (float& x : at[f * nv + v].diff) x *= float(rounding.difference[f]);
            }
        for (auto& gains : ref_gain)
            for (double& x : gains) x *= rounding.reference;
    }

    // The surface direction at every vertex from filter `direction`, and the weights that project
    // noise variances across it.
    void set_direction(std::size_t direction) {
        for (std::size_t v = 0; v < nv; ++v) {
            const Vec3 g = difference(direction, v) + g_ref[v];
            const double len = std::sqrt(dot(g, g));
            dir[v] = len > 0 ? (1.0 / len) * g : Vec3{0, 0, 0};
            const int e = vertices[v].axis, a1 = (e + 1) % 3, a2 = (e + 2) % 3;
            perp_w[v] = perpendicular_weights(dir[v], e, sp);
            // The covariance is diagonal in the edge's frame, C = diag(c0 i_e, c1 i_a1, c2 i_a2) with
            // i the inverse squared spacings; projected across the direction d by P = I - d d',
            // its squared trace is sum_ab C_a C_b P_ab^2.
            auto p2 = [&](int a, int b) {
                const double p = (a == b ? 1.0 : 0.0) - dir[v][a] * dir[v][b];
                return p * p;
            };
            const double ie = inverse_square(e), i1 = inverse_square(a1), i2 = inverse_square(a2);
            square_w[v] = {ie * ie * p2(e, e),      i1 * i1 * p2(a1, a1),    i2 * i2 * p2(a2, a2),
                           2 * ie * i1 * p2(e, a1), 2 * ie * i2 * p2(e, a2), 2 * i1 * i2 * p2(a1, a2)};
        }
    }

    // The squared slope at every vertex from filter `direction`, its noise at level noise2
    // removed, and floored at a twentieth of the median, which it returns.
    double surface_slopes(std::size_t direction, double noise2) {
        for (std::size_t v = 0; v < nv; ++v) {
            const Sampled& o = at[direction * nv + v];
            const Vec3 g = difference(direction, v) + g_ref[v];
            const int e = vertices[v].axis;
            const double g2 = dot(g, g);
            const double own =
                weighted(o.own, {inverse_square(e), inverse_square((e + 1) % 3), inverse_square((e + 2) % 3)});
            slope2[v] = std::max(g2 - noise2 * own, 0.1 * g2);
            if (groups.distance[v] < std::size_t(all[direction].radius())) {
                // The filter reads past a face here and, clamped there, sees the slope too
                // shallow (on a ramp, half of it at the face). The reference, reading the volume
                // continued, does not: its slope along the direction, its noise share removed.
                const double p = dot(g_ref[v], dir[v]);
                double noise = 0;
                for (int L = 0; L < 3; ++L) {
                    const int a = (e + L) % 3;
                    noise += ref_gain[v][std::size_t(L)] * inverse_square(a) * dir[v][a] * dir[v][a];
                }
                slope2[v] = std::max(p * p - noise2 * noise, 0.1 * p * p);
            }
        }
        // A floor on the slope keeps the few vertices where the surface is nearly flat in value
        // (saddles, the volume border) from dominating the ratios.
        std::vector<double> sorted = slope2;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(nv / 2), sorted.end());
        const double median2 = sorted[nv / 2];
        for (double& g2 : slope2) g2 = std::max(g2, 0.05 * median2);
        return median2;
    }

    // Farid7's perpendicular difference energy at each vertex and its noise gain, summed per group
    // (the baseline each candidate's margin is measured from), and each candidate's.
    void energies() {
        base.fill(RefitSums{});
        for (std::size_t v = 0; v < nv; ++v) {
            const Sampled& o = at[farid7() * nv + v];
            RefitSums& b = base[groups.of[v]];
            base_x[v] = perpendicular_energy(difference(farid7(), v), dir[v]);
            b.e += base_x[v], b.e2 += base_x[v] * base_x[v];
            b.g += weighted(o.diff, perp_w[v]);
        }
        // Each candidate's perpendicular difference energy and its noise gain, summed over the vertices.
        parallel_filters([&](std::size_t f) {
            // One read of the filter's entries: the refit's margin measures each vertex's energy x
            // against Farid7's b scaled by the ratio c of the two gains, known only at the end, so
            // the sums of x, x^2 and x b are kept and sum (x - c b)^2 formed from them.
            std::array<RefitSums, kReach + 1>& sums = refit_sums[f];
            sums.fill(RefitSums{});
            double own = 0;
            for (std::size_t v = 0; v < nv; ++v) {
                const Sampled& o = at[f * nv + v];
                Shares& w = shares[f * nv + v];
                RefitSums& r = sums[groups.of[v]];
                const double xg = weighted(o.diff, perp_w[v]), own_perp = weighted(o.own, perp_w[v]);
                own += own_perp;
                const double x = perpendicular_energy(difference(f, v), dir[v]);
                r.e += x, r.e2 += x * x, r.eb += x * base_x[v], r.g += xg;
                const std::array<double, 6>& q = square_w[v];
                const double c0 = o.diff[0], c1 = o.diff[1], c2 = o.diff[2];
                w.own = float(own_perp), w.x = float(x), w.gain = float(xg);
                w.gain2 = float(c0 * c0 * q[0] + c1 * c1 * q[1] + c2 * c2 * q[2] + c0 * c1 * q[3] + c0 * c2 * q[4] +
                                c1 * c2 * q[5]);
            }
            own_gain[f] = own;
        });
    }

    // sigma^2 is known only as well as the residual estimate (kSigmaUncertainty), and every
    // bias estimate subtracts sigma^2 times the large noise gain of the reference (whose
    // effective variance at the vertices also feels that vertices sit where the noisy values
    // cross iso). So the difference's noise level is refitted, within that uncertainty, to what
    // the differences show. Each candidate's energy / gain is that level plus its bias^2 / gain:
    // an upper bound on it, so the least is the tightest -- counted with kRefitMargin standard
    // errors of the candidate's own share, so that the least of a hundred estimates does not
    // fall below the level by chance (the bias of the lower quartile, an earlier rule, came from
    // the biased candidates it includes; two standard errors of the whole energy, the next,
    // over-subtracted on clean rounded data until every bias read 0). Only candidates whose own
    // noise is below the reference's count: their difference's noise is the reference's, whose
    // effective variance is what is refitted (filters near the unnormalisable limit, such as
    // goss:2:5, carry several times the reference's noise, and theirs does not feel the
    // crossing the same way). Nor do those whose derivative alone does (near_unnormalisable):
    // cross smoothing brings goss:2:5+s1.2's noise below the reference's, but the goss:2:5 and
    // goss:2:9 families read up to 7 % below their model on the sweep's spheres, and as the
    // least ratio one invented bias on every other candidate (evaluate_auto_filter sweep 10,
    // the flat sphere at relative noise 1.6, draw 6: goss:0:7+s2 at 1.30x farid7; all 180
    // runs 1.0017 against 1.0034 with them; no pick of the 168 case runs moved).
    // With white noise each group of vertices at one distance from the faces (FaceGroups) may
    // then raise its own level: next to a face the differences show more noise than even the
    // folded weights give (fold_at_faces), and an excess common to every candidate reads as
    // bias on all of them, and the pick among them follows its noise. Before the folding the
    // excess was 1.44x the model where the edge lies in a face, and on a tilted plane at
    // relative noise 1.6 it read 12-21 deg of bias on every smoother; with it, the groups'
    // own levels still keep the sweep's plane at relative noise 2.1 (draw 2) from a goss
    // smoother at 1.34x farid7's error (evaluate_auto_filter sweep).
    void refit_levels() {
        const double high2 = sigma * sigma, low2 = std::min(sigma_low, sigma) * std::min(sigma_low, sigma);
        double reference_gain = 0;
        for (std::size_t v = 0; v < nv; ++v) reference_gain += weighted(ref_gain[v], perp_w[v]);
        const double band = (1 + kSigmaUncertainty) * (1 + kSigmaUncertainty);
        auto all_groups = [&](const std::array<RefitSums, kReach + 1>& per_group) {
            RefitSums t;
            for (std::size_t k = 0; k < groups.count; ++k) {
                const RefitSums& r = per_group[k];
                t.e += r.e, t.e2 += r.e2, t.eb += r.eb, t.g += r.g;
            }
            return t;
        };
        // The candidates the refit weighs (the same for every group of vertices).
        std::vector<char> refits(filters.size());
        for (std::size_t f = 0; f < filters.size(); ++f)
            refits[f] =
                all_groups(refit_sums[f]).g > 0 && own_gain[f] <= reference_gain && !boxes.near_unnormalisable(f);
        // The least ratio over the candidates, from the sums over some vertices (sums_of(f), and
        // Farid7's b, over n vertices), clamped to the band.
        struct Level {
            double level2;
            std::size_t setter;  // the candidate whose bound set it (filters.size(): none)
        };
        auto refit = [&](auto&& sums_of, const RefitSums& b, std::size_t n) {
            double least = HUGE_VAL;
            std::size_t least_setter = filters.size();
            for (std::size_t f = 0; f < filters.size(); ++f) {
                const RefitSums r = sums_of(f);
                if (!refits[f] || !(r.g > 0)) continue;
                // The standard error of what sets this candidate's ratio apart from Farid7's: the
                // per-vertex energy less Farid7's scaled by the gains' ratio. The reference's own
                // noise energy, the bulk of every candidate's, is common to both and cancels there
                // (and from the bias estimates with the refitted level): only the candidate's own
                // share can make the least ratio fall below the level by chance.
                const double bound = (r.e + kRefitMargin * std::sqrt(contrast_spread(r, b, double(n)))) / r.g;
                if (bound < least) least = bound, least_setter = f;
            }
            if (!(least < HUGE_VAL && high2 > 0)) return Level{high2, filters.size()};
            return Level{std::clamp(least, low2 / band, high2 * band), least_setter};
        };
        const Level all_level = refit([&](std::size_t f) { return all_groups(refit_sums[f]); }, all_groups(base), nv);
        s2 = all_level.level2;
        level2.fill(s2);
        setter.fill(all_level.setter);
        // A group's own fit only raises its level: a group's least ratio rests on fewer vertices,
        // and lowered, the level shows every other candidate's misfit of the model as bias (on a
        // rounded tilted plane the inside's fit was 0.68x the level of all, and every estimate
        // doubled). Rounded data keep one level: the misfit at the faces is white noise's, and on
        // the clean rounded height field the nearest group's fit, 1.75x the level of all, held real
        // biases (central+s2 estimated 1.41 deg, measured 1.80).
        if (!rounded && groups.count > 1)
            for (std::size_t k = 0; k < groups.count; ++k) {
                const Level own = refit([&](std::size_t f) { return refit_sums[f][k]; }, base[k], groups.size[k]);
                if (own.level2 > s2) level2[k] = own.level2, setter[k] = own.setter;
            }
    }

    // The squared bias at each vertex, in gradient units: its excess energy x - level^2
    // gain (its group's refitted level), shrunk toward the mean excess of its group of
    // vertices (at one distance from the faces) as far as noise makes it uncertain
    // (empirical Bayes: the weight on the vertex's own excess is the spread of the true
    // biases over that spread plus the excess's noise variance). With noise the mean of the
    // group serves every vertex, since one vertex's excess is mostly noise; on clean data
    // each vertex keeps its own, which matters because the mean angle grows as the square
    // root of the squared bias: a bias concentrated on a few vertices (where the surface
    // meets a face at a grazing angle, say) costs far less mean angle than the same mean
    // squared bias spread evenly.
    void settle(std::size_t f) {
        const std::size_t G = groups.count;
        Shares* en = &shares[f * nv];
        auto excess = [&](std::size_t v) { return double(en[v].x) - level2[groups.of[v]] * double(en[v].gain); };
        // The variance of one vertex's excess from noise: x is the squared length of the
        // perpendicular bias b plus Gaussian noise of covariance C, so 2 tr(C^2) + 4 b'Cb,
        // the last taken as 2 |b|^2 tr C.
        auto noise_variance = [&](std::size_t v, double b2_mean) {
            const double n2 = level2[groups.of[v]];
            return 2 * n2 * n2 * double(en[v].gain2) + 2 * n2 * double(en[v].gain) * std::max(b2_mean, 0.0);
        };
        std::array<double, kReach + 1> mean{}, spread{}, noise2{};
        // Per group, the sums of this candidate's energies against its group's level setter's
        // (below: the standard error of the mean excess), where another candidate set it.
        std::array<RefitSums, kReach + 1> mine{}, setters{};
        for (std::size_t v = 0; v < nv; ++v) {
            const std::size_t k = groups.of[v], c = setter[k];
            mean[k] += excess(v);
            if (c == f || c >= filters.size()) continue;
            const double x = en[v].x, xc = shares[c * nv + v].x;
            mine[k].e += x, mine[k].e2 += x * x, mine[k].eb += x * xc, mine[k].g += en[v].gain;
            setters[k].e += xc, setters[k].e2 += xc * xc, setters[k].g += shares[c * nv + v].gain;
        }
        for (std::size_t k = 0; k < G; ++k) mean[k] /= double(groups.size[k]);
        for (std::size_t v = 0; v < nv; ++v) {
            const std::size_t k = groups.of[v];
            const double d = excess(v) - mean[k], n = noise_variance(v, mean[k]);
            spread[k] += d * d - n, noise2[k] += n * n;
        }
        // The spread of the biases themselves, per group: what the excesses spread beyond their
        // noise, less two standard errors of that sum were there no spread of biases at all (so
        // that noise does not pass for one). The excess is about exponential then (a squared
        // length in the plane), its squared deviation of variance 8 n^2 for noise variance n.
        std::array<double, kReach + 1> true_spread{};
        for (std::size_t k = 0; k < G; ++k)
            true_spread[k] = std::max(0.0, (spread[k] - 2 * std::sqrt(8 * noise2[k])) / double(groups.size[k]));
        // What each vertex's excess is shrunk toward: its group's mean, itself shrunk toward 0 as
        // far as noise makes the mean uncertain (positive-part James-Stein: the factor
        // 1 - se^2 / mean^2). The mean excess is the candidate's energy less the level's
        // setter's scaled by their gains' ratio, so its standard error is that contrast's: the
        // reference's own noise, common to both, cancels (where the band clamps the level, the
        // candidate of the least bound still serves: what moves one candidate's rank against
        // the others is what it does not share with them). Of that error only the share noise
        // makes counts, the share the vertices' shrinkage gives noise (1 - weight), since on
        // clean data the contrast spreads with the biases alone and their mean is what it is.
        // Where the surface moves by a voxel under the noise, the error is as large as a
        // smoother's whole noise variance, and an excess of under one standard error had read
        // as 8.6 deg of bias on Farid7 (80^3 sphere at 3 %, seed 404; on six other draws it
        // read none), enough to rank first the smoother it beats.
        std::array<double, kReach + 1> target = mean, noise_share{};
        for (std::size_t v = 0; v < nv; ++v) {
            const std::size_t k = groups.of[v];
            const double n = noise_variance(v, mean[k]);
            noise_share[k] += n > 0 ? n / (true_spread[k] + n) : 0.0;
        }
        for (std::size_t k = 0; k < G; ++k) {
            const double count = double(groups.size[k]);
            if (!(setters[k].g > 0) || !(mean[k] > 0) || count < 2) continue;
            const double se2 =
                noise_share[k] / count * contrast_spread(mine[k], setters[k], count) / (count * (count - 1));
            target[k] = mean[k] * std::max(0.0, 1 - se2 / (mean[k] * mean[k]));
        }
        // And at the floor's vertices, the same with each squared bias raised to its floor:
        // the rise, over those vertices, is what the floor adds to the mean (nothing, and no
        // sampling noise, where every bias estimate is above its floor). Each floor is shrunk
        // as the excess it bounds is, toward its group's mean floor by the same weight: with
        // noise, every vertex's excess is its group's mean, and floors left to vary from vertex
        // to vertex would put back a spread of biases the shrinkage found no evidence for
        // (all 56 cases: 1.0094 / 1.0086 / 1.0092 on seeds 7 / 101 / 202 against 1.0106 /
        // 1.0101 / 1.0096 unshrunk; noisy f32 metaballs 1.075 to 1.000).
        std::array<double, kReach + 1> floor_mean{};
        std::array<std::size_t, kReach + 1> floor_count{};
        for (std::size_t m = 0; m < floors; ++m)
            if (floor_held[m]) {
                const std::size_t k = groups.of[m * kFloorEvery];
                floor_mean[k] += double(floor_b2[m * nf + f]), ++floor_count[k];
            }
        for (std::size_t k = 0; k < G; ++k)
            if (floor_count[k] > 0) floor_mean[k] /= double(floor_count[k]);
        double sum = 0, bias2_sum = 0, floor_rise = 0, floor_bias2_rise = 0;
        for (std::size_t v = 0; v < nv; ++v) {
            const std::size_t k = groups.of[v];
            const double n = noise_variance(v, mean[k]), weight = n > 0 ? true_spread[k] / (true_spread[k] + n) : 1.0;
            const double bias2 = std::max(0.0, target[k] + weight * (excess(v) - mean[k]));
            en[v].bias2 = float(bias2);
            bias2_sum += bias2;
            const Shares& o = en[v];
            const Scaled& w = scaled[v];
            const double noise = double(o.own) * w.noise, risk = h(w.bias * bias2 + noise);
            sum += risk;
            if (!holds_floor(v)) continue;
            const std::size_t m = v / kFloorEvery;
            const double raised = weight * double(floor_b2[m * nf + f]) + (1 - weight) * floor_mean[k];
            floor_shrunk[m * nf + f] = float(raised);
            if (raised > bias2) floor_rise += h(w.bias * raised + noise) - risk, floor_bias2_rise += raised - bias2;
        }
        bias2_mean[f] = (bias2_sum + per_sampled * floor_bias2_rise) / double(nv);
        total[f] = sum + per_sampled * floor_rise;
        floor_added[f] = per_sampled * floor_rise;
    }

    // The shares of the final estimate: bias alone and noise alone.
    void shares_of(std::size_t f, FilterRisk& risk) const {
        const double deg = 180.0 / kPi;
        double noise = 0, bias = 0, bias_rise = 0;
        for (std::size_t v = 0; v < nv; ++v) {
            const Shares& o = shares[f * nv + v];
            const Scaled& w = scaled[v];
            noise += h(double(o.own) * w.noise);
            bias += h(w.bias * double(o.bias2));
            if (const double raised = floor_of(f, v); raised > double(o.bias2))
                bias_rise += h(w.bias * raised) - h(w.bias * double(o.bias2));
        }
        bias += per_sampled * bias_rise;
        risk.error = deg * total[f] / double(nv);
        risk.noise_error = deg * noise / double(nv);
        risk.bias_error = deg * bias / double(nv);
        risk.floor_error = deg * floor_added[f] / double(nv);
    }

    const Volume& volume;
    const std::vector<SurfaceVertex>& vertices;
    const std::vector<GradientFilter>& filters;  // the candidates
    const std::vector<GradientFilter> all;       // and Farid7 last
    const BoxEvaluator boxes;
    const std::size_t nf, nv;
    const double sigma, sigma_low;
    const Vec3 sp;
    // Per vertex and filter (Sampled, Shares). Every entry is written before it is read. About 10
    // MB in all (56 bytes a filter and vertex), on huge pages: on a virtual machine each first
    // touch of a 4 KiB page costs ~10 us (five arrays on small pages cost 1,000 faults, 10 ms).
    const std::shared_ptr<void> at_memory;
    Sampled* const at;
    const std::shared_ptr<void> shares_memory;
    Shares* const shares;
    std::vector<Vec3> g_ref;                      // the reference's gradient at each vertex
    std::vector<std::array<double, 3>> ref_gain;  // the reference's own variance per component
    std::vector<double> selection_at;             // the selection term at each vertex
    const FaceGroups groups;
    // The bias floor (bias_floor) at every kFloorEvery-th vertex whose box lies inside the volume:
    // per such vertex, a row of nf. Where the box reaches past a face, the face voxels repeated
    // there and smoothed into the box would bend what the filters read (on a tilted plane, exact
    // for every filter inside the volume, central's estimate rose from 1.21 to 1.34 deg).
    const std::size_t floors;
    std::vector<float> floor_b2, floor_shrunk;
    std::vector<char> floor_held;
    // What a rise at the floor's vertices stands for: the vertices each one samples. Where no floor
    // is held (a box past a face) the rise counts as 0, as a lower bound should.
    const double per_sampled;
    bool rounded = false;  // whether the rounding bootstrap ran
    const MeanAngleTable& h;
    // Per vertex: the surface direction, the squared slope, and the perpendicular noise trace's
    // weights of each component's variance (perpendicular_weights), physical units.
    std::vector<Vec3> dir;
    std::vector<double> slope2;
    std::vector<std::array<double, 3>> perp_w;
    // And the weights of the squared trace of that perpendicular covariance: for variances c per
    // component (before the spacing), c0^2 q0 + c1^2 q1 + c2^2 q2 + c0 c1 q3 + c0 c2 q4 + c1 c2 q5.
    std::vector<std::array<double, 6>> square_w;
    struct Scaled {
        double noise, bias;  // what turns the own noise variance and a squared bias into the table's T
    };
    std::vector<Scaled> scaled;
    std::vector<double> own_gain, total, floor_added, bias2_mean;  // per candidate
    // Per candidate and group of vertices (FaceGroups): the sums the refit of the difference's
    // noise level reads.
    std::vector<std::array<RefitSums, kReach + 1>> refit_sums;
    std::array<double, kReach + 1> level2{};       // the difference's refitted noise variance, per group
    std::array<std::size_t, kReach + 1> setter{};  // the candidate whose bound set each group's level
    double s2;                                     // the level of all vertices
    std::vector<double> base_x;                    // Farid7's perpendicular difference energy
    std::array<RefitSums, kReach + 1> base{};      // and its sums per group
};

}  // namespace

RiskEstimate estimate_filter_risks(const Volume& volume, double iso, const std::vector<SurfaceVertex>& vertices,
                                   const std::vector<GradientFilter>& filters, double sigma, double sigma_low,
                                   double value_step) {
    RiskEstimate out;
    out.sigma = sigma;
    out.risks.resize(filters.size());
    out.vertices = vertices.size();
    if (vertices.empty() || filters.empty()) return out;

    RiskPasses p(volume, vertices, filters, sigma, sigma_low);
    p.read_vertices();
    const RoundingFactors rounding =
        rounding_factors(volume, iso, vertices, p.g_ref, p.selection_at, p.boxes, sigma, sigma_low, value_step);
    p.apply_rounding(rounding);
    out.rounding_draws = rounding.draws;
    for (std::size_t f = 0; f < filters.size(); ++f)
        out.risks[f].noise_factor = rounding.draws > 0 ? rounding.own[f] : 1.0;

    // The surface direction and slope come from one filter: first Farid7 (the least noise), then
    // the filter that estimate ranks best (noise and detail balanced), until the ranking settles.
    std::size_t direction = p.farid7();
    for (int pass = 0; pass < 3; ++pass) {
        p.set_direction(direction);
        p.energies();
        p.refit_levels();
        out.sigma = std::sqrt(p.s2);
        const double median2 = p.surface_slopes(direction, p.s2);
        out.surface_slope = std::sqrt(median2);
        const double min_spacing = std::min({p.sp[0], p.sp[1], p.sp[2]});
        out.relative_noise = median2 > 0 ? out.sigma / (std::sqrt(median2) * min_spacing) : 0.0;
        // What turns a filter's own variances and squared bias at a vertex into the table's T.
        for (std::size_t v = 0; v < p.nv; ++v) p.scaled[v] = {p.s2 / p.slope2[v], kBiasWeight / p.slope2[v]};
        p.parallel_filters([&](std::size_t f) { p.settle(f); });
        std::size_t best = 0;
        for (std::size_t f = 1; f < filters.size(); ++f)
            if (p.total[f] < p.total[best]) best = f;
        if (best == direction) break;
        direction = best;
    }
    p.parallel_filters([&](std::size_t f) {
        out.risks[f].bias2 = p.bias2_mean[f];
        p.shares_of(f, out.risks[f]);
    });
    return out;
}

}  // namespace isokit
