#include "isokit/render/plot.hpp"

#include <cmath>
#include <cstdio>

namespace isokit::render {

double nice_ceiling(double v, std::span<const double> mantissas) {
    if (!(v > 0)) return 1;
    const double p = std::pow(10.0, std::floor(std::log10(v)));
    for (double m : mantissas)
        if (v <= m * p) return m * p;
    return 10 * p;
}

std::string tick_label(double v, int significant) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*g", significant, std::abs(v) < 1e-12 ? 0.0 : v);
    return buf;
}

std::string csv_field(std::string_view text) {
    if (text.find_first_of(",\"\n") == std::string_view::npos) return std::string(text);
    std::string out = "\"";
    for (char c : text) {
        if (c == '"') out += '"';
        out += c;
    }
    return out + "\"";
}

}  // namespace isokit::render
