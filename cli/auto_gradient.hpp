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

// What extract and points do before extracting: read the volume (a "reading" progress stage,
// timed), resolve the iso value and check it against the value range (warning with `if_empty`,
// "the surface is empty"), then choose the filter (--gradient auto included).
struct ExtractionInput {
    LoadedVolume loaded;
    double iso = 0;
    ChosenFilter chosen;
    double read_seconds = 0;  // reading and the range check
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
