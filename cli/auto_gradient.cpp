#include "auto_gradient.hpp"

#include <cstdio>
#include <filesystem>

#include "isokit/metrics/timer.hpp"
#include "isokit/otsu_threshold.hpp"
#include "report.hpp"

namespace isokit::cli {

bool is_auto_gradient(const GradientOptions& o) { return o.name == "auto"; }

double auto_iso(const std::optional<double>& iso, const LoadedVolume& loaded) {
    if (iso) return *iso;
    if (loaded.natural_iso) return *loaded.natural_iso;
    return otsu_threshold(loaded.volume, 256, loaded.volume.source);
}

AutoFilterChoice choose_auto_filter(const LoadedVolume& loaded, double iso) {
    return choose_filter(loaded.volume, iso);
}

ChosenFilter filter_for_volume(const GradientOptions& o, const LoadedVolume& loaded, double iso, bool quiet) {
    if (!is_auto_gradient(o)) return {resolve_filter(o), build_filter(o)};
    const AutoFilterChoice c = choose_auto_filter(loaded, iso);
    if (!quiet)
        std::fprintf(stderr, "isokit: --gradient auto chose %s (estimated mean normal error %.1f deg)\n",
                     c.name.c_str(), c.predicted_error);
    return {c.spec, make_filter(c.spec)};
}

VolumeInput read_volume_input(const VolumeOptions& volume, const std::optional<double>& iso, Progress& progress,
                              const std::string& if_empty) {
    progress.stage("reading " + volume.spec);
    const Timer t;
    VolumeInput in{load_volume(volume), 0, 0};
    in.iso = resolve_iso(iso, in.loaded);
    progress.end_stage();
    // The one pass over the voxels before extraction: range and NaN/Inf check together, counted
    // in read_seconds; nothing later repeats it.
    check_iso_in_range(in.loaded.volume, in.iso, if_empty);
    in.read_seconds = t.seconds();
    return in;
}

ExtractionInput read_extraction_input(const VolumeOptions& volume, const std::optional<double>& iso,
                                      const GradientOptions& gradient, bool quiet, Progress& progress,
                                      const std::string& if_empty) {
    ExtractionInput in{read_volume_input(volume, iso, progress, if_empty), {}};
    in.chosen = filter_for_volume(gradient, in.loaded, in.iso, quiet);
    return in;
}

void check_extraction_usage(const std::optional<double>& iso, const VolumeOptions& volume,
                            const GradientOptions& gradient) {
    require_iso_for_files(iso, volume);
    if (!is_auto_gradient(gradient)) (void)build_filter(gradient);
}

WrittenFile write_extraction(const std::string& path, ExportOptions& exp, const ExtractionInput& in, Progress& progress,
                             const std::function<void(const ExportOptions&)>& write) {
    progress.stage("writing " + path);
    const Timer t;
    record_extraction(exp, in.loaded.volume.source, in.iso, in.chosen);
    write(exp);
    WrittenFile file{path, t.seconds(), std::nullopt};
    progress.finish();
    file.bytes = file_bytes(path);
    return file;
}

std::optional<std::uintmax_t> file_bytes(const std::string& path) {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(path, ec);
    if (ec) return std::nullopt;
    return bytes;
}

nlohmann::json extraction_json(const ExtractionInput& in, const WrittenFile& file, double extract_seconds,
                               double total_seconds) {
    nlohmann::json j;
    j["seconds"] = extract_seconds;
    j["output"] = file.path;
    j["volume"] = in.loaded.volume.source;
    j["iso"] = in.iso;
    j["filter"] = in.chosen.filter.name;
    j["read_seconds"] = in.read_seconds;
    j["write_seconds"] = file.seconds;
    j["total_seconds"] = total_seconds;
    j["bytes"] = file.bytes ? nlohmann::json(*file.bytes) : nlohmann::json(nullptr);
    return j;
}

void print_output_field(const WrittenFile& file) {
    print_field("output", file.path + (file.bytes ? " (" + format_bytes(static_cast<double>(*file.bytes)) + ")" : ""));
}

void record_extraction(ExportOptions& exp, const std::string& volume, double iso, const ChosenFilter& chosen) {
    exp.metadata.volume = volume;
    exp.metadata.iso = iso;
    exp.metadata.filter = chosen.filter.name;
    if (chosen.spec.kind == FilterKind::goss) {
        exp.metadata.alpha = chosen.spec.alpha;
        exp.metadata.taps = chosen.spec.taps;
    }
}

nlohmann::json auto_candidate_json(const AutoFilterCandidate& c) {
    return {{"name", c.name},
            {"predicted_error", c.predicted_error},
            {"bias_error", c.bias_error},
            {"noise_error", c.noise_error},
            {"noise_factor", c.noise_factor},
            {"floor_error", c.floor_error}};
}

nlohmann::json auto_choice_json(const AutoFilterChoice& c, double iso) {
    nlohmann::json j;
    j["name"] = c.name;
    j["spec"] = {{"taps", c.spec.taps}, {"alpha", c.spec.alpha}, {"cross_sigma", c.spec.cross_sigma}};
    j["predicted_error"] = c.predicted_error;
    j["estimate"] = {{"iso", iso},
                     {"sigma", c.sigma},
                     {"residual_sigma", c.residual_sigma},
                     {"rounding_sigma", c.rounding_sigma},
                     {"sigma_fraction", c.sigma_fraction},
                     {"surface_slope", c.surface_slope},
                     {"relative_noise", c.relative_noise},
                     {"vertices", c.vertices},
                     {"residual_samples", c.residual_samples},
                     {"rounding_draws", c.rounding_draws}};
    nlohmann::json candidates = nlohmann::json::array();
    for (const auto& r : c.ranking) candidates.push_back(auto_candidate_json(r));
    j["candidates"] = candidates;  // every candidate weighed, best first
    j["reason"] = c.reason;
    return j;
}

void print_auto_choice(const AutoFilterChoice& c, double iso) {
    print_field("iso", format_number(iso));
    print_field("noise sigma",
                format_number(c.sigma) + " (" + format_number(100 * c.sigma_fraction) + " % of the value range; " +
                    (c.rounding_sigma > c.residual_sigma
                         ? "the value step's rounding floor, above the residual's " + format_number(c.residual_sigma)
                         : std::string("3-D Immerkaer residual, MAD")) +
                    ")");
    print_field("surface slope",
                format_number(c.surface_slope) + " (median at " + std::to_string(c.vertices) + " surface vertices)");
    print_field("relative noise", format_number(c.relative_noise) + " voxels");
    if (c.rounding_draws > 0)
        print_field("rounding", "not dithered by noise: noise gains measured on the data rounded again (" +
                                    std::to_string(c.rounding_draws) + " draws)");
    print_field("choice", c.name + "  (estimated mean normal error " + format_number(c.predicted_error) + " deg)");
    std::string next;
    for (std::size_t i = 1; i < c.ranking.size() && i < 5; ++i) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "%s%s %.2f", i > 1 ? ", " : "", c.ranking[i].name.c_str(),
                      c.ranking[i].predicted_error);
        next += buf;
    }
    print_field("runners-up", next);
    print_field("why", c.reason);
    std::printf("\n%-20s %10s %10s %10s %10s\n", "candidate", "error", "bias", "noise", "floor");
    for (const auto& r : c.ranking)
        std::printf("%-20s %10.2f %10.2f %10.2f %10.2f\n", r.name.c_str(), r.predicted_error, r.bias_error,
                    r.noise_error, r.floor_error);
    std::fflush(stdout);
}

}  // namespace isokit::cli
