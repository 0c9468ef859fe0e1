#include "bench_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "isokit/render/plot.hpp"
#include "isokit/render/report.hpp"

namespace isokit::cli {

namespace {

std::string printf_string(const char* fmt, auto... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, fmt, args...);
    return buf;
}

// "Nice" tick values covering [lo, hi] for a linear axis.
std::vector<double> linear_ticks(double lo, double hi) {
    const double span = hi - lo;
    const double step = render::nice_step(span, 6);
    std::vector<double> t;
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-12 * span; v += step) t.push_back(v);
    return t;
}

}  // namespace

std::string bench_table(const FilterBenchmark& b) {
    std::string out = printf_string("%-18s %10s %10s %9s %10s %8s %8s %8s %8s  %s\n", "filter", "seconds", "normals_s",
                                    "vertices", "Mvert/s", "mean", "rms", "p95", "max", "pareto");
    for (const auto& r : b.rows) {
        out += printf_string("%-18s %10.4f %10.4f %9zu %10.3f ", r.name.c_str(), r.seconds, r.normals_seconds,
                             r.vertices, r.vertices_per_second / 1e6);
        if (r.error)
            out += printf_string("%8.2f %8.2f %8.2f %8.2f  %s\n", r.error->mean, r.error->rms, r.error->p95,
                                 r.error->max, r.pareto ? "*" : "");
        else out += printf_string("%8s %8s %8s %8s\n", "-", "-", "-", "-");
    }
    return out;
}

std::string bench_csv(const FilterBenchmark& b) {
    std::string out = "filter,seconds,normals_seconds,vertices,triangles,vertices_per_second,mean,rms,p95,max,pareto\n";
    for (const auto& r : b.rows) {
        out += printf_string("%s,%.6f,%.6f,%zu,%zu,%.1f,", r.name.c_str(), r.seconds, r.normals_seconds, r.vertices,
                             r.triangles, r.vertices_per_second);
        if (r.error)
            out += printf_string("%.4f,%.4f,%.4f,%.4f,%d\n", r.error->mean, r.error->rms, r.error->p95, r.error->max,
                                 r.pareto ? 1 : 0);
        else out += ",,,,0\n";
    }
    return out;
}

std::string bench_svg(const FilterBenchmark& b, const std::string& title) {
    std::vector<const FilterBenchmarkRow*> rows;
    for (const auto& r : b.rows)
        if (r.error && r.seconds > 0) rows.push_back(&r);
    const int W = 860, H = 560, L = 70, R = 200, T = 50, B = 60;
    const double pw = W - L - R, ph = H - T - B;
    double tmin = INFINITY, tmax = 0, emax = 0;
    for (const auto* r : rows) {
        tmin = std::min(tmin, r->seconds);
        tmax = std::max(tmax, r->seconds);
        emax = std::max(emax, r->error->mean);
    }
    if (rows.empty()) tmin = 0.001, tmax = 1, emax = 1;
    // Time on a log axis (filters differ by factors), error linear from 0.
    double lx0 = std::floor(std::log10(tmin) * 4) / 4, lx1 = std::ceil(std::log10(tmax) * 4) / 4;
    if (lx1 - lx0 < 0.5) lx0 -= 0.25, lx1 += 0.25;
    const double ey1 = emax > 0 ? emax * 1.08 : 1;
    auto X = [&](double t) { return L + pw * (std::log10(t) - lx0) / (lx1 - lx0); };
    auto Y = [&](double e) { return T + ph * (1 - e / ey1); };

    std::string s = printf_string(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
        "font-family=\"DejaVu Sans, sans-serif\" font-size=\"11\">\n<rect width=\"100%%\" height=\"100%%\" "
        "fill=\"white\"/>\n",
        W, H, W, H);
    s += printf_string("<text x=\"%d\" y=\"24\" font-size=\"15\" text-anchor=\"middle\">%s</text>\n", L + int(pw / 2),
                       render::escape_markup(title).c_str());
    s += printf_string("<rect x=\"%d\" y=\"%d\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#444\"/>\n", L, T, pw,
                       ph);
    for (double e : linear_ticks(0, ey1)) {
        s += printf_string("<line x1=\"%d\" x2=\"%g\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", L, L + pw, Y(e),
                           Y(e));
        s += printf_string("<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n", L - 6, Y(e) + 4, e);
    }
    for (int dec = int(std::floor(lx0)); dec <= int(std::ceil(lx1)); ++dec)
        for (int m : {1, 2, 5}) {
            const double t = m * std::pow(10.0, dec);
            const double lt = std::log10(t);
            if (lt < lx0 - 1e-9 || lt > lx1 + 1e-9) continue;
            s += printf_string("<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%d\" y2=\"%g\" stroke=\"#ddd\"/>\n", X(t), X(t), T,
                               T + ph);
            s += printf_string("<text x=\"%.1f\" y=\"%g\" text-anchor=\"middle\">%g</text>\n", X(t), T + ph + 16, t);
        }
    s += printf_string(
        "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">extraction time, seconds (median of %d, log "
        "scale)</text>\n",
        L + int(pw / 2), H - 18, b.repeat);
    s += printf_string(
        "<text transform=\"translate(20 %d) rotate(-90)\" text-anchor=\"middle\">mean angular error of "
        "vertex normals, degrees</text>\n",
        T + int(ph / 2));
    // The front, fastest first: a staircase line through its members.
    std::vector<const FilterBenchmarkRow*> front;
    for (const auto* r : rows)
        if (r->pareto) front.push_back(r);
    std::sort(front.begin(), front.end(), [](auto* a, auto* c) { return a->seconds < c->seconds; });
    if (!front.empty()) {
        std::string pts;
        for (std::size_t i = 0; i < front.size(); ++i) {
            if (i > 0) pts += printf_string("%.1f,%.1f ", X(front[i]->seconds), Y(front[i - 1]->error->mean));
            pts += printf_string("%.1f,%.1f ", X(front[i]->seconds), Y(front[i]->error->mean));
        }
        s += "<polyline fill=\"none\" stroke=\"#c0392b\" stroke-width=\"1.5\" points=\"" + pts + "\"/>\n";
    }
    for (const auto* r : rows) {
        const char* colour = r->pareto ? "#c0392b" : r->spec.kind == FilterKind::goss ? "#2e86c1" : "#555";
        s += printf_string(
            "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%d\" fill=\"%s\"><title>%s: %.4f s, %.2f deg</title>"
            "</circle>\n",
            X(r->seconds), Y(r->error->mean), r->pareto ? 5 : 3, colour, render::escape_markup(r->name).c_str(),
            r->seconds, r->error->mean);
        if (r->pareto || r->spec.kind != FilterKind::goss)
            s += printf_string("<text x=\"%.1f\" y=\"%.1f\" fill=\"%s\">%s</text>\n", X(r->seconds) + 7,
                               Y(r->error->mean) + 4, colour, render::escape_markup(r->name).c_str());
    }
    // Legend.
    const int lx = L + int(pw) + 16;
    s += printf_string(
        "<circle cx=\"%d\" cy=\"%d\" r=\"5\" fill=\"#c0392b\"/><text x=\"%d\" y=\"%d\">Pareto front</text>\n", lx,
        T + 10, lx + 10, T + 14);
    s += printf_string(
        "<circle cx=\"%d\" cy=\"%d\" r=\"3\" fill=\"#2e86c1\"/><text x=\"%d\" y=\"%d\">Goss (alpha:taps)</text>\n", lx,
        T + 30, lx + 10, T + 34);
    s += printf_string(
        "<circle cx=\"%d\" cy=\"%d\" r=\"3\" fill=\"#555\"/><text x=\"%d\" y=\"%d\">other filters</text>\n", lx, T + 50,
        lx + 10, T + 54);
    int ly = T + 84;
    s += printf_string("<text x=\"%d\" y=\"%d\" font-weight=\"bold\">front</text>\n", lx, ly);
    for (const auto* r : front) {
        ly += 15;
        s += printf_string("<text x=\"%d\" y=\"%d\">%s  %.2f deg</text>\n", lx, ly,
                           render::escape_markup(r->name).c_str(), r->error->mean);
    }
    s += "</svg>\n";
    return s;
}

}  // namespace isokit::cli
