#include "response_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "isokit/render/plot.hpp"
#include "isokit/render/report.hpp"

namespace isokit::cli {

namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

// Colour-blind-safe palette (Okabe & Ito).
const char* colour(std::size_t i) {
    static const char* palette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#F0E442", "#000000"};
    return palette[i % 8];
}

struct Frame {
    double left, top, width, height;
    double x0, x1, y0, y1;
    double x(double v) const { return left + (v - x0) / (x1 - x0) * width; }
    double y(double v) const { return top + height - (v - y0) / (y1 - y0) * height; }
};

void axes(std::ostringstream& s, const Frame& f, double xstep, double ystep, const std::string& xlabel,
          const std::string& ylabel, bool integer_x) {
    s << "<rect x='" << num(f.left) << "' y='" << num(f.top) << "' width='" << num(f.width) << "' height='"
      << num(f.height) << "' fill='none' stroke='#444'/>\n";
    for (double v = std::ceil(f.y0 / ystep) * ystep; v <= f.y1 + 1e-9; v += ystep) {
        s << "<line x1='" << num(f.left) << "' x2='" << num(f.left + f.width) << "' y1='" << num(f.y(v)) << "' y2='"
          << num(f.y(v)) << "' stroke='#ddd'/>\n";
        s << "<text x='" << num(f.left - 6) << "' y='" << num(f.y(v) + 4) << "' text-anchor='end'>"
          << render::tick_label(v) << "</text>\n";
    }
    for (double v = std::ceil(f.x0 / xstep) * xstep; v <= f.x1 + 1e-9; v += xstep) {
        if (!integer_x)
            s << "<line y1='" << num(f.top) << "' y2='" << num(f.top + f.height) << "' x1='" << num(f.x(v)) << "' x2='"
              << num(f.x(v)) << "' stroke='#ddd'/>\n";
        s << "<text x='" << num(f.x(v)) << "' y='" << num(f.top + f.height + 16) << "' text-anchor='middle'>"
          << render::tick_label(v) << "</text>\n";
    }
    s << "<text x='" << num(f.left + f.width / 2) << "' y='" << num(f.top + f.height + 34) << "' text-anchor='middle'>"
      << render::escape_markup(xlabel) << "</text>\n";
    s << "<text transform='translate(" << num(f.left - 42) << "," << num(f.top + f.height / 2)
      << ") rotate(-90)' text-anchor='middle'>" << render::escape_markup(ylabel) << "</text>\n";
}

}  // namespace

std::string response_csv(const std::vector<ResponseCurve>& curves) {
    std::ostringstream s;
    s.precision(10);
    s << "frequency,ideal";
    for (const auto& c : curves) s << ',' << render::csv_field(c.label);
    s << '\n';
    const std::size_t rows = curves.empty() ? 0 : curves.front().response.size();
    for (std::size_t r = 0; r < rows; ++r) {
        const auto& first = curves.front().response[r];
        s << first.frequency << ',' << first.ideal;
        for (const auto& c : curves) s << ',' << c.response[r].magnitude;
        s << '\n';
    }
    return s.str();
}

std::string response_svg(const std::vector<ResponseCurve>& curves, const std::string& title) {
    const double W = 760, H = 680;
    double ymax = std::numbers::pi;
    int radius = 1;
    double tapmax = 0;
    for (const auto& c : curves) {
        for (const auto& r : c.response) ymax = std::max(ymax, r.magnitude);
        radius = std::max(radius, c.kernel.radius());
        for (double t : c.kernel.taps) tapmax = std::max(tapmax, std::abs(t));
    }
    if (tapmax == 0) tapmax = 1;
    const double ystep = render::nice_step(ymax, 7);
    ymax = std::ceil(ymax * 1.02 / ystep) * ystep;

    std::ostringstream s;
    s << "<?xml version='1.0' encoding='UTF-8'?>\n"
      << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' viewBox='0 0 " << W << ' '
      << H << "' font-family='DejaVu Sans, Arial, sans-serif' font-size='12'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << W / 2 << "' y='24' text-anchor='middle' font-size='15'>" << render::escape_markup(title)
      << "</text>\n";

    // Frequency response.
    const Frame fr{70, 44, W - 100, 380, 0, 0.5, 0, ymax};
    axes(s, fr, 0.05, ystep, "frequency (cycles per sample; 0.5 = Nyquist)", "|H(f)|", false);
    if (!curves.empty()) {
        s << "<polyline fill='none' stroke='#000' stroke-width='1.5' stroke-dasharray='6 4' points='";
        for (const auto& r : curves.front().response) s << num(fr.x(r.frequency)) << ',' << num(fr.y(r.ideal)) << ' ';
        s << "'/>\n";
    }
    for (std::size_t i = 0; i < curves.size(); ++i) {
        s << "<polyline fill='none' stroke='" << colour(i) << "' stroke-width='2' points='";
        for (const auto& r : curves[i].response) s << num(fr.x(r.frequency)) << ',' << num(fr.y(r.magnitude)) << ' ';
        s << "'/>\n";
    }
    // Legend, top left (every response starts at 0 there and the ideal rises to the right).
    double ly = fr.top + 18;
    auto legend = [&](const std::string& label, const char* stroke, bool dashed) {
        s << "<line x1='" << num(fr.left + 12) << "' x2='" << num(fr.left + 40) << "' y1='" << num(ly - 4) << "' y2='"
          << num(ly - 4) << "' stroke='" << stroke << "' stroke-width='2'" << (dashed ? " stroke-dasharray='6 4'" : "")
          << "/>\n";
        s << "<text x='" << num(fr.left + 46) << "' y='" << num(ly) << "'>" << render::escape_markup(label)
          << "</text>\n";
        ly += 17;
    };
    legend("ideal derivative (2 pi f)", "#000", true);
    for (std::size_t i = 0; i < curves.size(); ++i) legend(curves[i].label, colour(i), false);

    // Taps h(n) as stems, the kernels side by side at each offset.
    const Frame ft{70, 484, W - 100, 150, -radius - 0.5, radius + 0.5, -tapmax * 1.1, tapmax * 1.1};
    axes(s, ft, 1, render::nice_step(2.2 * tapmax, 4), "offset n", "h(n)", true);
    s << "<line x1='" << num(ft.left) << "' x2='" << num(ft.left + ft.width) << "' y1='" << num(ft.y(0)) << "' y2='"
      << num(ft.y(0)) << "' stroke='#444'/>\n";
    const double group = 0.7, n = static_cast<double>(std::max<std::size_t>(curves.size(), 1));
    for (std::size_t i = 0; i < curves.size(); ++i) {
        const Kernel& k = curves[i].kernel;
        for (int m = -k.radius(); m <= k.radius(); ++m) {
            const double x = ft.x(m - group / 2 + group * (static_cast<double>(i) + 0.5) / n);
            s << "<line x1='" << num(x) << "' x2='" << num(x) << "' y1='" << num(ft.y(0)) << "' y2='"
              << num(ft.y(k.at(m))) << "' stroke='" << colour(i) << "' stroke-width='2'/>"
              << "<circle cx='" << num(x) << "' cy='" << num(ft.y(k.at(m))) << "' r='2.5' fill='" << colour(i)
              << "'/>\n";
        }
    }
    s << "</svg>\n";
    return s.str();
}

}  // namespace isokit::cli
