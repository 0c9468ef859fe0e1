#include "rounding_bootstrap.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "box_smoothing.hpp"
#include "isokit/counter_hash.hpp"
#include "table.hpp"

namespace isokit::risk_detail {

namespace {

// The rounding bootstrap draws once at every kRoundingEvery-th vertex (500 of the 1,500 auto
// samples: each factor's relative standard error is then about 1 / sqrt(500), 4.5 %, and mostly
// common to every filter, since they all read the same draws), and tries at most kRoundingAttempts
// shifts for one whose rounded edge crosses iso.
constexpr std::size_t kRoundingEvery = 3;
constexpr int kRoundingAttempts = 16;
constexpr std::size_t kMinRoundingDraws = 100;  // each factor then within about 10 %

template <class T>
RoundingFactors rounding_factors(const VolumeView<T>& view, double iso, const std::vector<SurfaceVertex>& vertices,
                                 const std::vector<Vec3>& g_ref, const std::vector<double>& selection_at,
                                 const BoxEvaluator& boxes, double sigma, double sigma_low, double value_step) {
    RoundingFactors out;
    const std::size_t nf = boxes.size(), nv = vertices.size();
    out.own.assign(nf, 1.0), out.difference.assign(nf, 1.0);
    const double step = std::abs(value_step), added2 = std::max(0.0, sigma_low * sigma_low - step * step / 12);
    if (!(step > 0) || added2 >= step * step) return out;
    const std::size_t draws = (nv + kRoundingEvery - 1) / kRoundingEvery;
    struct Draw {
        bool used = false;
        double reference = 0, reference_model = 0;
    };
    std::vector<Draw> drawn(draws);
    std::vector<double> own(draws * nf), own_model(draws * nf), diff(draws * nf), diff_model(draws * nf);
    const double added = std::sqrt(added2), s2 = sigma * sigma, level = view.offset, per_step = 1 / step;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, draws, 8), [&](const tbb::blocked_range<std::size_t>& r) {
        BoxEvaluator::Scratch sc = boxes.scratch();
        Box field;
        for (std::size_t m = r.begin(); m != r.end(); ++m) {
            const std::size_t v = m * kRoundingEvery;
            const SurfaceVertex& s = vertices[v];
            const int e = s.axis;
            const FacePlace place = face_place(view.dims, s);
            const double length = std::sqrt(dot(g_ref[v], g_ref[v]));
            if (!(length > 0)) continue;
            // The vertex pass read this box already; reading it again costs less than keeping 500
            // boxes (14 MB) for the draws.
            fill_box(view, s, sc.box);
            built_once<BoxSmoothing>()(sc.box, field);
            // Each draw seeded by its vertex alone: the draws do not depend on which thread makes them.
            SplitMix64 rng{0x6a09e667f3bcc909ull ^ (std::uint64_t(v) * kGoldenGamma)};
            auto noise = [&] { return added > 0 ? added * std::sqrt(6.0) * (rng.uniform() + rng.uniform() - 1) : 0.0; };
            // Halves round up (std::round's away from zero costs a call a voxel; the tie is
            // immaterial on a smoothed field).
            auto rounded = [&](double f) { return level + step * std::floor((f - level) * per_step + 0.5); };
            // The smoothed field shifted by up to half a step either way: kept where its rounded
            // (and noisy) edge still crosses iso, as the data's did.
            double t = -1, shift = 0;
            for (int attempt = 0; attempt < kRoundingAttempts && t < 0; ++attempt) {
                shift = step * (rng.uniform() - 0.5);
                const double f0 = field.at(0, 0, 0) + shift, f1 = field.at(1, 0, 0) + shift;
                const double a = rounded(f0 + noise()), b = rounded(f1 + noise());
                if ((a >= iso) == (b >= iso)) continue;
                t = std::clamp((iso - a) / (b - a), 0.0, 1.0);
                // The box becomes the error field: rounded (and noisy) less smooth.
                for (std::size_t i = 0; i < field.v.size(); ++i) {
                    const double f = field.v[i] + shift;
                    sc.box.v[i] = rounded(f + noise()) - f;
                }
                sc.box.at(0, 0, 0) = a - f0, sc.box.at(1, 0, 0) = b - f1;
            }
            if (t < 0) continue;
            // Read past the faces as the data are: the filters clamped, the reference continued.
            if (place.past_faces) clamp_past_faces(sc.box, place);
            BoxEvaluator::AtT a = boxes.prepare(sc, t);
            if (place.past_faces) boxes.fold_at_faces(place, t, sc, a);
            const Vec3 reference = boxes.physical(e, boxes.reference_through_faces(a, sc.box, place));
            const Vec3 u = (1.0 / length) * g_ref[v];
            auto perpendicular = [&](const Vec3& d) { return perpendicular_energy(d, u); };
            const std::array<double, 3> w = perpendicular_weights(u, e, boxes.spacing());
            drawn[m] = {true, perpendicular(reference), s2 * weighted(a.ref_var, w)};
            boxes.evaluate_all(sc, a, t, selection_at[v], [&](std::size_t f, const Evaluation& ev) {
                const Vec3 d = boxes.physical(e, ev.g);
                own[m * nf + f] = perpendicular(d);
                own_model[m * nf + f] = s2 * weighted(ev.own, w);
                diff[m * nf + f] = perpendicular(d - reference);
                diff_model[m * nf + f] = s2 * weighted(ev.diff, w);
            });
        }
    });
    double reference_sum = 0, reference_model_sum = 0;
    std::vector<double> sums(4 * nf, 0.0);
    for (std::size_t m = 0; m < draws; ++m) {
        if (!drawn[m].used) continue;
        ++out.draws;
        reference_sum += drawn[m].reference, reference_model_sum += drawn[m].reference_model;
        for (std::size_t f = 0; f < nf; ++f) {
            sums[4 * f] += own[m * nf + f], sums[4 * f + 1] += own_model[m * nf + f];
            sums[4 * f + 2] += diff[m * nf + f], sums[4 * f + 3] += diff_model[m * nf + f];
        }
    }
    // Too few draws measure nothing (a 2^3 volume keeps 2, whose errors can be exactly 0):
    // below kMinRoundingDraws, or if even the reference saw no error, the white model stays.
    if (out.draws < kMinRoundingDraws || !(reference_sum > 0)) {
        out.draws = 0;
        return out;
    }
    auto ratio = [](double measured, double model) { return model > 0 ? measured / model : 1.0; };
    out.reference = ratio(reference_sum, reference_model_sum);
    for (std::size_t f = 0; f < nf; ++f) {
        out.own[f] = ratio(sums[4 * f], sums[4 * f + 1]);
        out.difference[f] = ratio(sums[4 * f + 2], sums[4 * f + 3]);
    }
    return out;
}

}  // namespace

RoundingFactors rounding_factors(const Volume& volume, double iso, const std::vector<SurfaceVertex>& vertices,
                                 const std::vector<Vec3>& g_ref, const std::vector<double>& selection_at,
                                 const BoxEvaluator& boxes, double sigma, double sigma_low, double value_step) {
    RoundingFactors out;
    visit(volume, [&](const auto& view) {
        out = rounding_factors(view, iso, vertices, g_ref, selection_at, boxes, sigma, sigma_low, value_step);
    });
    return out;
}

}  // namespace isokit::risk_detail
