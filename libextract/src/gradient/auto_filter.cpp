#include "isokit/gradient/auto_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "isokit/gradient/filter_risk.hpp"
#include "isokit/gradient/noise_estimate.hpp"
#include "isokit/metrics/timer.hpp"

namespace isokit {

namespace {

std::string fixed(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

// Whether the bias floor raised an estimate by more than the reason's two decimals round away.
bool floor_shown(const AutoFilterCandidate& k) { return k.floor_error > 0.005; }

}  // namespace

std::vector<FilterSpec> auto_filter_candidates() {
    std::vector<FilterSpec> out;
    for (FilterKind k :
         {FilterKind::central, FilterKind::sobel, FilterKind::zucker_hummel, FilterKind::farid5, FilterKind::farid7}) {
        FilterSpec s;
        s.kind = k;
        out.push_back(s);
    }
    for (double sigma : {0.0, 0.5, 0.8, 1.2, 1.6, 2.0}) {
        if (sigma > 0) {
            FilterSpec c;
            c.cross_sigma = sigma;
            out.push_back(c);
        }
        for (int taps : {5, 7, 9, 11})
            for (double alpha : {0.0, 2.0, 4.0, 8.0, 16.0}) {
                if (alpha == 0 && ((taps - 1) / 2) % 2 == 0) continue;  // not normalisable
                FilterSpec g;
                g.kind = FilterKind::goss;
                g.taps = taps;
                g.alpha = alpha;
                g.cross_sigma = sigma;
                out.push_back(g);
            }
    }
    return out;
}

AutoFilterChoice choose_filter(const Volume& volume, double iso, std::size_t max_vertices) {
    AutoFilterChoice c;
    Timer stage;
    const auto range = value_range(volume, volume.source.empty() ? "volume" : volume.source);
    c.timings.range = stage.seconds();
    stage.reset();
    std::size_t residual_samples = 0;
    c.residual_sigma = residual_noise_sigma(volume, kAutoFilterResidualSamples, &residual_samples);
    c.residual_samples = residual_samples;
    const double step = value_step(volume);
    c.rounding_sigma = step / std::sqrt(12.0);
    c.sigma = std::max(c.residual_sigma, c.rounding_sigma);
    c.timings.noise = stage.seconds();
    c.sigma_fraction = range[1] > range[0] ? c.sigma / (range[1] - range[0]) : 0.0;

    const std::vector<FilterSpec> specs = auto_filter_candidates();
    std::vector<GradientFilter> filters;
    for (const FilterSpec& s : specs) filters.push_back(make_filter(s));
    stage.reset();
    const std::vector<SurfaceVertex> vertices = sample_surface_vertices(volume, iso, max_vertices);
    c.timings.vertices = stage.seconds();
    stage.reset();
    const RiskEstimate risk = estimate_filter_risks(volume, iso, vertices, filters, c.sigma, c.residual_sigma, step);
    c.timings.risks = stage.seconds();
    c.vertices = risk.vertices;
    c.surface_slope = risk.surface_slope;
    c.relative_noise = risk.relative_noise;
    c.rounding_draws = risk.rounding_draws;

    if (vertices.empty()) {
        FilterSpec paper;
        paper.kind = FilterKind::goss;
        c.spec = paper;
        c.name = filter_name(paper);
        c.reason =
            "The iso value crosses no grid edge: there is no surface to estimate errors on, so auto takes "
            "the paper's filter " +
            c.name + ".";
        return c;
    }
    for (std::size_t i = 0; i < specs.size(); ++i)
        c.ranking.push_back({filter_name(specs[i]), risk.risks[i].error, risk.risks[i].bias_error,
                             risk.risks[i].noise_error, risk.risks[i].noise_factor, risk.risks[i].floor_error});
    // Ties go to the earlier, cheaper candidate: the list starts with the small filters.
    std::vector<std::size_t> order(specs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return risk.risks[a].error < risk.risks[b].error; });
    std::vector<AutoFilterCandidate> ranked;
    for (std::size_t i : order) ranked.push_back(c.ranking[i]);
    c.ranking.swap(ranked);
    c.spec = specs[order.front()];
    c.name = c.ranking.front().name;
    c.predicted_error = c.ranking.front().predicted_error;

    const AutoFilterCandidate& best = c.ranking.front();
    const auto raised = std::count_if(c.ranking.begin(), c.ranking.end(), floor_shown);
    std::string why =
        "Noise sigma " + fixed(c.sigma, 4) + " (" + fixed(100 * c.sigma_fraction, 2) + " % of the value range" +
        (c.rounding_sigma > c.residual_sigma
             ? std::string(", the floor rounding to the value step sets; the residual shows ") +
                   fixed(c.residual_sigma, 4)
             : std::string()) +
        ") moves the surface by " + fixed(c.relative_noise, 3) + " voxels. At " + std::to_string(c.vertices) +
        " surface vertices each of the " + std::to_string(specs.size()) +
        " candidates was compared with a windowed ideal derivative reading the volume continued past its "
        "faces, its known noise share removed" +
        (c.rounding_draws > 0 ? "; with too little noise to dither the rounding, its error is not white noise, so each "
                                "candidate's noise was measured on the data rounded again at " +
                                    std::to_string(c.rounding_draws) + " vertices"
                              : std::string()) +
        "; each candidate's bias was held at least to what it shows on the data smoothed, which raised " +
        std::to_string(raised) + " of the estimates: " + c.name + " has the least estimated mean normal error, " +
        fixed(best.predicted_error, 2) + " deg (bias alone " + fixed(best.bias_error, 2) + ", noise alone " +
        fixed(best.noise_error, 2) +
        (floor_shown(best) ? ", the floor adding " + fixed(best.floor_error, 2) : std::string()) + ")";
    for (std::size_t i = 1; i < c.ranking.size() && i < 4; ++i)
        why += "; " + c.ranking[i].name + " " + fixed(c.ranking[i].predicted_error, 2);
    why += ". ";
    if (best.noise_error > 2 * best.bias_error)
        why += "Noise dominates: the choice smooths until the detail it loses costs more than the noise it removes.";
    else if (best.bias_error > 2 * best.noise_error)
        why += "Detail dominates: the choice keeps the high frequencies the data has.";
    else why += "Bias and noise balance at this choice.";
    c.reason = why;
    return c;
}

}  // namespace isokit
