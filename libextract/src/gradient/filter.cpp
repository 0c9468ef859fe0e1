#include "isokit/gradient/filter.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

#include "isokit/error.hpp"

namespace isokit {

namespace {

// Farid & Simoncelli, "Differentiation of discrete multidimensional signals" (IEEE TIP 2004):
// matched prefilter p and derivative d pairs, optimised so that d is the derivative of p's
// interpolant. Published coefficients, in the paper's convolution order (offsets -r..r).
const std::vector<double> kFarid5Prefilter{0.037659, 0.249153, 0.426375, 0.249153, 0.037659};
const std::vector<double> kFarid5Derivative{0.109604, 0.276691, 0.0, -0.276691, -0.109604};
const std::vector<double> kFarid7Prefilter{0.004711, 0.069321, 0.245410, 0.361117, 0.245410, 0.069321, 0.004711};
const std::vector<double> kFarid7Derivative{0.018708, 0.125376, 0.193091, 0.0, -0.193091, -0.125376, -0.018708};

Kernel convolve(const Kernel& a, const Kernel& b) {
    Kernel out;
    out.taps.assign(a.taps.size() + b.taps.size() - 1, 0.0);
    for (std::size_t i = 0; i < a.taps.size(); ++i)
        for (std::size_t j = 0; j < b.taps.size(); ++j) out.taps[i + j] += a.taps[i] * b.taps[j];
    return out;
}

std::string format_number(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

double parse_number(std::string_view text, std::string_view whole, const char* what) {
    double value = 0;
    const auto* end = text.data() + text.size();
    const auto res = std::from_chars(text.data(), end, value);
    if (text.empty() || res.ec != std::errc() || res.ptr != end)
        throw Error("filter '" + std::string(whole) + "': " + what + " '" + std::string(text) + "' is not a number");
    return value;
}

std::vector<std::string_view> split(std::string_view text, char sep) {
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t pos = text.find(sep, start);
        parts.push_back(text.substr(start, pos == std::string_view::npos ? std::string_view::npos : pos - start));
        if (pos == std::string_view::npos) break;
        start = pos + 1;
    }
    return parts;
}

// The 3-D Zucker-Hummel operator (Zucker & Hummel 1981): each of the 26 neighbours weighs the
// direction cosine of its offset, x / |(x, y, z)|, so the estimate is the best-fitting plane over the
// 3x3x3 neighbourhood in the least-squares sense of their basis. It is not separable.
std::array<std::array<std::array<double, 3>, 3>, 3> zucker_hummel_stencil() {
    std::array<std::array<std::array<double, 3>, 3>, 3> w{};
    double slope = 0;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                if (dx == 0) continue;
                const double weight = dx / std::sqrt(double(dx * dx + dy * dy + dz * dz));
                w[dz + 1][dy + 1][dx + 1] = weight;
                slope += weight * dx;
            }
    for (auto& plane : w)
        for (auto& row : plane)
            for (double& x : row) x /= slope;
    return w;
}

}  // namespace

Kernel derivative_kernel(const GradientFilter& f) {
    if (f.separable) return f.derivative;
    Kernel k;
    k.taps.assign(3, 0.0);
    for (int dz = 0; dz < 3; ++dz)
        for (int dy = 0; dy < 3; ++dy)
            for (int dx = 0; dx < 3; ++dx) k.taps[static_cast<std::size_t>(2 - dx)] += f.stencil[dz][dy][dx];
    return k;  // h(n) weighs v(i - n): offset dx = -n
}

std::string_view kind_name(FilterKind kind) {
    switch (kind) {
        case FilterKind::central:
            return "central";
        case FilterKind::goss:
            return "goss";
        case FilterKind::sobel:
            return "sobel";
        case FilterKind::zucker_hummel:
            return "zucker-hummel";
        case FilterKind::farid5:
            return "farid5";
        case FilterKind::farid7:
            return "farid7";
    }
    return "?";
}

std::string filter_name(const FilterSpec& spec) {
    std::string name(kind_name(spec.kind));
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string temporaries.
    if (spec.kind == FilterKind::goss) {
        name.append(":").append(format_number(spec.alpha));
        name.append(":").append(std::to_string(spec.taps));
    }
    if (spec.cross_sigma > 0) name.append("+s").append(format_number(spec.cross_sigma));
    if (spec.raw) name += " (raw)";
    return name;
}

int GradientFilter::radius() const {
    if (!separable) return 1;
    return std::max(derivative.radius(), smoothing.radius());
}

GradientFilter make_filter(const FilterSpec& spec) {
    if (spec.raw && spec.kind != FilterKind::goss)
        throw Error("filter " + std::string(kind_name(spec.kind)) +
                    ": only the Goss filter has raw (unnormalised) taps");
    if (!(spec.cross_sigma >= 0) || !std::isfinite(spec.cross_sigma) || spec.cross_sigma > 64)
        throw Error("cross smoothing sigma must be finite, >= 0 and <= 64");
    GradientFilter f;
    f.name = filter_name(spec);
    f.smoothing = identity_kernel();
    switch (spec.kind) {
        case FilterKind::central:
            f.derivative = central_difference();
            break;
        case FilterKind::goss:
            if (spec.taps < 3 || spec.taps % 2 == 0 || spec.taps > 257)
                throw Error("Goss filter: the tap count must be odd, between 3 and 257, got " +
                            std::to_string(spec.taps));
            f.derivative = goss(spec.taps - 1, spec.alpha, !spec.raw);
            break;
        case FilterKind::sobel:
            // 3-D Sobel: center difference along the axis, binomial [1 2 1] / 4 across both others;
            // exactly the 3x3x3 Sobel-Feldman operator, computed as its three 1-D factors.
            f.derivative = central_difference();
            f.smoothing = Kernel{{0.25, 0.5, 0.25}};
            break;
        case FilterKind::zucker_hummel:
            f.separable = false;
            f.stencil = zucker_hummel_stencil();
            break;
        case FilterKind::farid5:
            f.derivative = normalized_derivative(Kernel{kFarid5Derivative});
            f.smoothing = normalized_smoothing(Kernel{kFarid5Prefilter});
            break;
        case FilterKind::farid7:
            f.derivative = normalized_derivative(Kernel{kFarid7Derivative});
            f.smoothing = normalized_smoothing(Kernel{kFarid7Prefilter});
            break;
    }
    if (spec.cross_sigma > 0) {
        if (!f.separable) throw Error("cross smoothing applies to separable filters only, not zucker-hummel");
        f.smoothing = convolve(f.smoothing, gaussian_smoothing(spec.cross_sigma));
    }
    return f;
}

FilterSpec parse_filter(std::string_view text) {
    FilterSpec spec;
    std::string_view base = text;
    const std::size_t plus = text.find("+s");
    if (plus != std::string_view::npos) {
        base = text.substr(0, plus);
        spec.cross_sigma = parse_number(text.substr(plus + 2), text, "cross smoothing sigma");
    }
    const auto parts = split(base, ':');
    const std::string_view name = parts[0];
    bool known = false;
    for (FilterKind k : {FilterKind::central, FilterKind::goss, FilterKind::sobel, FilterKind::zucker_hummel,
                         FilterKind::farid5, FilterKind::farid7}) {
        if (name == kind_name(k)) {
            spec.kind = k;
            known = true;
        }
    }
    if (name == "center" || name == "central-difference") spec.kind = FilterKind::central, known = true;
    if (name == "zh") spec.kind = FilterKind::zucker_hummel, known = true;
    if (!known)
        throw Error("unknown filter '" + std::string(text) +
                    "' (expected central, goss[:ALPHA[:TAPS]], sobel, zucker-hummel, farid5 or farid7)");
    if (parts.size() > 1 && spec.kind != FilterKind::goss)
        throw Error("filter '" + std::string(text) + "': only goss takes parameters");
    if (parts.size() > 3) throw Error("filter '" + std::string(text) + "': expected goss:ALPHA:TAPS");
    if (parts.size() > 1) spec.alpha = parse_number(parts[1], text, "alpha");
    if (parts.size() > 2) {
        const double taps = parse_number(parts[2], text, "taps");
        if (taps != std::floor(taps) || taps < 0 || taps > 1e6)
            throw Error("filter '" + std::string(text) + "': taps must be a whole odd number");
        spec.taps = static_cast<int>(taps);
    }
    make_filter(spec);  // validates the ranges
    return spec;
}

std::vector<std::string> split_filter_list(std::string_view list) {
    if (list.empty()) throw Error("the filter list is empty");
    std::vector<std::string> items;
    const auto parts = split(list, ',');
    for (std::size_t i = 0; i < parts.size(); ++i) {
        // An empty item is a typo ("central,,goss:4"), never a request for a default filter.
        if (parts[i].empty())
            throw Error("filter list '" + std::string(list) + "': item " + std::to_string(i + 1) + " is empty");
        items.emplace_back(parts[i]);
    }
    return items;
}

std::vector<FilterSpec> parse_filter_list(std::string_view list) {
    std::vector<FilterSpec> specs;
    for (const std::string& item : split_filter_list(list)) specs.push_back(parse_filter(item));
    return specs;
}

}  // namespace isokit
