#pragma once
// `--gradient auto` for the commands: the choice for a loaded volume, and how `isokit filter
// --gradient auto VOLUME` reports it. Kept apart from options.cpp so the commands that take a
// gradient can call it once the volume is read (the choice depends on the voxels).
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "isokit/gradient/auto_filter.hpp"
#include "options.hpp"
#include "progress.hpp"

namespace isokit::cli {

// True when --gradient names "auto".
bool is_auto_gradient(const GradientOptions& o);

// The iso value the choice is made for: --iso, else the sample's own, else Otsu's suggestion
// (the one `isokit info` prints).
double auto_iso(const std::optional<double>& iso, const LoadedVolume& loaded);

// Estimates noise and detail of the volume at that iso value and chooses the filter.
AutoFilterChoice choose_auto_filter(const LoadedVolume& loaded, double iso);

// The filter of a command that has read its volume: for --gradient auto the choice for these voxels
// at `iso` (named on stderr unless quiet), otherwise exactly resolve_filter / build_filter.
struct ChosenFilter {
    FilterSpec spec;
    GradientFilter filter;
};
ChosenFilter filter_for_volume(const GradientOptions& o, const LoadedVolume& loaded, double iso, bool quiet);

// What every command that extracts does first: read the volume (a "reading" progress stage,
// timed), resolve the iso value and check it against the value range (warning with `if_empty`,
// e.g. "the surface is empty"; NaN/Inf voxels are refused).
struct VolumeInput {
    LoadedVolume loaded;
    double iso = 0;
    double read_seconds = 0;  // reading and the range check
};
VolumeInput read_volume_input(const VolumeOptions& volume, const std::optional<double>& iso, Progress& progress,
                              const std::string& if_empty);

// read_volume_input, then the filter of --gradient (auto included): extract, points and render.
struct ExtractionInput : VolumeInput {
    ChosenFilter chosen;
};
ExtractionInput read_extraction_input(const VolumeOptions& volume, const std::optional<double>& iso,
                                      const GradientOptions& gradient, bool quiet, Progress& progress,
                                      const std::string& if_empty);

// Usage checks of the commands that extract with --gradient, before any voxel is read: --iso for a
// file, and a filter that can be built (auto is chosen later, from the voxels).
void check_extraction_usage(const std::optional<double>& iso, const VolumeOptions& volume,
                            const GradientOptions& gradient);

// The written file of extract and points: the write under a "writing OUT" stage, timed, after the
// provenance is recorded in `exp`; then the progress ends.
struct WrittenFile {
    std::string path;
    double seconds = 0;
    std::optional<std::uintmax_t> bytes;  // none for a device such as /dev/stdout
};
WrittenFile write_extraction(const std::string& path, ExportOptions& exp, const ExtractionInput& in, Progress& progress,
                             const std::function<void(const ExportOptions&)>& write);

// The size of the file at `path`; none when there is no such regular file (a device such as
// /dev/stdout, a %d pattern).
std::optional<std::uintmax_t> file_bytes(const std::string& path);

// The JSON keys extract and points share: seconds, output, volume, iso, filter, read_seconds,
// write_seconds, total_seconds, bytes.
nlohmann::json extraction_json(const ExtractionInput& in, const WrittenFile& file, double extract_seconds,
                               double total_seconds);
// The text line "output  OUT (size)".
void print_output_field(const WrittenFile& file);

// Writes how a surface was made (volume, iso, filter, and Goss's alpha and taps) into the export
// metadata, so the file says it (glTF extras).
void record_extraction(ExportOptions& exp, const std::string& volume, double iso, const ChosenFilter& chosen);

// One weighed candidate as JSON: name, predicted_error, bias_error, noise_error, floor_error (degrees), noise_factor.
nlohmann::json auto_candidate_json(const AutoFilterCandidate& c);
// The evidence, the choice and why, as JSON (keys: name, spec {taps, alpha, cross_sigma},
// predicted_error, estimate {iso, sigma, residual_sigma, rounding_sigma, sigma_fraction, surface_slope, relative_noise,
// vertices, residual_samples, rounding_draws}, candidates [every one weighed, best first], reason) or as text on stdout.
nlohmann::json auto_choice_json(const AutoFilterChoice& c, double iso);
void print_auto_choice(const AutoFilterChoice& c, double iso);

}  // namespace isokit::cli
