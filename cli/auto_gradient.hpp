#pragma once
// `--gradient auto` for the commands: the choice for a loaded volume, and how `isokit filter
// --gradient auto VOLUME` reports it. Kept apart from options.cpp so the commands that take a
// gradient can call it once the volume is read (the choice depends on the voxels).
#include <nlohmann/json.hpp>

#include <optional>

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

// Writes how a surface was made (volume, iso, filter, and Goss's alpha and taps) into the export
// metadata, so the file says it (glTF extras).
void record_extraction(ExportOptions& exp, const std::string& volume, double iso, const ChosenFilter& chosen);

// The estimate, the choice and why, as JSON (keys: name, spec {taps, alpha, cross_sigma},
// predicted_error, estimate {...}, ranking [first 10], reason) or as text on stdout.
nlohmann::json auto_choice_json(const AutoFilterChoice& c, double iso);
void print_auto_choice(const AutoFilterChoice& c, double iso);

}  // namespace isokit::cli
