// isokit filter: the taps of a gradient filter (offsets -M/2..M/2, the paper's h(n)) and its
// frequency response as CSV or as an SVG in the layout of Goss's figures 1-4.
#include <cmath>
#include <cstdio>
#include <memory>

#include "auto_gradient.hpp"
#include "commands.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/gradient/frequency_response.hpp"
#include "options.hpp"
#include "report.hpp"
#include "response_plot.hpp"

namespace isokit::cli {

namespace {

struct FilterOptions {
    GradientOptions gradient;
    VolumeOptions volume;  // only for --gradient auto: the volume the filter is chosen for
    std::optional<double> iso;
    bool json = false;
    std::string response;      // FILE.csv | FILE.svg
    std::string response_set;  // "paper" or a list of compact filter names
    int points = 256;
};

nlohmann::json offsets_of(const Kernel& k) {
    nlohmann::json j = nlohmann::json::array();
    for (int n = -k.radius(); n <= k.radius(); ++n) j.push_back(n);
    return j;
}

// The curves of --response-set: the paper's figures (raw 7-tap filters as printed), or a list.
std::vector<std::pair<std::string, FilterSpec>> response_set(const FilterOptions& o) {
    std::vector<std::pair<std::string, FilterSpec>> set;
    if (o.response_set == "paper") {
        set.push_back({"center difference", FilterSpec{}});
        for (double alpha : {0.0, 4.0, 8.0, 16.0}) {
            FilterSpec s;
            s.kind = FilterKind::goss;
            s.taps = 7;
            s.alpha = alpha;
            s.raw = true;
            char label[64];
            if (alpha == 0) std::snprintf(label, sizeof label, "truncated ideal (7 taps, alpha 0)");
            else std::snprintf(label, sizeof label, "Kaiser windowed, alpha %g", alpha);
            set.push_back({label, s});
        }
        return set;
    }
    for (const std::string& item : filter_list_option("--response-set", o.response_set)) {
        FilterSpec spec = parse_filter_option("--response-set", item);
        if (o.gradient.raw && spec.kind == FilterKind::goss) spec.raw = true;
        set.push_back({filter_name(spec), spec});
    }
    return set;
}

bool ends_with(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void write_response(const FilterOptions& o, const GradientFilter& chosen) {
    std::vector<ResponseCurve> curves;
    std::string title;
    if (o.response_set.empty()) {
        const Kernel k = derivative_kernel(chosen);
        curves.push_back({chosen.name, k, frequency_response(k, o.points)});
        title = "Frequency response of " + chosen.name;
    } else {
        for (const auto& [label, spec] : response_set(o)) {
            GradientFilter f;
            try {
                f = make_filter(spec);
            } catch (const Error& e) {
                throw CLI::ValidationError("--response-set", e.what());
            }
            const Kernel k = derivative_kernel(f);
            curves.push_back({label, k, frequency_response(k, o.points)});
        }
        title = o.response_set == "paper" ? "Gradient filters and their frequency responses (Goss, figures 1-4)"
                                          : "Frequency responses";
    }
    const bool svg = ends_with(o.response, ".svg");
    write_file_atomically(o.response, svg ? response_svg(curves, title) : response_csv(curves));
}

// --gradient auto VOLUME: the estimate, the choice and why (the choice depends on the voxels).
void run_auto(const FilterOptions& o) {
    if (o.volume.spec.empty())
        throw CLI::ValidationError("--gradient",
                                   "auto chooses from the data: give a VOLUME (isokit filter --gradient auto VOLUME)");
    const LoadedVolume loaded = load_volume(o.volume);
    const double iso = auto_iso(o.iso, loaded);
    const AutoFilterChoice c = choose_auto_filter(loaded, iso);
    if (o.json) print_json(auto_choice_json(c, iso));
    else print_auto_choice(c, iso);
}

void run_filter(const FilterOptions& o) {
    if (is_auto_gradient(o.gradient)) return run_auto(o);
    if (!o.volume.spec.empty()) throw CLI::ValidationError("VOLUME", "only --gradient auto reads a volume");
    const GradientFilter f = build_filter(o.gradient);
    const FilterSpec spec = resolve_filter(o.gradient);
    const Kernel d = derivative_kernel(f);
    const double slope = ramp_slope(d);
    const bool normalized = std::abs(slope - 1.0) < 1e-9;
    if (!o.response.empty()) write_response(o, f);

    if (o.json) {
        nlohmann::json j;
        j["name"] = f.name;
        j["kind"] = std::string(kind_name(spec.kind));
        j["offsets"] = offsets_of(d);
        j["taps"] = d.taps;
        j["normalized"] = normalized;
        j["ramp_slope"] = slope;
        j["separable"] = f.separable;
        if (spec.kind == FilterKind::goss) {
            j["alpha"] = spec.alpha;
            j["size"] = spec.taps;
        }
        if (f.separable) j["smoothing"] = {{"offsets", offsets_of(f.smoothing)}, {"taps", f.smoothing.taps}};
        else j["stencil"] = f.stencil;
        j["response"] = o.response.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.response);
        print_json(j);
        return;
    }
    print_field("filter", f.name);
    print_field("normalized", normalized ? "yes (a unit ramp gives slope 1)"
                                         : "no (a unit ramp gives slope " + format_number(slope) + ")");
    print_field("derivative", f.separable ? "h(n), applied as g(i) = sum_m h(-m) v(i+m)"
                                          : "h(n) seen by a signal varying along x (3x3x3 stencil)");
    for (int n = -d.radius(); n <= d.radius(); ++n) std::printf("  %4d  % .10f\n", n, d.at(n));
    if (f.separable && f.smoothing.taps.size() > 1) {
        print_field("smoothing", "across the two other axes");
        for (int n = -f.smoothing.radius(); n <= f.smoothing.radius(); ++n)
            std::printf("  %4d  % .10f\n", n, f.smoothing.at(n));
    }
    if (!o.response.empty()) print_field("response", o.response);
    std::fflush(stdout);
}

}  // namespace

void register_filter(CLI::App& app) {
    auto o = std::make_shared<FilterOptions>();
    auto* cmd = app.add_subcommand("filter", "print a gradient filter's taps and write its frequency response");
    add_gradient_options(*cmd, o->gradient);
    cmd->add_option("VOLUME", o->volume.spec, "--gradient auto: the volume (file or sample:NAME) to choose for");
    cmd->add_option("--noise", o->volume.noise,
                    "--gradient auto with a sample: Gaussian noise sigma (fraction of range)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--seed", o->volume.seed, "--gradient auto with a sample: noise seed");
    add_iso_option(*cmd, o->iso);
    cmd->add_flag("--json", o->json, "print one JSON object on stdout");
    auto* response = cmd->add_option("--response", o->response, "write the frequency response to FILE.csv or FILE.svg")
                         ->check(CLI::Validator(
                             [](std::string& s) -> std::string {
                                 return ends_with(s, ".csv") || ends_with(s, ".svg")
                                            ? std::string()
                                            : "'" + s + "' must end in .csv or .svg";
                             },
                             "FILE.csv|FILE.svg", "response file"));
    cmd->add_option("--response-set", o->response_set,
                    "plot several filters: 'paper' (ideal, center difference, truncated, alpha 4, 8, 16 as in "
                    "the paper's figures) or a list such as central,goss:4,farid7")
        ->needs(response);
    cmd->add_option("--response-points", o->points, "frequency intervals over 0..Nyquist")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    cmd->callback([o] { run_filter(*o); });
}

}  // namespace isokit::cli
